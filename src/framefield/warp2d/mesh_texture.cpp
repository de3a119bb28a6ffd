// Drawing a planar mesh textured by its vt (mesh_texture.h): corners split by
// (vertex, texture coordinate), polygons triangulated, then warp_image.

#include "framefield/warp2d/mesh_texture.h"

#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "framefield/core/error.h"
#include "framefield/core/polygon_triangulation.h"
#include "framefield/core/triangle_raster.h"

namespace framefield {
namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

/// The triangles of file face f in the positions of `mesh`, as corner indices of the face.
std::vector<std::array<int, 3>> face_triangles(const PlanarMesh& mesh, size_t f) {
  const std::vector<int>& c = mesh.faces[f];
  if (c.size() == 3) return {{0, 1, 2}};
  std::vector<Vec3> P;
  for (int id : c) P.emplace_back(mesh.V(id, 0), mesh.V(id, 1), 0.0);
  PolygonTriangulation split = triangulate_polygon(P);
  if (split.status != PolygonTriangulation::Status::ok)
    throw InvalidInput(mesh.source + ": face " + std::to_string(f) +
                       " cannot be triangulated for drawing (degenerate or self-intersecting)");
  return split.triangles;
}

double area2(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

}  // namespace

void check_texture_coordinates(const PlanarMesh& mesh) {
  if (mesh.TC.rows() == 0)
    throw InvalidInput(mesh.source +
                       ": the mesh has no texture coordinates (vt); drawing it textured needs a "
                       "texture coordinate on every corner");
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    if (f >= mesh.face_tc.size() || mesh.face_tc[f].size() != mesh.faces[f].size())
      throw InvalidInput(mesh.source + ": face " + std::to_string(f) +
                         " has no texture coordinates (vt) on its corners; drawing the mesh "
                         "textured needs them on every face");
    for (int t : mesh.face_tc[f])
      if (t < 0 || t >= mesh.TC.rows())
        throw InvalidInput(mesh.source + ": face " + std::to_string(f) +
                           " refers to texture coordinate " + std::to_string(t) + " out of range");
  }
  for (int t = 0; t < mesh.TC.rows(); ++t)
    if (!mesh.TC.row(t).allFinite())
      throw InvalidInput(mesh.source + ": texture coordinate " + std::to_string(t) +
                         " is not finite");
}

double texel_scale(const PlanarMesh& mesh, std::int64_t tw, std::int64_t th) {
  check_texture_coordinates(mesh);
  if (tw <= 0 || th <= 0)
    throw InvalidInput("texel_scale: the texture size " + std::to_string(tw) + " x " +
                       std::to_string(th) + " is not positive");
  double area = 0.0, texels = 0.0;
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const std::vector<int>& c = mesh.faces[f];
    const std::vector<int>& t = mesh.face_tc[f];
    for (const auto& k : face_triangles(mesh, f)) {
      auto pos = [&](int i) { return Vec2(mesh.V(c[k[i]], 0), mesh.V(c[k[i]], 1)); };
      auto tex = [&](int i) {
        return Vec2(mesh.TC(t[k[i]], 0) * static_cast<double>(tw),
                    mesh.TC(t[k[i]], 1) * static_cast<double>(th));
      };
      area += std::abs(area2(pos(0), pos(1), pos(2)));
      texels += std::abs(area2(tex(0), tex(1), tex(2)));
    }
  }
  if (!(area > 0.0) || !std::isfinite(area) || !(texels > 0.0) || !std::isfinite(texels))
    throw InvalidInput(mesh.source + ": the faces' " +
                       (!(area > 0.0) || !std::isfinite(area) ? "area" : "texture area") +
                       " is zero or not finite, so the texture has no scale on the mesh");
  return std::sqrt(texels / area);
}

TextureView texture_view(const PlanarMesh& mesh, double scale) {
  if (!(scale > 0.0) || !std::isfinite(scale))
    throw InvalidInput("texture_view: scale " + num(scale) + " is not positive and finite");
  if (mesh.V.rows() == 0) throw InvalidInput(mesh.source + ": the mesh has no vertices");
  if (!mesh.V.leftCols(2).allFinite())
    throw InvalidInput(mesh.source + ": the mesh has a non-finite vertex");
  const double xmin = mesh.V.col(0).minCoeff(), xmax = mesh.V.col(0).maxCoeff();
  const double ymin = mesh.V.col(1).minCoeff(), ymax = mesh.V.col(1).maxCoeff();
  // Pixel-aligned: the corners on whole pixels of the grid (x * scale, y * scale), with the
  // positions snapped to the rasteriser's grid first (a warp that ends 1e-12 larger keeps its size).
  const double left = std::floor(raster::snap_to_subpixel(xmin * scale));
  const double right = std::ceil(raster::snap_to_subpixel(xmax * scale));
  const double bottom = std::floor(raster::snap_to_subpixel(ymin * scale));
  const double top = std::ceil(raster::snap_to_subpixel(ymax * scale));
  const double w = std::max(1.0, right - left), h = std::max(1.0, top - bottom);
  if (!(w <= raster::kMaxCoord) || !(h <= raster::kMaxCoord))
    throw InvalidInput(mesh.source + ": the textured picture would be " + num(w) + " x " + num(h) +
                       " pixels, above 2^21 on a side");
  TextureView v;
  v.scale = scale;
  v.x0 = left / scale;
  v.y1 = top / scale;
  v.width = static_cast<std::int64_t>(w);
  v.height = static_cast<std::int64_t>(h);
  return v;
}

Image render_textured_mesh(const PlanarMesh& mesh, const Image& texture, const TextureView& view,
                           const ResampleOptions& options) {
  check_texture_coordinates(mesh);
  if (texture.width <= 0 || texture.height <= 0)
    throw InvalidInput("render_textured_mesh: the texture is empty");
  if (view.width <= 0 || view.height <= 0 || !(view.scale > 0.0) || !std::isfinite(view.scale))
    throw InvalidInput("render_textured_mesh: the view is empty (" + std::to_string(view.width) +
                       " x " + std::to_string(view.height) + ", scale " + num(view.scale) + ")");
  // One raster vertex per distinct (vertex, texture coordinate) pair: texture seams
  // become outline edges on both sides, which the coverage integral cancels.
  std::map<std::pair<int, int>, int> corner_id;
  std::vector<std::pair<int, int>> corners;
  std::vector<std::array<int, 3>> tris;
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const std::vector<int>& c = mesh.faces[f];
    const std::vector<int>& t = mesh.face_tc[f];
    for (int id : c)
      if (id < 0 || id >= mesh.V.rows())
        throw InvalidInput(mesh.source + ": face " + std::to_string(f) + " refers to vertex " +
                           std::to_string(id) + " out of range");
    std::vector<int> ids(c.size());
    for (size_t k = 0; k < c.size(); ++k) {
      const auto key = std::make_pair(c[k], t[k]);
      auto it = corner_id.find(key);
      if (it == corner_id.end()) {
        it = corner_id.emplace(key, static_cast<int>(corners.size())).first;
        corners.push_back(key);
      }
      ids[k] = it->second;
    }
    for (const auto& k : face_triangles(mesh, f)) tris.push_back({ids[k[0]], ids[k[1]], ids[k[2]]});
  }
  const int n = static_cast<int>(corners.size());
  MatXd source(n, 2), drawn(n, 2);
  const double tw = static_cast<double>(texture.width), th = static_cast<double>(texture.height);
  for (int i = 0; i < n; ++i) {
    const auto [v, t] = corners[i];
    source(i, 0) = mesh.TC(t, 0) * tw;
    source(i, 1) = (1.0 - mesh.TC(t, 1)) * th;
    drawn(i, 0) = (mesh.V(v, 0) - view.x0) * view.scale;
    drawn(i, 1) = (view.y1 - mesh.V(v, 1)) * view.scale;
  }
  MatXi F(static_cast<int>(tris.size()), 3);
  for (size_t i = 0; i < tris.size(); ++i)
    for (int k = 0; k < 3; ++k) F(static_cast<int>(i), k) = tris[i][k];
  Canvas canvas;
  canvas.width = view.width;
  canvas.height = view.height;
  return warp_image(texture, source, drawn, F, canvas, options);
}

}  // namespace framefield
