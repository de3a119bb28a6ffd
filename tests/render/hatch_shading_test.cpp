#include "framefield/render/hatch_shading.h"

#include <gtest/gtest.h>

#include <vector>

#include "framefield/core/frame.h"

using namespace framefield;

// shade_region (each stroke drawn over the pixels it reaches) must give what
// shade() gives at every pixel centre, in every regime of the prefilter: exact ink
// (coarse), exact blended with the mean (2.2 px between fine lines) and the mean
// alone (1 px), for strokes and lines, on a slanted anisotropic affine map.
TEST(HatchShader, RegionEqualsPerPixelShading) {
  PixelSpans region;
  region.x0 = 5;
  region.x1 = 84;
  region.y0 = 11;
  for (int j = 0; j < 60; ++j) {  // a triangle
    region.begin.push_back(5 + j);
    region.end.push_back(85);
  }
  const Vec2 q0(20.0, 30.0);
  for (HatchStyle style : {HatchStyle::strokes, HatchStyle::lines})
    for (double spacing : {16.0, 11.0, 5.0}) {
      HatchOptions o;
      o.style = style;
      o.spacing = spacing;
      const HatchShader shader(o);
      // d uv / d pixel of both layers: a rotated, sheared frame of size `spacing`.
      const Mat2 F = spacing * rotation(0.6) * (Mat2() << 1.3, 0.5, 0.0, 0.8).finished();
      const Mat2 A[2] = {F.inverse(), (F * rotation(0.5 * kPi)).inverse()};
      const Vec2 uv0[2] = {Vec2(0.3, 1.7), Vec2(-2.1, 0.4)};
      const std::int64_t stride = region.x1 - region.x0 + 1;
      std::vector<float> thick(static_cast<size_t>(stride * region.rows()), -1.0f),
          thin(thick.size(), -1.0f), scratch;
      shader.shade_region(q0, uv0, A, region, {thick.data(), stride, region.x0},
                          {thin.data(), stride, region.x0}, scratch);
      for (std::int64_t j = 0; j < region.rows(); ++j)
        for (std::int64_t x = region.x0; x <= region.x1; ++x) {
          const size_t k = static_cast<size_t>(j * stride + x - region.x0);
          if (x < region.begin[j]) {
            ASSERT_EQ(thick[k], -1.0f) << "pixel outside the region changed";
            continue;
          }
          const Vec2 q(x + 0.5, region.y0 + j + 0.5);
          const Vec2 uv[2] = {uv0[0] + A[0] * (q - q0), uv0[1] + A[1] * (q - q0)};
          const HatchInk ink = shader.shade(uv, A);
          ASSERT_NEAR(thick[k], ink.thick, 1e-6)
              << "spacing " << spacing << " at " << x << ", " << q(1);
          ASSERT_NEAR(thin[k], ink.thin, 1e-6)
              << "spacing " << spacing << " at " << x << ", " << q(1);
        }
    }
}
