#pragma once
/// \file pixel_ops.h
/// Pixel operations shared by the codecs read directly and the OpenImageIO plugin, so that
/// both give the same pixels. Internal to the imageio module.

#include <cstdint>
#include <vector>

#include "framefield/core/image.h"

namespace framefield::detail {

/// The pixels as a viewer shows them: `orientation` is the EXIF / TIFF tag (1 as stored,
/// 2 mirrored, 3 turned 180 degrees, 4 flipped, 5 transposed, 6 turned 90 degrees clockwise,
/// 7 transversed, 8 turned 90 degrees counter-clockwise). 5 to 8 swap width and height; any
/// other value leaves the image as it is.
Image oriented(Image image, int orientation);

/// True if an ICC profile's colour space (header bytes 16-19) fits the channels: 'GRAY' for
/// grey (+ alpha), 'RGB ' for RGB (+ alpha). A mismatched profile (a grey photo's profile on
/// an RGB picture drawn from it) is dropped rather than written.
bool profile_fits(const std::vector<std::uint8_t>& icc, int channels);

/// Colour composited over black (alpha dropped), same type: for formats without alpha.
Image composite_over_black(const Image& image);

}  // namespace framefield::detail
