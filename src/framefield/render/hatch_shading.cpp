#include "framefield/render/hatch_shading.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "framefield/core/error.h"

namespace framefield {
namespace {

// Below this many pixels per line the exact ink is blended into its mean, so that
// dense hatching reads as a tone instead of aliasing.
constexpr double kBlendStart = 3.0;
constexpr double kBlendEnd = 1.5;

double prefiltered(double exact, double spacing_px, double width) {
  if (spacing_px >= kBlendStart) return exact;
  const double mean = std::min(1.0, width / spacing_px);
  const double t = std::clamp((kBlendStart - spacing_px) / (kBlendStart - kBlendEnd), 0.0, 1.0);
  return (1.0 - t) * exact + t * mean;
}

}  // namespace

void check_hatch_options(const HatchOptions& o, const char* who) {
  auto bad = [&](const char* name, double value, const char* range) {
    throw InvalidInput(std::string(who) + ": options." + name + " must be " + range + ", got " +
                       std::to_string(value));
  };
  if (!(o.spacing > 0.0) || !std::isfinite(o.spacing)) bad("spacing", o.spacing, "> 0 and finite");
  if (!(o.fine_ratio > 0.0 && o.fine_ratio <= 1.0)) bad("fine_ratio", o.fine_ratio, "in (0, 1]");
  if (!(o.thick_width > 0.0) || !std::isfinite(o.thick_width))
    bad("thick_width", o.thick_width, "> 0 and finite");
  if (!(o.thin_width > 0.0) || !std::isfinite(o.thin_width))
    bad("thin_width", o.thin_width, "> 0 and finite");
  if (!(o.stroke_length > 0.0 && o.stroke_length <= 8.0))
    bad("stroke_length", o.stroke_length, "in (0, 8]");
}

HatchShader::HatchShader(const HatchOptions& options) : options_(options) {
  check_hatch_options(options, "HatchShader");
  if (options.style == HatchStyle::strokes)
    for (int l = 0; l < 2; ++l) {
      StrokeTextureOptions t;
      t.length = options.stroke_length;
      t.seed = options.seed * 2u + static_cast<unsigned>(l);
      texture_[l] = std::make_unique<StrokeTexture>(t);
    }
}

double HatchShader::family(int layer, const Vec2& uv, const Mat2& A, double scale,
                           double width) const {
  // Texture coordinates with the lines along texture x: layer 0 draws iso-lines of
  // uv(1), layer 1 those of uv(0).
  Vec2 p;
  Mat2 to_texture;
  if (layer == 0) {
    p = scale * uv;
    to_texture = scale * A;
  } else {
    p = scale * Vec2(uv(1), uv(0));
    to_texture.row(0) = scale * A.row(1);
    to_texture.row(1) = scale * A.row(0);
  }
  const double g = to_texture.row(1).norm();  // lines per pixel across the family
  if (!(g > 0.0) || !std::isfinite(g)) return 0.0;
  const double spacing_px = 1.0 / g;
  double exact;
  if (options_.style == HatchStyle::lines) {
    exact = band_coverage(std::abs(p(1) - std::round(p(1))) * spacing_px, width);
  } else {
    const double det = to_texture.determinant();
    if (!(std::abs(det) > 0.0) || !std::isfinite(det)) return 0.0;
    const Vec2 offset = scale == 1.0 ? Vec2(0.0, 0.0) : Vec2(5.37, 2.71);
    exact = texture_[layer]->coverage(p + offset, to_texture.inverse(), to_texture, width);
  }
  return prefiltered(exact, spacing_px, width);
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

void HatchShader::composite(const HatchInk& ink, double rgb[3]) const {
  for (int c = 0; c < 3; ++c) {
    rgb[c] += ink.thin * (options_.thin_color[c] / 255.0 - rgb[c]);
    rgb[c] += ink.thick * (options_.thick_color[c] / 255.0 - rgb[c]);
  }
}

}  // namespace framefield
