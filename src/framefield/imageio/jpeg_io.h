#pragma once
/// \file jpeg_io.h
/// JPEG read and written through libjpeg(-turbo) directly, so that a job on JPEG files does
/// not load the OpenImageIO plugin. Internal to the imageio module; image_io.h dispatches here
/// by extension and hands what this reader declines to the plugin.

#include <optional>
#include <string>

#include "framefield/core/image.h"
#include "framefield/imageio/image_io.h"

namespace framefield {

/// True for the extensions handled here (.jpg, .jpeg, .jpe; case-insensitive).
bool is_jpeg_path(const std::string& path);

/// Reads an 8-bit grey or colour (YCbCr, RGB) JPEG as grey or RGB u8, with the EXIF
/// orientation applied and the ICC profile (APP2) kept; decoded with libjpeg's defaults (the
/// accurate integer DCT, smooth chroma upsampling), as the general reader does. The header's
/// size is checked against the pixel limit before any pixel memory is allocated. Returns
/// nothing for CMYK/YCCK and 12-bit files, which the caller hands to the general reader.
/// \throw IoError naming the file if it is not a JPEG, is above the limit, or is damaged or
///   truncated (a warning of the decoder, such as "premature end of JPEG file", is an error).
std::optional<Image> read_jpeg(const std::string& path, const ImageReadOptions& options);

/// Writes u8 grey or RGB at quality 98 (alpha composited over black first, as for every
/// format without alpha), with the ICC profile when it fits the channels. Written to a
/// temporary sibling (core/file_io.h) and renamed. Returns false for u16 and f32 images,
/// which the caller hands to the general writer.
/// \throw IoError naming `path` if the file cannot be written or the image is above JPEG's
///   65500 pixels on a side; InvalidInput on a data size that does not match the image.
bool write_jpeg(const std::string& path, const Image& image);

}  // namespace framefield
