#include "mesh_mode.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "app_main.h"
#include "framefield/core/error.h"
#include "framefield/core/image.h"
#include "framefield/imageio/image_io.h"
#include "framefield/warp2d/mesh_texture.h"
#include "framefield/warp2d/mesh_warp.h"

namespace framefield::app {
namespace {

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

/// Draws the edges of `a` (grey) and `b` (dark blue) over their common bounding box,
/// y up, 900 px on the longer side.
Image edges_picture(const PlanarMesh& a, const PlanarMesh& b) {
  Eigen::AlignedBox2d box;
  for (const PlanarMesh* m : {&a, &b})
    for (int v = 0; v < m->V.rows(); ++v) box.extend(Vec2(m->V(v, 0), m->V(v, 1)));
  const double side = 900.0, margin = 10.0;
  const double scale = (side - 2 * margin) / std::max(box.sizes().x(), box.sizes().y());
  const auto W = static_cast<std::int64_t>(std::ceil(box.sizes().x() * scale + 2 * margin));
  const auto H = static_cast<std::int64_t>(std::ceil(box.sizes().y() * scale + 2 * margin));
  Image img(W, H, 3, PixelType::u8);
  std::fill(img.data.begin(), img.data.end(), 255);
  auto plot = [&](double x, double y, const std::uint8_t* rgb) {
    const auto i = static_cast<std::int64_t>(std::lround(x));
    const auto j = static_cast<std::int64_t>(std::lround(y));
    if (i < 0 || j < 0 || i >= W || j >= H) return;
    for (int c = 0; c < 3; ++c) img.data[(j * W + i) * 3 + c] = rgb[c];
  };
  auto draw = [&](const PlanarMesh& m, const std::uint8_t* rgb) {
    auto px = [&](int v) {
      return Vec2(margin + (m.V(v, 0) - box.min().x()) * scale,
                  H - 1 - margin - (m.V(v, 1) - box.min().y()) * scale);
    };
    for (const auto& f : m.faces)
      for (size_t k = 0; k < f.size(); ++k) {
        const Vec2 p = px(f[k]), q = px(f[(k + 1) % f.size()]);
        const int n = static_cast<int>(std::ceil((q - p).lpNorm<Eigen::Infinity>())) + 1;
        for (int s = 0; s <= n; ++s) {
          const Vec2 r = p + (q - p) * (static_cast<double>(s) / n);
          plot(r.x(), r.y(), rgb);
        }
      }
  };
  const std::uint8_t grey[3] = {185, 185, 185}, blue[3] = {20, 40, 140};
  draw(a, grey);
  draw(b, blue);
  return img;
}

}  // namespace

int run_mesh(const MeshRun& r) {
  if (!is_mesh_path(r.output))
    throw InvalidInput("-o '" + r.output +
                       "': a mesh is written as a mesh; the name must end in .obj, .off or .ply");
  if (!r.edges.empty()) naming_flag("--edges", [&] { check_image_format(r.edges); });
  if (!r.render.empty()) naming_flag("--render", [&] { check_image_format(r.render); });
  double io = 0.0;
  double t = now_seconds();
  const PlanarMesh mesh = read_planar_mesh(r.input);
  const ConstraintSet constraints = read_mesh_constraints(r.constraints, mesh_domain(mesh));
  // The texture and its scale before the solve: a mesh without vt or an unreadable
  // texture fails at once.
  Image texture;
  double texel = 0.0;
  if (!r.texture.empty()) {
    naming_flag("--texture", [&] { check_texture_coordinates(mesh); });
    ImageReadOptions limits;
    limits.max_pixels = r.max_pixels > 0 ? r.max_pixels : kDefaultMaxPixels;
    limits.max_pixels_hint = "--max-pixels";
    texture = naming_flag("--texture", [&] { return read_image(r.texture, limits); });
    texel = naming_flag("--texture",
                        [&] { return texel_scale(mesh, texture.width, texture.height); });
  }
  io += now_seconds() - t;
  MeshWarpSolution s = solve_mesh_warp(mesh, constraints, r.options);
  Image picture;
  if (!r.render.empty()) {
    const TextureView view = naming_flag("--render", [&] { return texture_view(s.deformed, texel); });
    const double pixels = static_cast<double>(view.width) * static_cast<double>(view.height);
    if (r.max_pixels > 0 && pixels > static_cast<double>(r.max_pixels))
      throw InvalidInput("--render: the picture would be " + std::to_string(view.width) + " x " +
                         std::to_string(view.height) + " pixels (the texture's resolution on the "
                         "warped mesh), above the limit of " + std::to_string(r.max_pixels) +
                         " (--max-pixels raises it)");
    picture = render_textured_mesh(s.deformed, texture, view, r.options.resample);
    picture.icc_profile = texture.icc_profile;
  }
  t = now_seconds();
  write_planar_mesh(r.output, s.deformed);
  if (!r.edges.empty()) write_image(r.edges, edges_picture(mesh, s.deformed));
  if (!r.render.empty()) write_image(r.render, picture);
  io += now_seconds() - t;
  if (!r.stats.empty()) write_mesh_warp_stats(r.stats, s, io);
  if (r.quiet) return kExitOk;
  double worst = 0.0;
  for (const auto& rep : s.warp.reports) worst = std::max(worst, rep.direction_error);
  double snap = 0.0;
  for (double d : s.pin_snap) snap = std::max(snap, d);
  std::fprintf(stderr,
               "%s: %zu faces (%d triangles solved), %d boundary loops, %d flipped faces, worst "
               "constraint error %.1f%% in the worst direction, pins snapped at most %.3g\n",
               r.output.c_str(), s.deformed.faces.size(), s.warp.mesh.num_faces(),
               s.boundary_loops, s.flipped_faces, 100.0 * worst, snap);
  const size_t shown = std::min<size_t>(s.warp.warnings.size(), 10);
  for (size_t i = 0; i < shown; ++i)
    std::fprintf(stderr, "framewarp: warning: %s\n", s.warp.warnings[i].c_str());
  if (r.verbose)
    for (const auto& rep : s.warp.reports)
      std::fprintf(stderr, "  constraint %d: %d triangles, worst direction %.2f%%\n", rep.item,
                   rep.faces, 100.0 * rep.direction_error);
  return kExitOk;
}

}  // namespace framefield::app
