#pragma once
/// \file png_io.h
/// PNG read and written through libpng directly, so that a job on PNG files does not load
/// the OpenImageIO plugin (about 0.35 s of start-up). Internal to the imageio module;
/// image_io.h dispatches here by extension and hands what this reader declines to the plugin.

#include <optional>
#include <string>

#include "framefield/core/image.h"
#include "framefield/imageio/image_io.h"

namespace framefield {

/// True for the extension handled here (.png, case-insensitive).
bool is_png_path(const std::string& path);

/// Reads an 8- or 16-bit grey, grey + alpha, RGB, RGBA or palette PNG (a palette becomes RGB,
/// or RGBA when it has transparency), interlaced or not, with its ICC profile (iCCP). The
/// header's size is checked against the pixel limit, and against what the file's bytes can
/// hold at deflate's largest ratio, before any pixel memory is allocated. Returns nothing for
/// the files the general reader handles differently (grey below 8 bits, transparency chunks
/// on grey or RGB, an EXIF block that may turn the picture), which the caller hands to it.
/// \throw IoError naming the file if it is not a PNG, is above the limit, or is damaged or
///   truncated.
std::optional<Image> read_png(const std::string& path, const ImageReadOptions& options);

/// Writes u8 or u16 grey, grey + alpha, RGB or RGBA (straight alpha) with the ICC profile
/// when its colour space fits the channels; zlib level 1 with the "sub" and "up" filters
/// (several times faster than libpng's defaults on large pictures, files about a third larger).
/// Written to a temporary sibling (core/file_io.h) and renamed, so a failure never leaves a
/// half-written file. Returns false for f32 images, which the caller hands to the general writer.
/// \throw InvalidInput on an empty image or a data size that does not match it; IoError naming
///   `path` if the file cannot be written.
bool write_png(const std::string& path, const Image& image);

}  // namespace framefield
