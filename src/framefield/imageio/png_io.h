#pragma once
/// \file png_io.h
/// A PNG writer through libpng directly, without loading the OpenImageIO plugin.

#include <string>

#include "framefield/core/image.h"

namespace framefield {

/// Writes a u8 or u16 image with 1 to 4 channels as PNG. The file is written under
/// a temporary name and renamed, so a failure never leaves a half-written file.
/// \throw InvalidInput if the image is empty, f32, or its data size is wrong;
///   IoError naming the file if it cannot be written.
void write_png(const std::string& path, const Image& image);

}  // namespace framefield
