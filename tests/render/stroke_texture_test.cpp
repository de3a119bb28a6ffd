#include "framefield/render/stroke_texture.h"

#include <gtest/gtest.h>

#include <cmath>

#include "framefield/core/error.h"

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
