#include "framefield/render/hatch.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "framefield/core/error.h"
#include "framefield/core/triangle_raster.h"
#include "framefield/render/hatch_shading.h"
#include "framefield/render/hatch_uv.h"

namespace framefield {
namespace {

void check_background(const Image& bg, const char* who) {
  if (bg.width <= 0 || bg.height <= 0)
    throw InvalidInput(std::string(who) + ": background is empty (" + std::to_string(bg.width) +
                       " x " + std::to_string(bg.height) + ")");
  if (bg.channels < 1 || bg.channels > 4)
    throw InvalidInput(std::string(who) + ": background has " + std::to_string(bg.channels) +
                       " channels, expected 1 to 4");
  const size_t expected = bg.pixel_count() * bg.channels * bytes_per_channel(bg.type);
  if (bg.data.size() != expected)
    throw InvalidInput(std::string(who) + ": background data has " +
                       std::to_string(bg.data.size()) + " bytes, expected " +
                       std::to_string(expected) + " for its size, channels and type");
}

double channel_value(const Image& bg, size_t index) {
  switch (bg.type) {
    case PixelType::u8:
      return bg.pixels<std::uint8_t>()[index] / 255.0;
    case PixelType::u16:
      return bg.pixels<std::uint16_t>()[index] / 65535.0;
    default: {
      const float v = bg.pixels<float>()[index];
      return std::isnan(v) ? 0.0 : std::clamp(static_cast<double>(v), 0.0, 1.0);
    }
  }
}

std::uint8_t to_u8(double v) {
  return static_cast<std::uint8_t>(255.0 * std::clamp(v, 0.0, 1.0) + 0.5);
}

// Pixel i of the background as RGBA in [0, 1].
void background_rgba(const Image& bg, size_t i, double rgba[4]) {
  const size_t base = i * bg.channels;
  if (bg.channels <= 2) {
    rgba[0] = rgba[1] = rgba[2] = channel_value(bg, base);
    rgba[3] = bg.channels == 2 ? channel_value(bg, base + 1) : 1.0;
  } else {
    for (int c = 0; c < 3; ++c) rgba[c] = channel_value(bg, base + c);
    rgba[3] = bg.channels == 4 ? channel_value(bg, base + 3) : 1.0;
  }
}

// The ink over one background pixel, written as RGB or RGBA u8 to `out`.
void composite_pixel(const HatchShader& shader, const double rgba[4], double thick, double thin,
                     bool alpha, std::uint8_t* out) {
  double rgb[3] = {rgba[0], rgba[1], rgba[2]};
  if (alpha) {
    // Straight alpha: ink is opaque, so the result's alpha grows with the ink.
    const double a = rgba[3];
    const double ink_alpha = 1.0 - (1.0 - thin) * (1.0 - thick);
    const double out_alpha = ink_alpha + a * (1.0 - ink_alpha);
    double ink_rgb[3] = {0.0, 0.0, 0.0};
    shader.composite({thick, thin}, ink_rgb);
    // ink_rgb holds the premultiplied ink colour over black.
    for (int c = 0; c < 3; ++c)
      rgb[c] = out_alpha > 0.0 ? (ink_rgb[c] + rgb[c] * a * (1.0 - ink_alpha)) / out_alpha : 0.0;
    out[3] = to_u8(out_alpha);
  } else {
    shader.composite({thick, thin}, rgb);
  }
  for (int c = 0; c < 3; ++c) out[c] = to_u8(rgb[c]);
}

constexpr std::int64_t kBandRows = 64;  // picture rows shaded together by one thread

// A face ready for shading: its corners in pixels, the inverse edge matrix and the
// affine hatch coordinates of both layers; rows [y0, y1] and columns [x0, x1] hold
// the candidate pixels.
struct PlanarFace {
  Vec2 p0;
  Mat2 Einv;
  Mat2 A[2];
  Vec2 uv0[2];
  std::int64_t x0 = 0, x1 = -1, y0 = 0, y1 = -1;
};

std::vector<PlanarFace> planar_faces(const TriMesh& mesh, const HatchUV& uv, std::int64_t W,
                                     std::int64_t H) {
  std::vector<PlanarFace> faces;
  faces.reserve(static_cast<size_t>(mesh.num_faces()));
  for (int f = 0; f < mesh.num_faces(); ++f) {
    Vec2 p[3];
    for (int i = 0; i < 3; ++i) p[i] = mesh.V.row(mesh.F(f, i)).head<2>().transpose();
    Mat2 E;
    E << p[1] - p[0], p[2] - p[0];
    if (E.determinant() == 0.0) continue;
    PlanarFace face;
    face.p0 = p[0];
    face.Einv = E.inverse();
    for (int l = 0; l < 2; ++l) {
      const MatXd& U = uv.layer[l].UV;
      Mat2 D;
      D << U(f, 2) - U(f, 0), U(f, 4) - U(f, 0), U(f, 3) - U(f, 1), U(f, 5) - U(f, 1);
      face.A[l] = D * face.Einv;
      face.uv0[l] = Vec2(U(f, 0), U(f, 1));
    }
    const double xmin = std::min({p[0](0), p[1](0), p[2](0)});
    const double xmax = std::max({p[0](0), p[1](0), p[2](0)});
    const double ymin = std::min({p[0](1), p[1](1), p[2](1)});
    const double ymax = std::max({p[0](1), p[1](1), p[2](1)});
    face.x0 = std::max<std::int64_t>(0, static_cast<std::int64_t>(std::floor(xmin - 0.5)));
    face.x1 = std::min<std::int64_t>(W - 1, static_cast<std::int64_t>(std::ceil(xmax - 0.5)));
    face.y0 = std::max<std::int64_t>(0, static_cast<std::int64_t>(std::floor(ymin - 0.5)));
    face.y1 = std::min<std::int64_t>(H - 1, static_cast<std::int64_t>(std::ceil(ymax - 0.5)));
    if (face.x0 <= face.x1 && face.y0 <= face.y1) faces.push_back(face);
  }
  return faces;
}

// The pixels of rows [r0, r1] whose centres lie in the face (with a tolerance of
// 1e-9 in barycentric coordinates): one contiguous span per row, solved from the
// three edge inequalities and settled at both ends by the exact test.
void face_spans(const PlanarFace& face, std::int64_t r0, std::int64_t r1, PixelSpans& spans) {
  const double eps = 1e-9;
  auto inside = [&](std::int64_t x, std::int64_t y) {
    const Vec2 b = face.Einv * (Vec2(x + 0.5, y + 0.5) - face.p0);
    return !(b(0) < -eps || b(1) < -eps || b(0) + b(1) > 1.0 + eps);
  };
  spans.x0 = face.x0;
  spans.x1 = face.x1;
  spans.y0 = r0;
  spans.begin.assign(static_cast<size_t>(r1 - r0 + 1), 0);
  spans.end.assign(spans.begin.size(), 0);
  const Mat2& E = face.Einv;
  // b = E (q - p0) is affine in the pixel centre's x along a row: b_i = slope_i x + c_i.
  const double slope[3] = {E(0, 0), E(1, 0), E(0, 0) + E(1, 0)};
  for (std::int64_t y = r0; y <= r1; ++y) {
    const double dy = y + 0.5 - face.p0(1);
    const double c0 = -E(0, 0) * face.p0(0) + E(0, 1) * dy;
    const double c1 = -E(1, 0) * face.p0(0) + E(1, 1) * dy;
    // b0 >= -eps, b1 >= -eps, -(b0 + b1) >= -(1 + eps): slope x + c >= bound.
    const double c[3] = {c0, c1, c0 + c1};
    double lo = face.x0 + 0.5, hi = face.x1 + 0.5;
    for (int i = 0; i < 3; ++i) {
      const double a = i < 2 ? slope[i] : -slope[i], ci = i < 2 ? c[i] : -c[i];
      const double bound = i < 2 ? -eps : -(1.0 + eps);
      if (a > 0.0)
        lo = std::max(lo, (bound - ci) / a);
      else if (a < 0.0)
        hi = std::min(hi, (bound - ci) / a);
      else if (ci < bound)
        hi = lo - 1.0;  // parallel to the row and outside
    }
    std::int64_t first = face.x1 + 1, last = face.x0 - 1;
    if (lo <= hi && std::isfinite(lo) && std::isfinite(hi)) {
      first = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::ceil(lo - 0.5)), face.x0,
                                       face.x1 + 1);
      last = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(hi - 0.5)), face.x0 - 1,
                                      face.x1);
    }
    // Settle both ends with the exact test (the solved bounds may be off by rounding).
    if (first > last)
      first = last = std::clamp<std::int64_t>(
          static_cast<std::int64_t>(std::floor(0.5 * (lo + hi))), face.x0, face.x1);
    while (first > face.x0 && inside(first - 1, y)) --first;
    while (first <= last && !inside(first, y)) ++first;
    while (last < face.x1 && inside(last + 1, y)) ++last;
    while (last >= first && !inside(last, y)) --last;
    spans.begin[static_cast<size_t>(y - r0)] = first;
    spans.end[static_cast<size_t>(y - r0)] = std::max(first, last + 1);
  }
}

}  // namespace

HatchOptions picture_hatch_options(std::int64_t width, std::int64_t height) {
  if (width <= 0 || height <= 0)
    throw InvalidInput("picture_hatch_options: the picture size must be positive, got " +
                       std::to_string(width) + " x " + std::to_string(height));
  HatchOptions o;
  // The defaults (spacing 16 px) are those of a 600 x 400 picture, diagonal / 45.
  const double diagonal = std::hypot(static_cast<double>(width), static_cast<double>(height));
  const double k = std::max(0.5, diagonal / 45.0 / o.spacing);
  o.spacing *= k;
  o.thick_width *= k;
  o.thin_width *= k;
  return o;
}

Image hatch_image(const Image& background, const TriMesh& mesh, const FrameField& field,
                  const HatchOptions& options) {
  check_background(background, "hatch_image");
  options.validate();
  if (mesh.num_faces() == 0) throw InvalidInput("hatch_image: mesh has no faces");
  const double tol = 1e-9 * std::max(1.0, mesh.bbox_diagonal());
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (!(std::abs(mesh.V(v, 2)) <= tol))
      throw InvalidInput("hatch_image: mesh is not planar: vertex " + std::to_string(v) +
                         " has z = " + std::to_string(mesh.V(v, 2)) + " (expected 0)");
  check_hatch_field(mesh, field, "hatch_image");

  const HatchUV uv = hatch_uv(mesh, field, options.spacing);
  const HatchShader shader(options);
  const std::int64_t W = background.width, H = background.height;
  const std::vector<PlanarFace> faces = planar_faces(mesh, uv, W, H);
  const raster::BandBins bins = raster::bin_by_band(
      faces.size(), kBandRows, H, [&](size_t f, std::int64_t& y0, std::int64_t& y1) {
        y0 = faces[f].y0;
        y1 = faces[f].y1;
      });

  const bool alpha = background.has_alpha();
  const int n = alpha ? 4 : 3;
  Image out(W, H, n, PixelType::u8);
  std::uint8_t* o = out.pixels<std::uint8_t>();
  const bool opaque_u8 = background.type == PixelType::u8 && !alpha;
  const std::uint8_t* bg8 = background.data.data();
  double unit[256], thin_rgb[3], thick_rgb[3];
  for (int v = 0; v < 256; ++v) unit[v] = v / 255.0;
  for (int c = 0; c < 3; ++c) {
    thin_rgb[c] = options.thin_color[c] / 255.0;
    thick_rgb[c] = options.thick_color[c] / 255.0;
  }
  raster::for_each_band(bins.bands, options.threads, [&](std::int64_t b) {
    const std::int64_t r0 = b * kBandRows, r1 = std::min(H, r0 + kBandRows) - 1;
    // Ink of the band's pixels; where faces overlap the last one wins.
    std::vector<float> thick(static_cast<size_t>((r1 - r0 + 1) * W), 0.0f),
        thin(thick.size(), 0.0f);
    std::vector<float> scratch;
    PixelSpans spans;
    for (size_t k = bins.offset[static_cast<size_t>(b)];
         k < bins.offset[static_cast<size_t>(b) + 1]; ++k) {
      const PlanarFace& face = faces[bins.item[k]];
      face_spans(face, std::max(r0, face.y0), std::min(r1, face.y1), spans);
      const std::int64_t offset = (spans.y0 - r0) * W;
      shader.shade_region(face.p0, face.uv0, face.A, spans, {thick.data() + offset, W, 0},
                          {thin.data() + offset, W, 0}, scratch);
    }
    if (opaque_u8) {
      // The compositing of composite_pixel for 8-bit opaque backgrounds, without
      // the per-channel conversions.
      for (std::int64_t y = r0; y <= r1; ++y)
        for (std::int64_t x = 0; x < W; ++x) {
          const size_t i = static_cast<size_t>(y * W + x);  // picture pixel
          const size_t k = static_cast<size_t>((y - r0) * W + x);
          const std::uint8_t* p = bg8 + i * background.channels;
          std::uint8_t* q = o + 3 * i;
          const double tk = thick[k], tn = thin[k];
          for (int c = 0; c < 3; ++c) {
            const std::uint8_t v8 = p[background.channels == 1 ? 0 : c];
            if (tk == 0.0 && tn == 0.0) {
              q[c] = v8;  // no ink: the background itself
              continue;
            }
            double v = unit[v8];
            v += tn * (thin_rgb[c] - v);
            v += tk * (thick_rgb[c] - v);
            q[c] = to_u8(v);
          }
        }
      return;
    }
    for (std::int64_t y = r0; y <= r1; ++y)
      for (std::int64_t x = 0; x < W; ++x) {
        const size_t i = static_cast<size_t>(y * W + x);  // picture pixel
        const size_t k = static_cast<size_t>((y - r0) * W + x);
        double rgba[4];
        background_rgba(background, i, rgba);
        composite_pixel(shader, rgba, thick[k], thin[k], alpha, o + n * i);
      }
  });
  return out;
}

}  // namespace framefield
