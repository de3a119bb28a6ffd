#include "framefield/render/hatch.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "framefield/core/error.h"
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

// Background as RGBA in [0, 1].
std::vector<double> background_rgba(const Image& bg) {
  const size_t n = bg.pixel_count();
  std::vector<double> out(4 * n);
  for (size_t i = 0; i < n; ++i) {
    const size_t base = i * bg.channels;
    double* o = &out[4 * i];
    if (bg.channels <= 2) {
      o[0] = o[1] = o[2] = channel_value(bg, base);
      o[3] = bg.channels == 2 ? channel_value(bg, base + 1) : 1.0;
    } else {
      for (int c = 0; c < 3; ++c) o[c] = channel_value(bg, base + c);
      o[3] = bg.channels == 4 ? channel_value(bg, base + 3) : 1.0;
    }
  }
  return out;
}

std::uint8_t to_u8(double v) {
  return static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(v, 0.0, 1.0)));
}

}  // namespace

Image hatch_image(const Image& background, const TriMesh& mesh, const FrameField& field,
                  const HatchOptions& options) {
  check_background(background, "hatch_image");
  check_hatch_options(options, "hatch_image");
  if (mesh.num_faces() == 0) throw InvalidInput("hatch_image: mesh has no faces");
  const double tol = 1e-9 * std::max(1.0, mesh.bbox_diagonal());
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (!(std::abs(mesh.V(v, 2)) <= tol))
      throw InvalidInput("hatch_image: mesh is not planar: vertex " + std::to_string(v) +
                         " has z = " + std::to_string(mesh.V(v, 2)) + " (expected 0)");
  check_hatch_field(mesh, field, "hatch_image");

  const HatchUV uv = hatch_uv(mesh, field, options.spacing);
  const HatchShader shader(options);
  const std::vector<double> bg = background_rgba(background);
  const std::int64_t W = background.width, H = background.height;
  std::vector<double> thick(background.pixel_count(), 0.0), thin(background.pixel_count(), 0.0);

  for (int f = 0; f < mesh.num_faces(); ++f) {
    Vec2 p[3];
    for (int i = 0; i < 3; ++i) p[i] = mesh.V.row(mesh.F(f, i)).head<2>().transpose();
    Mat2 E;
    E << p[1] - p[0], p[2] - p[0];
    const double det = E.determinant();
    if (det == 0.0) continue;
    const Mat2 Einv = E.inverse();
    Mat2 A[2];
    Vec2 uv0[2];
    for (int l = 0; l < 2; ++l) {
      const MatXd& U = uv.layer[l].UV;
      Mat2 D;
      D << U(f, 2) - U(f, 0), U(f, 4) - U(f, 0), U(f, 3) - U(f, 1), U(f, 5) - U(f, 1);
      A[l] = D * Einv;
      uv0[l] = Vec2(U(f, 0), U(f, 1));
    }
    const double xmin = std::min({p[0](0), p[1](0), p[2](0)});
    const double xmax = std::max({p[0](0), p[1](0), p[2](0)});
    const double ymin = std::min({p[0](1), p[1](1), p[2](1)});
    const double ymax = std::max({p[0](1), p[1](1), p[2](1)});
    const std::int64_t x0 =
        std::max<std::int64_t>(0, static_cast<std::int64_t>(std::floor(xmin - 0.5)));
    const std::int64_t x1 =
        std::min<std::int64_t>(W - 1, static_cast<std::int64_t>(std::ceil(xmax - 0.5)));
    const std::int64_t y0 =
        std::max<std::int64_t>(0, static_cast<std::int64_t>(std::floor(ymin - 0.5)));
    const std::int64_t y1 =
        std::min<std::int64_t>(H - 1, static_cast<std::int64_t>(std::ceil(ymax - 0.5)));
    const double eps = 1e-9;
    for (std::int64_t y = y0; y <= y1; ++y)
      for (std::int64_t x = x0; x <= x1; ++x) {
        const Vec2 q(x + 0.5, y + 0.5);
        const Vec2 b = Einv * (q - p[0]);  // barycentric coordinates of corners 1 and 2
        if (b(0) < -eps || b(1) < -eps || b(0) + b(1) > 1.0 + eps) continue;
        Vec2 u[2];
        for (int l = 0; l < 2; ++l) u[l] = uv0[l] + A[l] * (q - p[0]);
        const HatchInk ink = shader.shade(u, A);
        const size_t i = static_cast<size_t>(y * W + x);
        thick[i] = ink.thick;
        thin[i] = ink.thin;
      }
  }

  const bool alpha = background.has_alpha();
  Image out(W, H, alpha ? 4 : 3, PixelType::u8);
  std::uint8_t* o = out.pixels<std::uint8_t>();
  for (size_t i = 0; i < background.pixel_count(); ++i) {
    const double a = bg[4 * i + 3];
    double rgb[3] = {bg[4 * i], bg[4 * i + 1], bg[4 * i + 2]};
    double out_alpha = a;
    if (alpha) {
      // Straight alpha: ink is opaque, so the result's alpha grows with the ink.
      const double ink_alpha = 1.0 - (1.0 - thin[i]) * (1.0 - thick[i]);
      out_alpha = ink_alpha + a * (1.0 - ink_alpha);
      double ink_rgb[3] = {0.0, 0.0, 0.0};
      shader.composite({thick[i], thin[i]}, ink_rgb);
      // ink_rgb holds the premultiplied ink colour over black.
      for (int c = 0; c < 3; ++c)
        rgb[c] = out_alpha > 0.0 ? (ink_rgb[c] + rgb[c] * a * (1.0 - ink_alpha)) / out_alpha : 0.0;
    } else {
      shader.composite({thick[i], thin[i]}, rgb);
    }
    const int n = alpha ? 4 : 3;
    for (int c = 0; c < 3; ++c) o[n * i + c] = to_u8(rgb[c]);
    if (alpha) o[n * i + 3] = to_u8(out_alpha);
  }
  return out;
}

}  // namespace framefield
