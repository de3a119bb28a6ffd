#pragma once
/// \file hatch_shading.h
/// Per-pixel ink of the two hatching layers at both scales; shared by the planar
/// (hatch.h) and the 3D (hatch_render.h) pictures. Internal to the render module.

#include <memory>
#include <vector>

#include "framefield/render/hatch.h"
#include "framefield/render/stroke_texture.h"

namespace framefield {

/// Ink coverage of one pixel, in [0, 1], per scale.
struct HatchInk {
  double thick = 0.0;
  double thin = 0.0;
};

/// Evaluates the hatching of a pixel from its hatch coordinates.
class HatchShader {
 public:
  /// \throw InvalidOption on bad options (HatchOptions::validate).
  explicit HatchShader(const HatchOptions& options);

  /// \param uv hatch coordinates of the pixel centre in layer 0 and layer 1.
  /// \param A d uv / d pixel of each layer (2 x 2), constant over a face.
  HatchInk shade(const Vec2 uv[2], const Mat2 A[2]) const;

  /// The ink of every pixel of `region` where the hatch coordinates are affine in
  /// the pixel position (a planar face): uv = uv0 + A (q - q0) at the pixel centre q.
  /// Equal to shade() at every pixel centre, but each stroke is drawn once over the
  /// pixels it reaches.
  /// \param thick, thin receive the ink of the region's pixels (others are kept).
  /// \param scratch working memory, reused between calls.
  void shade_region(const Vec2& q0, const Vec2 uv0[2], const Mat2 A[2], const PixelSpans& region,
                    const PixelBuffer& thick, const PixelBuffer& thin,
                    std::vector<float>& scratch) const;

  /// Composites the ink over an RGB colour in [0, 1] (fine layer first, then thick).
  void composite(const HatchInk& ink, double rgb[3]) const;

 private:
  // One family at one scale, mapped into its texture (lines along texture x).
  struct FamilyMap {
    Vec2 p;                   // texture coordinates of the point
    Mat2 to_texture;          // d texture / d pixel
    double spacing_px = 0.0;  // pixels between the lines
    bool drawn = false;       // false: degenerate, no ink
  };
  FamilyMap map_family(int layer, const Vec2& uv, const Mat2& A, double scale) const;
  double exact_ink(int layer, const FamilyMap& m, double width) const;
  double family(int layer, const Vec2& uv, const Mat2& A, double scale, double width) const;
  void shade_family(int layer, const Vec2& q0, const Vec2& uv0, const Mat2& A, double scale,
                    double width, const PixelSpans& region, const PixelBuffer& ink,
                    std::vector<float>& scratch) const;

  HatchOptions options_;
  std::shared_ptr<const StrokeTexture> texture_[2];  // shared between shaders of equal options
};

}  // namespace framefield
