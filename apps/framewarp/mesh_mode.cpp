#include "mesh_mode.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <tuple>
#include <utility>

#include "app_main.h"
#include "output_files.h"
#include "framefield/core/error.h"
#include "framefield/core/image.h"
#include "framefield/imageio/image_io.h"
#include "framefield/render/deformed_hatch.h"
#include "framefield/render/hatch.h"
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

/// Turns an image upside down (rows reversed): between the pictures' y down and the
/// mesh's y up.
void flip_rows(Image& img) {
  const std::size_t row = img.data.size() / static_cast<std::size_t>(std::max<std::int64_t>(1, img.height));
  for (std::int64_t j = 0; j < img.height / 2; ++j)
    std::swap_ranges(img.data.begin() + static_cast<std::ptrdiff_t>(j * row),
                     img.data.begin() + static_cast<std::ptrdiff_t>((j + 1) * row),
                     img.data.begin() + static_cast<std::ptrdiff_t>((img.height - 1 - j) * row));
}

/// Positions `V` (solve coordinates: mesh units relative to the domain's lower corner) in
/// the pixels of `view` turned upside down (y up), z = 0.
MatXd upside_down_pixels(const MatXd& V, const MeshDomain& dom, const TextureView& view) {
  MatXd P(V.rows(), 3);
  const double bottom = view.y1 - static_cast<double>(view.height) / view.scale;
  P.col(0) = (V.col(0).array() + dom.x0 - view.x0) * view.scale;
  P.col(1) = (V.col(1).array() + dom.y0 - bottom) * view.scale;
  P.col(2).setZero();
  return P;
}

/// The --hatch pictures of a mesh warp: the frame field over the mesh (`rest` view) and
/// the field carried by the deformation over the warped mesh (`moved` view), both at one
/// scale, over the given backgrounds (white, or the textured pictures).
std::pair<Image, Image> hatch_pictures(const MeshWarpSolution& s, const TextureView& rest,
                                       const TextureView& moved, Image rest_bg, Image moved_bg) {
  const TriMesh pic = make_tri_mesh(upside_down_pixels(s.warp.mesh.V, s.domain, rest), s.warp.mesh.F,
                                    "the hatch picture");
  const MatXd def = upside_down_pixels(s.warp.deformation.V, s.domain, moved);
  const HatchOptions ho = picture_hatch_options(rest.width, rest.height);
  flip_rows(rest_bg);
  flip_rows(moved_bg);
  Image a = hatch_image(rest_bg, pic, s.warp.field, ho);
  Image b = hatch_deformed_image(moved_bg, pic, def, s.warp.field, Vec2::Zero(), ho);
  flip_rows(a);
  flip_rows(b);
  return {std::move(a), std::move(b)};
}

Image white(const TextureView& v) {
  Image img(v.width, v.height, 3, PixelType::u8);
  std::fill(img.data.begin(), img.data.end(), 255);
  return img;
}

}  // namespace

int run_mesh(const MeshRun& r) {
  if (!is_mesh_path(r.output))
    throw InvalidInput("-o '" + r.output +
                       "': a mesh is written as a mesh; the name must end in .obj, .off or .ply");
  if (!r.edges.empty()) naming_flag("--edges", [&] { check_image_format(r.edges); });
  if (!r.render.empty()) naming_flag("--render", [&] { check_image_format(r.render); });
  if (!r.hatch.empty()) {
    naming_flag("--hatch", [&] { check_image_format(r.hatch); });
    naming_flag("--hatch", [&] { check_image_format(with_suffix(r.hatch, "_warped")); });
  }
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
  MeshWarpSolution s = solve_mesh_warp(mesh, constraints, r.options,
                                       r.refine ? MeshSolve::refined : MeshSolve::on_mesh);
  // The pictures: at the texture's resolution with --texture, else 900 px on the longer side
  // of the mesh's bounding box.
  const double scale = !r.texture.empty()
                           ? texel
                           : 900.0 / std::max(s.domain.width, s.domain.height);
  const auto view_of = [&](const PlanarMesh& m, const char* flag) {
    const TextureView view = naming_flag(flag, [&] { return texture_view(m, scale); });
    const double pixels = static_cast<double>(view.width) * static_cast<double>(view.height);
    if (r.max_pixels > 0 && pixels > static_cast<double>(r.max_pixels))
      throw InvalidInput(std::string(flag) + ": the picture would be " +
                         std::to_string(view.width) + " x " + std::to_string(view.height) +
                         " pixels, above the limit of " + std::to_string(r.max_pixels) +
                         " (--max-pixels raises it)");
    return view;
  };
  Image picture, hatch, hatch_warped;
  if (!r.render.empty()) {
    picture = render_textured_mesh(s.deformed, texture, view_of(s.deformed, "--render"),
                                   r.options.resample);
    picture.icc_profile = texture.icc_profile;
  }
  if (!r.hatch.empty()) {
    const TextureView rest = view_of(mesh, "--hatch"), moved = view_of(s.deformed, "--hatch");
    t = now_seconds();
    Image rest_bg = white(rest), moved_bg = white(moved);
    if (!r.texture.empty()) {
      rest_bg = render_textured_mesh(mesh, texture, rest, r.options.resample);
      moved_bg = picture;
    }
    std::tie(hatch, hatch_warped) =
        hatch_pictures(s, rest, moved, std::move(rest_bg), std::move(moved_bg));
    s.warp.timings.hatch = now_seconds() - t;
  }
  t = now_seconds();
  write_planar_mesh(r.output, s.deformed);
  if (!r.edges.empty()) write_image(r.edges, edges_picture(mesh, s.deformed));
  if (!r.render.empty()) write_image(r.render, picture);
  if (!r.hatch.empty()) {
    write_image(r.hatch, hatch);
    write_image(with_suffix(r.hatch, "_warped"), hatch_warped);
  }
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
