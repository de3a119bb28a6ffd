// Assigning the items of a constraint set to the faces of an image mesh (constraints.h):
// per-face stretches, border faces and vertices, and the pin vertices.

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "framefield/core/error.h"
#include "framefield/warp2d/constraints.h"
#include "framefield/warp2d/detail/constraint_items.h"
#include "framefield/warp2d/region_geometry.h"

namespace framefield {

using detail::arc_lengths;
using detail::fmt;
using detail::stretch_at_point;

FaceStretch assign_constraints(const TriMesh& mesh, const ConstraintSet& set, double image_width,
                               double image_height) {
  if (!(std::isfinite(image_width) && std::isfinite(image_height) && image_width > 0 &&
        image_height > 0))
    throw InvalidInput("assign_constraints: image size must be positive and finite (got " +
                       fmt(image_width) + " x " + fmt(image_height) + ")");
  if (mesh.num_vertices() == 0 || mesh.V.cols() < 2)
    throw InvalidInput("assign_constraints: the mesh has no vertices");
  const int nf = mesh.num_faces();
  std::vector<Vec2> centroid(nf);
  for (int f = 0; f < nf; ++f) {
    Vec2 c = Vec2::Zero();
    for (int i = 0; i < 3; ++i) c += mesh.V.row(mesh.F(f, i)).head<2>().transpose();
    centroid[f] = c / 3.0;
  }
  std::vector<int> owner(nf, -2);  // -2: unconstrained, -1: border, k: item
  std::vector<Mat2> S(nf, Mat2::Identity());
  FaceStretch out;
  if (set.border != ConstraintSet::Border::free) {
    const double tol = 1e-9 * std::max(image_width, image_height);
    std::vector<char> on_border(static_cast<size_t>(mesh.num_vertices()), 0);
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      const double x = mesh.V(v, 0), y = mesh.V(v, 1);
      on_border[static_cast<size_t>(v)] = std::abs(x) <= tol || std::abs(y) <= tol ||
                                          std::abs(x - image_width) <= tol ||
                                          std::abs(y - image_height) <= tol;
      if (on_border[static_cast<size_t>(v)] && set.border == ConstraintSet::Border::fixed)
        out.border_vertices.push_back(v);
    }
    for (int f = 0; f < nf; ++f)
      for (int i = 0; i < 3; ++i)
        if (on_border[static_cast<size_t>(mesh.F(f, i))]) owner[f] = -1;
  }
  for (size_t k = 0; k < set.items.size(); ++k) {
    const ConstraintItem& item = set.items[k];
    // The outlines the mesh was built on: no face straddles them.
    const WindingIndex curves(item_outlines(item, image_width, image_height));
    const Eigen::AlignedBox2d& box = curves.box();
    const bool stroke = item.where.kind == ConstraintRegion::Kind::stroke;
    const std::vector<double> arc = stroke ? arc_lengths(item.where.points) : std::vector<double>{};
    const Mat2 constant = item_stretch(item, 0.0);
    for (int f = 0; f < nf; ++f) {
      const Vec2& c = centroid[f];
      if (!box.contains(c)) continue;
      if (curves.winding(c) == 0) continue;
      owner[f] = static_cast<int>(k);
      S[f] = stroke ? stretch_at_point(item, arc, c) : constant;
    }
  }
  for (int f = 0; f < nf; ++f) {
    if (owner[f] == -2) continue;
    out.faces.push_back(f);
    out.stretch.push_back(S[f]);
    out.item.push_back(owner[f]);
  }
  for (size_t i = 0; i < set.pins.size(); ++i) {
    const Vec2& p = set.pins[i];
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      const double d = (mesh.V.row(v).head<2>().transpose() - p).squaredNorm();
      if (d < best_d) {
        best_d = d;
        best = v;
      }
    }
    if (!(std::sqrt(best_d) <= 0.5))
      throw InvalidInput("assign_constraints: " + set.source + ": pins[" + std::to_string(i) +
                         "] " + fmt(p) + " has no mesh vertex within 0.5 px (nearest at " +
                         fmt(std::sqrt(best_d)) + " px); triangulate with the pins as points");
    out.pin_vertex.push_back(best);
  }
  return out;
}

}  // namespace framefield
