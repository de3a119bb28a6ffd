#pragma once
/// \file image_io.h
/// Reading and writing images: binary PGM/PPM, PNG and JPEG directly (pnm_io.h, png_io.h,
/// jpeg_io.h), every other format (TIFF, EXR, WebP, ...) and the rare PNG/JPEG variants those
/// codecs decline through OpenImageIO, loaded as a plugin on first use (oiio_codec.h).
///
/// What a reader does beyond decoding: it refuses images above a pixel limit before
/// allocating any pixel memory (ImageReadOptions), turns the pixels as the EXIF
/// "Orientation" says (so that they are what a viewer shows), and keeps the file's ICC
/// profile in Image::icc_profile. What a writer does: picks the format by extension,
/// embeds the ICC profile where the format holds one, and converts between display-encoded
/// integer pixels and linear float pixels where the file's type differs from the image's
/// (core/image.h): an 8/16-bit image written to OpenEXR is linearised with the sRGB curve
/// (EXR readers take values as linear light and ignore colour-space tags), a float image
/// written to an 8/16-bit format is encoded with it.

#include <cstdint>
#include <optional>
#include <string>

#include "framefield/core/error.h"
#include "framefield/core/image.h"
#include "framefield/core/storage.h"
#include "framefield/core/warp_map.h"

namespace framefield {

/// The default pixel limit: 2^28 = 268435456 pixels (e.g. 16384 x 16384; 1 GiB as
/// 8-bit RGBA). Far above any camera, well below what a hostile header can ask for.
constexpr std::int64_t kDefaultMaxPixels = std::int64_t{1} << 28;

/// Limits on what the readers accept.
struct ImageReadOptions {
  /// Largest width x height read, pixels, >= 1 (the type's maximum: no limit); a larger
  /// image (or warp map) is refused before any pixel memory is allocated.
  std::int64_t max_pixels = kDefaultMaxPixels;
  /// How the caller lets a user raise the limit (e.g. "--max-pixels"), named in the
  /// message when it is hit; empty: not named.
  std::string max_pixels_hint;
  /// PNG and JPEG through the codecs built in (libpng, libjpeg), which decode as the general
  /// reader does without loading it; false: through OpenImageIO (tests compare the two).
  bool builtin_codecs = true;

  /// Checks the range of max_pixels (read_image and read_warp_map call it at entry, the
  /// command lines after parsing their flags). \throw InvalidOption naming the field.
  void validate() const;
};

/// Refuses a width x height image above options.max_pixels (or whose size overflows)
/// with a message naming `path` and the sizes. \throw IoError
inline void check_pixel_limit(const std::string& path, std::int64_t width, std::int64_t height,
                              const ImageReadOptions& options) {
  const std::optional<std::size_t> pixels = checked_product({width, height});
  if (pixels && static_cast<std::int64_t>(*pixels) <= options.max_pixels) return;
  const std::string size = std::to_string(width) + " x " + std::to_string(height);
  throw IoError(
      "'" + path + "': " + size + " is too large: " +
      (pixels ? std::to_string(*pixels) + " pixels" : std::string("the size overflows")) +
      ", the limit is " + std::to_string(options.max_pixels) + " pixels" +
      (options.max_pixels_hint.empty() ? "" : " (" + options.max_pixels_hint + " raises it)"));
}

/// Reads an image, keeping its channel count and its type (8-bit stays u8, 16-bit
/// u16, half/float become f32, other types are converted to the nearest of these), with
/// the EXIF orientation applied and the ICC profile kept.
/// \throw IoError naming the file: missing, unreadable, malformed, truncated or damaged
///   (also when the decoder reports damage after decoding, as libjpeg does for a
///   truncated JPEG), or above the pixel limit; InvalidOption (ImageReadOptions::validate).
Image read_image(const std::string& path, const ImageReadOptions& options = {});

/// Writes an image; the format follows the extension. The file is written under a
/// temporary name and renamed, so a failure never leaves a half-written file.
/// \throw IoError naming the file (also if the format cannot hold the type/channels);
///   InvalidInput on an image whose data does not match its size.
void write_image(const std::string& path, const Image& image);

/// Checks, without writing anything, that write_image can write `path`'s format: it has
/// an extension and a writer for it exists. \throw IoError naming the file.
void check_image_format(const std::string& path);

/// Checks that `path` can name a warp map (write_warp_map writes OpenEXR, so the
/// extension must be .exr). \throw IoError naming the file.
void check_warp_map_format(const std::string& path);

/// Writes a map as a 2-channel 32-bit float OpenEXR file (channels "x", "y", lossless ZIP; the
/// source size in the attributes framefield:source_width / framefield:source_height), under a
/// temporary name renamed at the end. \throw IoError naming the file; InvalidInput on a map
/// whose data does not match its size.
void write_warp_map(const std::string& path, const WarpMap& map);

/// Reads a map written by write_warp_map. \throw IoError naming the file if it cannot be read,
/// has no "x" and "y" channels, lacks the source size attributes, or the map or the source
/// it records is above options.max_pixels; InvalidOption (ImageReadOptions::validate).
WarpMap read_warp_map(const std::string& path, const ImageReadOptions& options = {});

}  // namespace framefield
