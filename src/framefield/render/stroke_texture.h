#pragma once
/// \file stroke_texture.h
/// A periodic texture of short, nearly horizontal strokes placed by dart throwing
/// (blue noise), used to draw one hatching family (paper §4). Strokes are
/// evaluated analytically, so a picture is anti-aliased at any scale.

#include <cstdint>
#include <vector>

#include "framefield/core/types.h"

namespace framefield {

/// Pixels of a picture region, row by row: row j (picture row y0 + j) holds the pixels
/// x in [begin[j], end[j]) (picture columns; empty when end <= begin), all in
/// [x0, x1].
struct PixelSpans {
  std::int64_t x0 = 0, x1 = -1, y0 = 0;
  std::vector<std::int64_t> begin, end;
  std::int64_t rows() const { return static_cast<std::int64_t>(begin.size()); }
};

/// Values over the pixels of a region: pixel (x, y0 + j) is data[j * stride + x - x_origin].
struct PixelBuffer {
  float* data = nullptr;
  std::int64_t stride = 0;    ///< elements between rows
  std::int64_t x_origin = 0;  ///< picture column of data[j * stride]
  /// The value of pixel x in row j (x >= x_origin).
  float& at(std::int64_t j, std::int64_t x) const { return data[j * stride + (x - x_origin)]; }
};

struct StrokeTextureOptions {
  int tile = 16;                  ///< period of the texture in hatch units (both axes)
  double length = 2.0;            ///< mean stroke length in hatch units
  double length_jitter = 0.25;    ///< relative spread of the lengths (uniform)
  double angle_jitter_deg = 3.0;  ///< spread of the stroke angles around the x axis
  int max_failures = 3000;        ///< dart throwing stops after this many rejections in a row
  unsigned seed = 1;

  /// Checks the ranges: tile in [1, 256], length in (0, tile], length_jitter in [0, 1),
  /// angle_jitter_deg in [0, 45], max_failures >= 1 (StrokeTexture calls it).
  /// \throw InvalidOption naming the first field out of range.
  void validate() const;
};

/// Strokes along texture x whose total length per unit area is 1, so that the
/// texture reads as a hatching with one line per hatch unit along y. Centres keep an
/// anisotropic blue-noise distance: (dx / length)^2 + (dy / gap)^2 >= 1 (periodic).
class StrokeTexture {
 public:
  /// \throw InvalidOption on out-of-range options (StrokeTextureOptions::validate).
  explicit StrokeTexture(const StrokeTextureOptions& options = {});

  struct Stroke {
    Vec2 centre;  ///< in [0, tile)^2
    Vec2 half;    ///< half of the stroke vector (centre +- half are the end points)
  };
  const std::vector<Stroke>& strokes() const { return strokes_; }
  int tile() const { return tile_; }
  /// Minimum distance along y of two stroke centres that overlap in x (the dart radius).
  double gap() const { return gap_; }

  /// Ink coverage in [0, 1] of a pixel whose centre has texture coordinates `p`.
  /// \param to_pixel maps a texture displacement to a pixel displacement (2 x 2).
  /// \param to_texture its inverse (pixel -> texture).
  /// \param width stroke width in pixels.
  double coverage(const Vec2& p, const Mat2& to_pixel, const Mat2& to_texture, double width) const;

  /// The same coverage for every pixel of `region` at once, for an affine map: the
  /// pixel centre q (picture pixels) has texture coordinates origin + to_texture q.
  /// Each stroke is drawn over the pixels it reaches, so the cost follows the ink,
  /// not the pixels times the strokes near them. Sets each pixel's value to the
  /// larger of it and the coverage.
  void splat(const Vec2& origin, const Mat2& to_pixel, const Mat2& to_texture, double width,
             const PixelSpans& region, const PixelBuffer& coverage) const;

 private:
  int tile_ = 8;
  double gap_ = 1.0;
  double reach_ = 1.0;  // longest half stroke
  std::vector<Stroke> strokes_;
  std::vector<std::vector<int>> cells_;  // tile x tile cells of unit size, stroke ids by centre
};

/// Area-exact coverage of a pixel (a unit box, 1D profile) by a band of `width`
/// pixels whose centre line is at distance `d` from the pixel centre.
inline double band_coverage(double d, double width) {
  const double lo = d - 0.5 > -0.5 * width ? d - 0.5 : -0.5 * width;
  const double hi = d + 0.5 < 0.5 * width ? d + 0.5 : 0.5 * width;
  return hi > lo ? (hi - lo > 1.0 ? 1.0 : hi - lo) : 0.0;
}

}  // namespace framefield
