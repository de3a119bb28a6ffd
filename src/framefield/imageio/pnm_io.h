#pragma once
/// \file pnm_io.h
/// Binary PGM/PPM (P5/P6) read and written directly: these uncompressed formats
/// are what batch pipelines stream, and a plain block read or write is several
/// times faster than going through a general image library. Internal to the
/// imageio module; image_io.h dispatches here by extension.

#include <optional>
#include <string>

#include "framefield/core/image.h"
#include "framefield/imageio/image_io.h"

namespace framefield {

/// True for the extensions handled here (.pgm, .ppm, .pnm; case-insensitive).
bool is_pnm_path(const std::string& path);

/// Reads a binary P5 (grey) or P6 (RGB) file with any maxval from 1 to 65535: 255 and
/// 65535 are read as they are (u8, u16), other maxvals are scaled to the full range of
/// u8 (maxval < 256) or u16. The header's size is checked against the pixel limit and
/// against the bytes the file holds before any pixel memory is allocated. Returns
/// nothing for the other PNM variants (ASCII P2/P3, bitmaps, PAM), which the caller
/// hands to the general reader.
/// \throw IoError naming the file if the header is malformed (with the reason: a bad
///   number, maxval 0 or above 65535), the image is above the limit, the data is truncated,
///   or a sample exceeds maxval.
std::optional<Image> read_pnm(const std::string& path, const ImageReadOptions& options);

/// Writes u8 or u16 grey (P5) or RGB (P6); alpha is composited over black first, as
/// for other formats without alpha. Returns false for f32 images, which the caller
/// hands to the general writer. Written to a temporary sibling (core/file_io.h) and
/// renamed, so a failure never leaves a half-written file.
/// \throw IoError naming `path` if the file cannot be written.
bool write_pnm(const std::string& path, const Image& image);

}  // namespace framefield
