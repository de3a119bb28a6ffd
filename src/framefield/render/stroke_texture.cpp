#include "framefield/render/stroke_texture.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "framefield/core/error.h"
#include "framefield/core/frame.h"

namespace framefield {
namespace {

int wrap_index(int i, int n) {
  return ((i % n) + n) % n;
}

double wrapped_delta(double a, double b, int n) {
  double d = std::fmod(a - b, static_cast<double>(n));
  if (d > 0.5 * n) d -= n;
  if (d < -0.5 * n) d += n;
  return d;
}

// Distance from the origin to the segment [a, b].
double segment_distance(const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double dd = d.squaredNorm();
  const double t = dd > 0.0 ? std::clamp(-a.dot(d) / dd, 0.0, 1.0) : 0.0;
  return (a + t * d).norm();
}

}  // namespace

StrokeTexture::StrokeTexture(const StrokeTextureOptions& o) {
  if (o.tile < 1 || o.tile > 256)
    throw InvalidInput("StrokeTexture: options.tile must be in [1, 256], got " +
                       std::to_string(o.tile));
  if (!(o.length > 0.0) || !(o.length <= o.tile))
    throw InvalidInput("StrokeTexture: options.length must be in (0, tile], got " +
                       std::to_string(o.length));
  if (!(o.length_jitter >= 0.0 && o.length_jitter < 1.0))
    throw InvalidInput("StrokeTexture: options.length_jitter must be in [0, 1)");
  if (!(o.angle_jitter_deg >= 0.0 && o.angle_jitter_deg <= 45.0))
    throw InvalidInput("StrokeTexture: options.angle_jitter_deg must be in [0, 45]");
  if (o.max_failures < 1) throw InvalidInput("StrokeTexture: options.max_failures must be >= 1");
  tile_ = o.tile;

  // Dart throwing of centres with the anisotropic distance, then lengths chosen so
  // that the total stroke length per unit area is exactly 1. The gap is tuned so
  // that the lengths come out near the requested mean.
  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const double ax = o.length;
  gap_ = 0.55;
  std::vector<Vec2> centres;
  for (int attempt = 0; attempt < 6; ++attempt) {
    centres.clear();
    int failures = 0;
    while (failures < o.max_failures) {
      const Vec2 c(uni(rng) * tile_, uni(rng) * tile_);
      bool ok = true;
      for (const Vec2& q : centres) {
        const double dx = wrapped_delta(c(0), q(0), tile_) / ax;
        const double dy = wrapped_delta(c(1), q(1), tile_) / gap_;
        if (dx * dx + dy * dy < 1.0) {
          ok = false;
          break;
        }
      }
      if (ok) {
        centres.push_back(c);
        failures = 0;
      } else {
        ++failures;
      }
    }
    // Mean length needed for a line density of 1: tile^2 / count.
    const double needed = static_cast<double>(tile_) * tile_ / centres.size();
    if (std::abs(needed / o.length - 1.0) < 0.05) break;
    gap_ *= o.length / needed;  // the count grows like 1 / gap
  }

  std::vector<double> lengths(centres.size());
  double total = 0.0;
  for (double& l : lengths) {
    l = 1.0 + o.length_jitter * (2.0 * uni(rng) - 1.0);
    total += l;
  }
  const double unit = static_cast<double>(tile_) * tile_ / total;
  const double jitter = o.angle_jitter_deg * kPi / 180.0;
  strokes_.resize(centres.size());
  reach_ = 0.0;
  cells_.assign(static_cast<size_t>(tile_) * tile_, {});
  for (size_t i = 0; i < centres.size(); ++i) {
    const double a = jitter * (2.0 * uni(rng) - 1.0);
    const double h = 0.5 * unit * lengths[i];
    strokes_[i].centre = centres[i];
    strokes_[i].half = Vec2(h * std::cos(a), h * std::sin(a));
    reach_ = std::max(reach_, h);
    const int cx = std::min(tile_ - 1, static_cast<int>(centres[i](0)));
    const int cy = std::min(tile_ - 1, static_cast<int>(centres[i](1)));
    cells_[static_cast<size_t>(cy) * tile_ + cx].push_back(static_cast<int>(i));
  }
}

double StrokeTexture::coverage(const Vec2& p, const Mat2& to_pixel, const Mat2& to_texture,
                               double width) const {
  // Texture radius that a pixel distance of width / 2 + 1 can reach.
  const double pixel_reach = 0.5 * width + 1.0;
  const double r_tex = std::min(reach_ + to_texture.norm() * pixel_reach, reach_ + 3.0);
  const int x0 = static_cast<int>(std::floor(p(0) - r_tex)),
            x1 = static_cast<int>(std::floor(p(0) + r_tex));
  const int y0 = static_cast<int>(std::floor(p(1) - r_tex)),
            y1 = static_cast<int>(std::floor(p(1) + r_tex));
  double best = std::numeric_limits<double>::infinity();
  for (int cy = y0; cy <= y1; ++cy) {
    const int wy = wrap_index(cy, tile_);
    const double sy = cy - wy;
    for (int cx = x0; cx <= x1; ++cx) {
      const int wx = wrap_index(cx, tile_);
      const Vec2 shift(cx - wx, sy);
      for (int id : cells_[static_cast<size_t>(wy) * tile_ + wx]) {
        const Stroke& s = strokes_[id];
        const Vec2 c = s.centre + shift - p;
        const double d = segment_distance(to_pixel * (c - s.half), to_pixel * (c + s.half));
        best = std::min(best, d);
      }
    }
  }
  return std::isfinite(best) ? band_coverage(best, width) : 0.0;
}

}  // namespace framefield
