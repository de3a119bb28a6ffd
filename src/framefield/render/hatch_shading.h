#pragma once
/// \file hatch_shading.h
/// Per-pixel ink of the two hatching layers at both scales; shared by the planar
/// (hatch.h) and the 3D (hatch_render.h) pictures. Internal to the render module.

#include <memory>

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
  /// \throw InvalidInput on bad options (check_hatch_options).
  explicit HatchShader(const HatchOptions& options);

  /// \param uv hatch coordinates of the pixel centre in layer 0 and layer 1.
  /// \param A d uv / d pixel of each layer (2 x 2), constant over a face.
  HatchInk shade(const Vec2 uv[2], const Mat2 A[2]) const;

  /// Composites the ink over an RGB colour in [0, 1] (fine layer first, then thick).
  void composite(const HatchInk& ink, double rgb[3]) const;

 private:
  double family(int layer, const Vec2& uv, const Mat2& A, double scale, double width) const;

  HatchOptions options_;
  std::unique_ptr<StrokeTexture> texture_[2];
};

}  // namespace framefield
