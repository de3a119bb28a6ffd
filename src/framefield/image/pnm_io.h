#pragma once
/// \file pnm_io.h
/// Binary PGM/PPM (P5/P6) read and written directly: these uncompressed formats
/// are what batch pipelines stream, and a plain block read or write is several
/// times faster than going through a general image library. Internal to the
/// image module; image_io.h dispatches here by extension.

#include <optional>
#include <string>

#include "framefield/core/image.h"

namespace framefield {

/// True for the extensions handled here (.pgm, .ppm, .pnm; case-insensitive).
bool is_pnm_path(const std::string& path);

/// Reads a binary P5 (grey) or P6 (RGB) file with maxval 255 (u8) or 65535 (u16).
/// Returns nothing for any other PNM variant (ASCII P2/P3, other maxvals), which
/// the caller hands to the general reader.
/// \throw IoError naming the file if the header is malformed or the data is truncated.
std::optional<Image> read_pnm(const std::string& path);

/// Writes u8 or u16 grey (P5) or RGB (P6); alpha is composited over black first, as
/// for other formats without alpha. Returns false for f32 images, which the caller
/// hands to the general writer. Written to `path + ".part"` and renamed, so a
/// failure never leaves a half-written file.
/// \throw IoError naming `path` if the file cannot be written.
bool write_pnm(const std::string& path, const Image& image);

}  // namespace framefield
