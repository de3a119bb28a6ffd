#include "framefield/surface/quad_render.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "framefield/core/error.h"
#include "framefield/surface/quad_metrics.h"

namespace framefield {
namespace {

using Rgb = std::array<double, 3>;

struct Canvas {
  int w = 0;
  std::vector<double> depth;
  std::vector<Rgb> color;
  Canvas(int width, const Rgb& bg)
      : w(width),
        depth(static_cast<size_t>(width) * width, std::numeric_limits<double>::infinity()),
        color(static_cast<size_t>(width) * width, bg) {}
};

// Fills triangle (a, b, c) with `color`; depths are scaled by `bias` (< 1 draws in front).
void fill(Canvas& c, const RenderCamera& cam, const Vec3& a, const Vec3& b, const Vec3& d,
          const Rgb& color, double bias) {
  double z[3];
  const Vec2 p[3] = {cam.project(a, &z[0]), cam.project(b, &z[1]), cam.project(d, &z[2])};
  if (!(z[0] > 0.0 && z[1] > 0.0 && z[2] > 0.0)) return;
  const double area = (p[1] - p[0]).x() * (p[2] - p[0]).y() - (p[1] - p[0]).y() * (p[2] - p[0]).x();
  if (std::abs(area) < 1e-12) return;
  const int x0 = std::max(0, static_cast<int>(std::floor(std::min({p[0].x(), p[1].x(), p[2].x()}))));
  const int x1 = std::min(c.w - 1, static_cast<int>(std::ceil(std::max({p[0].x(), p[1].x(), p[2].x()}))));
  const int y0 = std::max(0, static_cast<int>(std::floor(std::min({p[0].y(), p[1].y(), p[2].y()}))));
  const int y1 = std::min(c.w - 1, static_cast<int>(std::ceil(std::max({p[0].y(), p[1].y(), p[2].y()}))));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const Vec2 q(x + 0.5, y + 0.5);
      double w[3];
      for (int k = 0; k < 3; ++k) {
        const Vec2& u = p[(k + 1) % 3];
        const Vec2& v = p[(k + 2) % 3];
        w[k] = ((v - u).x() * (q - u).y() - (v - u).y() * (q - u).x()) / area;
      }
      if (w[0] < 0.0 || w[1] < 0.0 || w[2] < 0.0) continue;
      const double depth = bias * (w[0] * z[0] + w[1] * z[1] + w[2] * z[2]);
      const size_t i = static_cast<size_t>(y) * c.w + x;
      if (depth < c.depth[i]) {
        c.depth[i] = depth;
        c.color[i] = color;
      }
    }
}

// Pixels along segment a-b where it is not hidden: its depth scaled by `bias` (that of the
// faces it borders) within 0.2% of the z-buffer.
void line(Canvas& c, const RenderCamera& cam, const Vec3& a, const Vec3& b, const Rgb& color,
          int radius, double bias) {
  double za = 0.0, zb = 0.0;
  const Vec2 pa = cam.project(a, &za), pb = cam.project(b, &zb);
  if (!(za > 0.0 && zb > 0.0)) return;
  const int steps = std::clamp(static_cast<int>(std::ceil((pb - pa).norm())), 1, 1 << 16);
  for (int s = 0; s <= steps; ++s) {
    const double t = static_cast<double>(s) / steps;
    const Vec2 p = (1 - t) * pa + t * pb;
    const double z = (1 - t) * za + t * zb;
    for (int dy = -radius; dy <= radius; ++dy)
      for (int dx = -radius; dx <= radius; ++dx) {
        if (dx * dx + dy * dy > radius * radius) continue;
        const int x = static_cast<int>(std::floor(p.x())) + dx;
        const int y = static_cast<int>(std::floor(p.y())) + dy;
        if (x < 0 || y < 0 || x >= c.w || y >= c.w) continue;
        const size_t i = static_cast<size_t>(y) * c.w + x;
        if (bias * z <= c.depth[i] * 1.002) c.color[i] = color;
      }
  }
}

Rgb area_color(double t) {  // t in [0, 1]: blue -> white -> red
  t = std::clamp(t, 0.0, 1.0);
  if (t < 0.5) return {100 + 310 * t, 140 + 230 * t, 255};
  return {255, 255 - 230 * (t - 0.5), 255 - 310 * (t - 0.5)};
}

}  // namespace

Image render_quad_mesh(const QuadMesh& q, const TriMesh& surface,
                       const HatchRenderOptions& o) {
  o.validate();
  const RenderCamera cam = make_render_camera(surface, o);
  const MatXi T = triangulate_quads(q);
  for (int t = 0; t < T.rows(); ++t)
    for (int k = 0; k < 3; ++k)
      if (T(t, k) < 0 || T(t, k) >= q.num_vertices())
        throw InvalidInput("render_quad_mesh: a face names vertex " + std::to_string(T(t, k)) +
                           " of " + std::to_string(q.num_vertices()));
  if (!q.V.allFinite()) throw InvalidInput("render_quad_mesh: a quad vertex is not finite");
  const Vec3 light = (o.light[0] * cam.right + o.light[1] * cam.up - o.light[2] * cam.forward)
                         .normalized();
  const auto shade = [&](const Vec3& a, const Vec3& b, const Vec3& c, const Rgb& base) {
    Vec3 n = (b - a).cross(c - a);
    const double len = n.norm();
    const double lambert = len > 0.0 ? std::abs(n.dot(light)) / len : 0.0;
    const double k = o.ambient + (1.0 - o.ambient) * lambert;
    return Rgb{base[0] * k, base[1] * k, base[2] * k};
  };
  Canvas c(o.width, {double(o.background[0]), double(o.background[1]), double(o.background[2])});
  const Rgb grey = {double(o.base_color[0]), double(o.base_color[1]), double(o.base_color[2])};
  for (int f = 0; f < surface.num_faces(); ++f) {
    const Vec3 a = surface.V.row(surface.F(f, 0)), b = surface.V.row(surface.F(f, 1)),
               d = surface.V.row(surface.F(f, 2));
    fill(c, cam, a, b, d, shade(a, b, d, grey), 1.0);
  }
  // Quad areas on a log scale between robust bounds.
  std::vector<double> logs;
  for (const auto& quad : q.quads) {
    const Vec3 a = q.V.row(quad[0]), b = q.V.row(quad[1]), d = q.V.row(quad[2]),
               e = q.V.row(quad[3]);
    logs.push_back(std::log(std::max(1e-300, 0.5 * ((b - a).cross(d - a).norm() +
                                                     (d - a).cross(e - a).norm()))));
  }
  std::vector<double> sorted = logs;
  std::sort(sorted.begin(), sorted.end());
  const double lo = sorted.empty() ? 0.0 : sorted[sorted.size() * 2 / 100];
  const double hi = sorted.empty() ? 1.0 : sorted[sorted.size() * 98 / 100];
  // Quads are drawn in front of the surface they approximate (it bulges between their
  // corners); 1% of the depth stays well below the depth of the model.
  const double bias = 1.0 - 1e-2;
  for (size_t i = 0; i < q.quads.size(); ++i) {
    const auto& quad = q.quads[i];
    const Rgb base = area_color(hi > lo ? (logs[i] - lo) / (hi - lo) : 0.5);
    const Vec3 a = q.V.row(quad[0]), b = q.V.row(quad[1]), d = q.V.row(quad[2]),
               e = q.V.row(quad[3]);
    fill(c, cam, a, b, d, shade(a, b, d, base), bias);
    fill(c, cam, a, d, e, shade(a, d, e, base), bias);
  }
  for (const auto& p : q.polygons)
    for (size_t k = 1; k + 1 < p.size(); ++k) {
      const Vec3 a = q.V.row(p[0]), b = q.V.row(p[k]), d = q.V.row(p[k + 1]);
      fill(c, cam, a, b, d, shade(a, b, d, {255, 220, 60}), bias);
    }
  const Rgb ink = {40, 40, 40};
  const auto edges_of = [&](const std::vector<int>& face) {
    for (size_t k = 0; k < face.size(); ++k)
      line(c, cam, q.V.row(face[k]), q.V.row(face[(k + 1) % face.size()]), ink, 0, bias);
  };
  for (const auto& quad : q.quads) edges_of({quad.begin(), quad.end()});
  for (const auto& p : q.polygons) edges_of(p);
  // Irregular vertices: interior valence != 4 (count_irregular_vertices' rule).
  std::vector<int> valence(q.num_vertices(), 0), boundary(q.num_vertices(), 0);
  {
    std::vector<std::pair<int, int>> directed;
    const auto add = [&](const std::vector<int>& face) {
      for (size_t k = 0; k < face.size(); ++k)
        directed.push_back({face[k], face[(k + 1) % face.size()]});
    };
    for (const auto& quad : q.quads) add({quad.begin(), quad.end()});
    for (const auto& p : q.polygons) add(p);
    std::sort(directed.begin(), directed.end());
    for (const auto& [u, v] : directed) {
      const bool twin = std::binary_search(directed.begin(), directed.end(), std::make_pair(v, u));
      if (!twin) boundary[u] = boundary[v] = 1, ++valence[u], ++valence[v];
      else if (u < v) ++valence[u], ++valence[v];
    }
  }
  const int dot = std::max(2, o.width / 256);
  for (int v = 0; v < q.num_vertices(); ++v)
    if (!boundary[v] && valence[v] != 4 && valence[v] > 0)
      line(c, cam, q.V.row(v), q.V.row(v), {220, 20, 20}, dot, bias);

  Image image(o.width, o.width, 3, PixelType::u8);
  std::uint8_t* px = image.pixels<std::uint8_t>();
  for (size_t i = 0; i < c.color.size(); ++i)
    for (int k = 0; k < 3; ++k)
      px[3 * i + k] = static_cast<std::uint8_t>(std::clamp(std::lround(c.color[i][k]), 0L, 255L));
  return image;
}

}  // namespace framefield
