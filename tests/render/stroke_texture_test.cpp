#include "framefield/render/stroke_texture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "framefield/core/error.h"
#include "framefield/core/frame.h"

using namespace framefield;

namespace {
double wrapped(double d, int n) {
  d = std::fmod(d, n);
  if (d > 0.5 * n) d -= n;
  if (d < -0.5 * n) d += n;
  return d;
}
}  // namespace

TEST(StrokeTexture, BlueNoiseWithUnitLineDensity) {
  StrokeTextureOptions o;
  const StrokeTexture tex(o);
  const auto& s = tex.strokes();
  ASSERT_GT(s.size(), 20u);
  double total = 0.0;
  for (const auto& a : s) total += 2.0 * a.half.norm();
  EXPECT_NEAR(total / (tex.tile() * tex.tile()), 1.0, 1e-9);
  // Mean length close to the requested one, nearly horizontal strokes.
  EXPECT_NEAR(total / s.size(), o.length, 0.15 * o.length);
  for (const auto& a : s)
    EXPECT_LE(std::abs(a.half(1)), std::sin(3.01 * M_PI / 180) * a.half.norm());
  // Dart-throwing distance holds between every pair (periodically).
  for (size_t i = 0; i < s.size(); ++i)
    for (size_t j = i + 1; j < s.size(); ++j) {
      const double dx = wrapped(s[i].centre(0) - s[j].centre(0), tex.tile()) / o.length;
      const double dy = wrapped(s[i].centre(1) - s[j].centre(1), tex.tile()) / tex.gap();
      EXPECT_GE(dx * dx + dy * dy, 1.0 - 1e-12);
    }
}

TEST(StrokeTexture, CoverageIsOneOnAStrokeAndZeroFarAway) {
  const StrokeTexture tex;
  const Mat2 to_pixel = 16.0 * Mat2::Identity(), to_tex = to_pixel.inverse();
  const auto& s = tex.strokes()[0];
  EXPECT_NEAR(tex.coverage(s.centre, to_pixel, to_tex, 2.0), 1.0, 1e-12);
  // Periodic: one tile away is the same stroke.
  EXPECT_NEAR(tex.coverage(s.centre + Vec2(tex.tile(), -tex.tile()), to_pixel, to_tex, 2.0), 1.0,
              1e-12);
  // Half a pixel and one pixel beside the centre line.
  const Vec2 dir = s.half.normalized();
  const Vec2 normal(-dir(1), dir(0));
  EXPECT_NEAR(tex.coverage(s.centre + 0.5 * normal / 16.0, to_pixel, to_tex, 2.0), 1.0, 1e-9);
  EXPECT_NEAR(tex.coverage(s.centre + 1.0 * normal / 16.0, to_pixel, to_tex, 2.0), 0.5, 1e-9);
}

TEST(StrokeTexture, BadOptionsThrow) {
  StrokeTextureOptions o;
  o.tile = 0;
  EXPECT_THROW(StrokeTexture{o}, InvalidInput);
  o = StrokeTextureOptions();
  o.length = -1;
  EXPECT_THROW(StrokeTexture{o}, InvalidInput);
  o = StrokeTextureOptions();
  o.length_jitter = 1.5;
  EXPECT_THROW(StrokeTexture{o}, InvalidInput);
}

namespace {
// Every pixel of a w x h block at (x0, y0) but a triangle-ish ragged region: row j
// holds [x0 + j % 5, x0 + w - j % 3).
PixelSpans ragged_region(std::int64_t x0, std::int64_t y0, std::int64_t w, std::int64_t h) {
  PixelSpans r;
  r.x0 = x0;
  r.x1 = x0 + w - 1;
  r.y0 = y0;
  for (std::int64_t j = 0; j < h; ++j) {
    r.begin.push_back(x0 + j % 5);
    r.end.push_back(x0 + w - j % 3);
  }
  return r;
}
}  // namespace

TEST(StrokeTexture, SplatEqualsPerPixelCoverage) {
  const StrokeTexture tex;
  const PixelSpans region = ragged_region(37, -12, 90, 70);
  // Isotropic, rotated and sheared, strongly anisotropic, sparse and dense maps
  // (the last one takes the per-pixel path inside splat).
  std::vector<Mat2> maps;
  maps.push_back(Mat2::Identity() / 16.0);
  maps.push_back(rotation(0.7) * Eigen::Vector2d(1 / 9.0, 1 / 21.0).asDiagonal() *
                 (Mat2() << 1.0, 0.4, 0.0, 1.0).finished());
  maps.push_back(rotation(-1.2) * Eigen::Vector2d(1.0, 1 / 5.0).asDiagonal());
  maps.push_back(rotation(2.0) / 3.5);
  maps.push_back(rotation(0.3) * 5.0);
  for (size_t m = 0; m < maps.size(); ++m)
    for (double width : {0.8, 1.6, 4.0}) {
      const Mat2 T = maps[m], P = T.inverse();
      const Vec2 origin(3.3, -7.9);
      std::vector<float> values(static_cast<size_t>(90 * 70), 0.25f);
      tex.splat(origin, P, T, width, region, {values.data(), 90, region.x0});
      for (std::int64_t j = 0; j < region.rows(); ++j)
        for (std::int64_t x = region.x0; x <= region.x1; ++x) {
          const float got = values[static_cast<size_t>(j * 90 + x - region.x0)];
          if (x < region.begin[j] || x >= region.end[j]) {
            ASSERT_EQ(got, 0.25f) << "pixel outside the region changed";
            continue;
          }
          const Vec2 q(x + 0.5, region.y0 + j + 0.5);
          const double expected = std::max(0.25, tex.coverage(origin + T * q, P, T, width));
          ASSERT_NEAR(got, expected, 1e-6) << "map " << m << ", width " << width << ", pixel (" << x
                                           << ", " << region.y0 + j << ")";
        }
    }
}
