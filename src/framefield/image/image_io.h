#pragma once
/// \file image_io.h
/// Reading and writing images with OpenImageIO (PNG, JPEG, TIFF, EXR, PPM, ...).

#include <string>

#include "framefield/core/image.h"

namespace framefield {

/// Reads an image, keeping its channel count and its type (8-bit stays u8, 16-bit
/// u16, half/float become f32, other types are converted to the nearest of these).
/// \throw IoError naming the file.
Image read_image(const std::string& path);

/// Writes an image; the format follows the extension. The file is written under a
/// temporary name and renamed, so a failure never leaves a half-written file.
/// \throw IoError naming the file (also if the format cannot hold the type/channels).
void write_image(const std::string& path, const Image& image);

}  // namespace framefield
