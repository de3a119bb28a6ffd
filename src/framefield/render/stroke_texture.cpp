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

// floor(v) and ceil(v) as integers, saturated at +-2^61 (NaN gives -2^61).
constexpr double kIndexLimit = 2305843009213693952.0;  // 2^61
std::int64_t floor_index(double v) {
  if (!(v > -kIndexLimit)) return -static_cast<std::int64_t>(kIndexLimit);
  if (!(v < kIndexLimit)) return static_cast<std::int64_t>(kIndexLimit);
  const std::int64_t i = static_cast<std::int64_t>(v);
  return static_cast<double>(i) > v ? i - 1 : i;
}
std::int64_t ceil_index(double v) {
  if (!(v > -kIndexLimit)) return -static_cast<std::int64_t>(kIndexLimit);
  if (!(v < kIndexLimit)) return static_cast<std::int64_t>(kIndexLimit);
  const std::int64_t i = static_cast<std::int64_t>(v);
  return static_cast<double>(i) < v ? i + 1 : i;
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
  o.validate();
  tile_ = o.tile;

  // Dart throwing of centres with the anisotropic distance, then lengths chosen so
  // that the total stroke length per unit area is exactly 1. The gap is tuned so
  // that the lengths come out near the requested mean.
  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const double ax = o.length;
  gap_ = 0.55;
  std::vector<Vec2> centres;
  // Centres by unit cell, so that a dart is compared only with the centres of the
  // cells within its distance (the same decisions as comparing with all of them).
  std::vector<std::vector<int>> grid(static_cast<size_t>(tile_) * tile_);
  auto cell_of = [&](double v) { return wrap_index(static_cast<int>(std::floor(v)), tile_); };
  for (int attempt = 0; attempt < 6; ++attempt) {
    centres.clear();
    for (auto& cell : grid) cell.clear();
    const int rx = std::min(static_cast<int>(std::ceil(ax)), tile_ / 2);
    const int ry = std::min(static_cast<int>(std::ceil(gap_)), tile_ / 2);
    const int nx = std::min(2 * rx + 1, tile_), ny = std::min(2 * ry + 1, tile_);
    int failures = 0;
    while (failures < o.max_failures) {
      const Vec2 c(uni(rng) * tile_, uni(rng) * tile_);
      bool ok = true;
      const int cx = cell_of(c(0)), cy = cell_of(c(1));
      for (int j = 0; ok && j < ny; ++j)
        for (int i = 0; ok && i < nx; ++i) {
          const int gx = wrap_index(cx - rx + i, tile_), gy = wrap_index(cy - ry + j, tile_);
          for (int id : grid[static_cast<size_t>(gy) * tile_ + gx]) {
            const Vec2& q = centres[id];
            const double dx = wrapped_delta(c(0), q(0), tile_) / ax;
            const double dy = wrapped_delta(c(1), q(1), tile_) / gap_;
            if (dx * dx + dy * dy < 1.0) {
              ok = false;
              break;
            }
          }
        }
      if (ok) {
        grid[static_cast<size_t>(cy) * tile_ + cx].push_back(static_cast<int>(centres.size()));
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

void StrokeTexture::splat(const Vec2& origin, const Mat2& to_pixel, const Mat2& to_texture,
                          double width, const PixelSpans& region,
                          const PixelBuffer& coverage) const {
  const std::int64_t rows = region.rows();
  if (rows == 0 || region.x1 < region.x0) return;
  // A stroke inks the pixels whose centres are closer than this to it.
  const double radius = 0.5 * (width + 1.0), r2 = radius * radius;
  // Pixels closer than this are covered wholly (band_coverage is 1).
  const double full = 0.5 * (width - 1.0), full2 = full > 0.0 ? full * full : -1.0;
  // Texture box of the region's pixel centres, grown by what a stroke can reach.
  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (int corner = 0; corner < 4; ++corner) {
    const Vec2 q(((corner & 1) ? region.x1 : region.x0) + 0.5,
                 region.y0 + 0.5 + ((corner & 2) ? rows - 1 : 0));
    const Vec2 t = origin + to_texture * q;
    lo = lo.cwiseMin(t);
    hi = hi.cwiseMax(t);
  }
  const double margin = reach_ + to_texture.norm() * radius;
  lo.array() -= margin;
  hi.array() += margin;
  std::int64_t pixels = 0;
  for (std::int64_t j = 0; j < rows; ++j)
    pixels += std::max<std::int64_t>(0, region.end[j] - region.begin[j]);
  const double cells =
      (std::floor(hi(0)) - std::floor(lo(0)) + 1.0) * (std::floor(hi(1)) - std::floor(lo(1)) + 1.0);
  const double far = std::max(lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff());
  if (!(cells <= 8.0 * static_cast<double>(pixels) + 64.0) || !(far < 1e9)) {
    // Strokes much denser than the pixels (or coordinates past int): per pixel,
    // which bounds the work by the pixels' count.
    for (std::int64_t j = 0; j < rows; ++j) {
      for (std::int64_t x = region.begin[j]; x < region.end[j]; ++x) {
        const Vec2 q(x + 0.5, region.y0 + j + 0.5);
        const float ink = static_cast<float>(
            this->coverage(origin + to_texture * q, to_pixel, to_texture, width));
        float& value = coverage.at(j, x);
        if (ink > value) value = ink;
      }
    }
    return;
  }
  const int x0 = static_cast<int>(std::floor(lo(0))), x1 = static_cast<int>(std::floor(hi(0)));
  const int y0 = static_cast<int>(std::floor(lo(1))), y1 = static_cast<int>(std::floor(hi(1)));
  for (int cy = y0; cy <= y1; ++cy) {
    const int wy = wrap_index(cy, tile_);
    for (int cx = x0; cx <= x1; ++cx) {
      const int wx = wrap_index(cx, tile_);
      const Vec2 shift(cx - wx, cy - wy);
      for (int id : cells_[static_cast<size_t>(wy) * tile_ + wx]) {
        const Stroke& s = strokes_[id];
        const Vec2 c = s.centre + shift - origin;
        const Vec2 a = to_pixel * (c - s.half), b = to_pixel * (c + s.half);
        // Rows whose pixel centres y0 + j + 0.5 lie within the radius of the stroke.
        const double ymin = std::min(a(1), b(1)) - radius, ymax = std::max(a(1), b(1)) + radius;
        const double xmin = std::min(a(0), b(0)) - radius, xmax = std::max(a(0), b(0)) + radius;
        const std::int64_t j0 = std::max<std::int64_t>(0, ceil_index(ymin - 0.5) - region.y0);
        const std::int64_t j1 =
            std::min<std::int64_t>(rows - 1, floor_index(ymax - 0.5) - region.y0);
        if (j0 > j1 || xmax < region.x0 + 0.5 || xmin > region.x1 + 0.5) continue;
        // In a row the stroke's pixels also lie in the band |n . (q - a)| < radius
        // around its line (n its unit normal), narrower than the box when slanted.
        const Vec2 d = b - a;
        const double dd = d.squaredNorm(), length = std::sqrt(dd);
        const double inv_dd = dd > 0.0 ? 1.0 / dd : 0.0;
        const Vec2 n = length > 0.0 ? Vec2(-d(1) / length, d(0) / length) : Vec2(0.0, 1.0);
        const bool use_band = std::abs(n(0)) > 0.05;
        const double half_extent = radius / std::abs(n(0)) + 1e-9;
        const double slope = use_band ? -n(1) / n(0) : 0.0;  // d (band centre x) / d y
        std::int64_t jb = j0, je = j1;
        if (use_band && std::abs(slope) > 1e-6) {
          // Rows where the band meets the region's columns [x0, x1] at all.
          const double y_lo = (region.x0 + 0.5 - half_extent - a(0)) / slope + a(1);
          const double y_hi = (region.x1 + 0.5 + half_extent - a(0)) / slope + a(1);
          jb = std::max(jb, ceil_index(std::min(y_lo, y_hi) - 0.5) - region.y0);
          je = std::min(je, floor_index(std::max(y_lo, y_hi) - 0.5) - region.y0);
        }
        for (std::int64_t j = jb; j <= je; ++j) {
          const double qy = region.y0 + j + 0.5;
          double lo_x = xmin, hi_x = xmax;
          if (use_band) {
            const double centre = a(0) + slope * (qy - a(1));
            lo_x = std::max(lo_x, centre - half_extent);
            hi_x = std::min(hi_x, centre + half_extent);
          }
          const std::int64_t begin = std::max(ceil_index(lo_x - 0.5), region.begin[j]);
          const std::int64_t end = std::min(floor_index(hi_x - 0.5) + 1, region.end[j]);
          const double ay = a(1) - qy;
          for (std::int64_t x = begin; x < end; ++x) {
            // Squared distance from the pixel centre to the segment (segment_distance).
            const double ax = a(0) - (x + 0.5);
            const double t = std::clamp(-(ax * d(0) + ay * d(1)) * inv_dd, 0.0, 1.0);
            const double ex = ax + t * d(0), ey = ay + t * d(1);
            const double dist2 = ex * ex + ey * ey;
            float ink;
            if (dist2 <= full2) {
              ink = 1.0f;  // the pixel lies wholly inside the stroke
            } else if (dist2 < r2) {
              ink = static_cast<float>(band_coverage(std::sqrt(dist2), width));
            } else {
              continue;  // no ink
            }
            float& value = coverage.at(j, x);
            if (ink > value) value = ink;
          }
        }
      }
    }
  }
}

}  // namespace framefield
