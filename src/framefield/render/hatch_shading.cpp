#include "framefield/render/hatch_shading.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <mutex>
#include <string>

#include "framefield/core/error.h"

namespace framefield {
namespace {

// Below this many pixels per line the exact ink is blended into its mean, so that
// dense hatching reads as a tone instead of aliasing.
constexpr double kBlendStart = 3.0;
constexpr double kBlendEnd = 1.5;

// The stroke texture of `options`, made once per process for the last few option
// sets (making one takes milliseconds, as much as hatching a small picture).
std::shared_ptr<const StrokeTexture> shared_texture(const StrokeTextureOptions& o) {
  struct Entry {
    double length;
    unsigned seed;
    std::shared_ptr<const StrokeTexture> texture;
  };
  static std::mutex mutex;
  static std::deque<Entry> cache;
  const StrokeTextureOptions defaults;
  const bool cacheable = o.tile == defaults.tile && o.length_jitter == defaults.length_jitter &&
                         o.angle_jitter_deg == defaults.angle_jitter_deg &&
                         o.max_failures == defaults.max_failures;
  if (!cacheable) return std::make_shared<const StrokeTexture>(o);
  const std::lock_guard<std::mutex> lock(mutex);
  for (const Entry& e : cache)
    if (e.length == o.length && e.seed == o.seed) return e.texture;
  cache.push_back({o.length, o.seed, std::make_shared<const StrokeTexture>(o)});
  if (cache.size() > 8) cache.pop_front();
  return cache.back().texture;
}

// Weight of the mean ink in the prefiltered ink (1 - t) exact + t mean.
double mean_weight(double spacing_px) {
  if (spacing_px >= kBlendStart) return 0.0;
  return std::clamp((kBlendStart - spacing_px) / (kBlendStart - kBlendEnd), 0.0, 1.0);
}

double mean_ink(double spacing_px, double width) {
  return std::min(1.0, width / spacing_px);
}

}  // namespace

HatchShader::HatchShader(const HatchOptions& options) : options_(options) {
  options.validate();
  if (options.style == HatchStyle::strokes)
    for (int l = 0; l < 2; ++l) {
      StrokeTextureOptions t;
      t.length = options.stroke_length;
      t.seed = options.seed * 2u + static_cast<unsigned>(l);
      texture_[l] = shared_texture(t);
    }
}

HatchShader::FamilyMap HatchShader::map_family(int layer, const Vec2& uv, const Mat2& A,
                                               double scale) const {
  // Texture coordinates with the lines along texture x: layer 0 draws iso-lines of
  // uv(1), layer 1 those of uv(0).
  FamilyMap m;
  if (layer == 0) {
    m.p = scale * uv;
    m.to_texture = scale * A;
  } else {
    m.p = scale * Vec2(uv(1), uv(0));
    m.to_texture.row(0) = scale * A.row(1);
    m.to_texture.row(1) = scale * A.row(0);
  }
  if (scale != 1.0) m.p += Vec2(5.37, 2.71);    // the fine layer's strokes apart from the coarse
  const double g = m.to_texture.row(1).norm();  // lines per pixel across the family
  if (!(g > 0.0) || !std::isfinite(g)) return m;
  m.spacing_px = 1.0 / g;
  if (options_.style == HatchStyle::strokes) {
    const double det = m.to_texture.determinant();
    if (!(std::abs(det) > 0.0) || !std::isfinite(det)) return m;
  }
  m.drawn = true;
  return m;
}

double HatchShader::exact_ink(int layer, const FamilyMap& m, double width) const {
  if (options_.style == HatchStyle::lines)
    return band_coverage(std::abs(m.p(1) - std::round(m.p(1))) * m.spacing_px, width);
  return texture_[layer]->coverage(m.p, m.to_texture.inverse(), m.to_texture, width);
}

double HatchShader::family(int layer, const Vec2& uv, const Mat2& A, double scale,
                           double width) const {
  const FamilyMap m = map_family(layer, uv, A, scale);
  if (!m.drawn) return 0.0;
  const double t = mean_weight(m.spacing_px);
  const double exact = t < 1.0 ? exact_ink(layer, m, width) : 0.0;
  return (1.0 - t) * exact + t * mean_ink(m.spacing_px, width);
}

HatchInk HatchShader::shade(const Vec2 uv[2], const Mat2 A[2]) const {
  HatchInk ink;
  for (int l = 0; l < 2; ++l) {
    ink.thick = std::max(ink.thick, family(l, uv[l], A[l], 1.0, options_.thick_width));
    if (options_.draw_fine)
      ink.thin = std::max(ink.thin,
                          family(l, uv[l], A[l], 1.0 / options_.fine_ratio, options_.thin_width));
  }
  return ink;
}

void HatchShader::shade_family(int layer, const Vec2& q0, const Vec2& uv0, const Mat2& A,
                               double scale, double width, const PixelSpans& region,
                               const PixelBuffer& ink, std::vector<float>& scratch) const {
  const FamilyMap m = map_family(layer, uv0, A, scale);
  if (!m.drawn) return;  // no ink: the max with 0 changes nothing
  const double t = mean_weight(m.spacing_px);
  const Vec2 origin = m.p - m.to_texture * q0;  // texture coordinates of pixel position (0, 0)
  // The exact ink goes straight into `ink` when it is not blended with the mean.
  PixelBuffer exact = ink;
  if (t > 0.0 && t < 1.0) {
    exact.stride = region.x1 - region.x0 + 1;
    exact.x_origin = region.x0;
    scratch.assign(static_cast<size_t>(exact.stride * region.rows()), 0.0f);
    exact.data = scratch.data();
  }
  if (t < 1.0) {
    if (options_.style == HatchStyle::strokes) {
      texture_[layer]->splat(origin, m.to_texture.inverse(), m.to_texture, width, region, exact);
    } else {
      FamilyMap at = m;
      for (std::int64_t j = 0; j < region.rows(); ++j) {
        for (std::int64_t x = region.begin[j]; x < region.end[j]; ++x) {
          at.p = origin + m.to_texture * Vec2(x + 0.5, region.y0 + j + 0.5);
          float& value = exact.at(j, x);
          value = std::max(value, static_cast<float>(exact_ink(layer, at, width)));
        }
      }
    }
  }
  if (t == 0.0) return;
  const float mean = static_cast<float>(t * mean_ink(m.spacing_px, width));
  const float keep = static_cast<float>(1.0 - t);
  for (std::int64_t j = 0; j < region.rows(); ++j) {
    for (std::int64_t x = region.begin[j]; x < region.end[j]; ++x)
      ink.at(j, x) = std::max(ink.at(j, x), t < 1.0 ? keep * exact.at(j, x) + mean : mean);
  }
}

void HatchShader::shade_region(const Vec2& q0, const Vec2 uv0[2], const Mat2 A[2],
                               const PixelSpans& region, const PixelBuffer& thick,
                               const PixelBuffer& thin, std::vector<float>& scratch) const {
  for (std::int64_t j = 0; j < region.rows(); ++j) {
    for (std::int64_t x = region.begin[j]; x < region.end[j]; ++x)
      thick.at(j, x) = thin.at(j, x) = 0.0f;
  }
  for (int l = 0; l < 2; ++l) {
    shade_family(l, q0, uv0[l], A[l], 1.0, options_.thick_width, region, thick, scratch);
    if (options_.draw_fine)
      shade_family(l, q0, uv0[l], A[l], 1.0 / options_.fine_ratio, options_.thin_width, region,
                   thin, scratch);
  }
}

void HatchShader::composite(const HatchInk& ink, double rgb[3]) const {
  for (int c = 0; c < 3; ++c) {
    rgb[c] += ink.thin * (options_.thin_color[c] / 255.0 - rgb[c]);
    rgb[c] += ink.thick * (options_.thick_color[c] / 255.0 - rgb[c]);
  }
}

}  // namespace framefield
