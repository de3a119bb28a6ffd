// Solving the warp of a user's planar mesh (mesh_warp.h): on the mesh itself, or on a
// refinement of it.
#include "framefield/warp2d/mesh_warp.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "framefield/core/error.h"
#include "framefield/core/polygon_triangulation.h"
#include "framefield/warp2d/detail/constraint_items.h"
#include "framefield/warp2d/region_geometry.h"
#include "framefield/warp2d/triangulate.h"

namespace framefield {
namespace {

/// Signed area of a triangle of positions (x, y) in rows of V.
double signed_area(const MatXd& V, int a, int b, int c) {
  return 0.5 * ((V(b, 0) - V(a, 0)) * (V(c, 1) - V(a, 1)) -
                (V(b, 1) - V(a, 1)) * (V(c, 0) - V(a, 0)));
}

/// The vertex of V (rows x, y) nearest p; `dist` gets the distance.
int nearest_vertex(const MatXd& V, const Vec2& p, double* dist) {
  int best = 0;
  double d = std::numeric_limits<double>::infinity();
  for (int v = 0; v < V.rows(); ++v) {
    const double e = (V.row(v).head<2>().transpose() - p).norm();
    if (e < d) d = e, best = v;
  }
  *dist = d;
  return best;
}

/// With s.mesh and s.face_stretch (pins included) set: the boundary pinned for
/// Border::fixed, the triangulation's time since t0, then finish_warp over the boundary.
void finish_mesh_solve(WarpSolution& s, const ConstraintSet& constraints,
                       const WarpOptions& options, std::chrono::steady_clock::time_point t0) {
  std::vector<int> boundary;
  for (int v = 0; v < s.mesh.num_vertices(); ++v)
    if (s.mesh.boundary_vertex(v)) boundary.push_back(v);
  if (constraints.border == ConstraintSet::Border::fixed) s.face_stretch.border_vertices = boundary;
  s.timings.triangulate = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (options.progress) options.progress("triangulate", 1.0, options.progress_user);
  finish_warp(s, constraints, options, boundary);
}

/// The --refine path of solve_mesh_warp, after the file faces are triangulated (V, F in
/// domain coordinates, tri_face the file face of each triangle, out.warp.mesh their mesh):
/// solves on refine_planar_mesh's refinement with the item outlines and the pins inserted,
/// and moves the user's vertices with the refinement's copies of them.
void solve_refined(const PlanarMesh& mesh, const ConstraintSet& constraints,
                   const WarpOptions& options, const MatXd& V, const MatXi& F,
                   const std::vector<int>& tri_face, std::chrono::steady_clock::time_point t0,
                   MeshWarpSolution& out) {
  const MeshDomain& dom = out.domain;
  WarpSolution& s = out.warp;
  const TriMesh user = std::move(s.mesh);
  RefinedMesh r;
  try {
    r = refine_planar_mesh(V, F, constraint_outlines(constraints, dom.width, dom.height),
                           constraints.pins, options.triangulate);
  } catch (const InvalidInput& e) {
    throw InvalidInput(mesh.source + ": --refine: " + e.what());
  }
  s.mesh = std::move(r.mesh);
  const int nt = s.mesh.num_faces(), nf = static_cast<int>(mesh.faces.size());
  const int ni = static_cast<int>(constraints.items.size());

  // Owners of the refined faces by their centroids, as for images (the outlines are edges).
  std::vector<int> owner(nt, -1);  // -1 none, -2 the kept border, k item
  std::vector<Mat2> S(nt, Mat2::Identity());
  std::vector<Vec2> centroid(nt);
  for (int t = 0; t < nt; ++t) {
    Vec2 c = Vec2::Zero();
    for (int k = 0; k < 3; ++k) c += s.mesh.V.row(s.mesh.F(t, k)).head<2>().transpose() / 3.0;
    centroid[t] = c;
  }
  if (constraints.border != ConstraintSet::Border::free)
    for (int t = 0; t < nt; ++t)
      for (int k = 0; k < 3; ++k)
        if (s.mesh.boundary_vertex(s.mesh.F(t, k))) owner[t] = -2;
  for (int k = 0; k < ni; ++k) {
    const ConstraintItem& item = constraints.items[k];
    const WindingIndex curves(item_outlines(item, dom.width, dom.height));
    const std::vector<double> arc = detail::arc_lengths(item.where.points);
    for (int t = 0; t < nt; ++t) {
      if (!curves.box().contains(centroid[t]) || curves.winding(centroid[t]) == 0) continue;
      owner[t] = k;
      S[t] = detail::stretch_at_point(item, arc, centroid[t]);
    }
  }
  FaceStretch& fs = s.face_stretch;
  for (int t = 0; t < nt; ++t) {
    if (owner[t] == -1) continue;
    fs.faces.push_back(t);
    fs.stretch.push_back(S[t]);
    fs.item.push_back(owner[t] >= 0 ? owner[t] : -1);
  }
  // The file faces' owners by the area of their refined triangles.
  std::vector<std::vector<double>> cover(nf, std::vector<double>(ni + 2, 0.0));
  std::vector<double> face_area(nf, 0.0);
  for (int t = 0; t < nt; ++t) {
    const int src = r.face_source[t];
    if (src < 0) continue;
    const int f = tri_face[src];
    face_area[f] += s.mesh.area(t);
    cover[f][owner[t] >= 0 ? owner[t] : ni + (owner[t] == -2 ? 1 : 0)] += s.mesh.area(t);
  }
  out.face_item.assign(nf, -1);
  out.coverage.assign(nf, 0.0);
  for (int f = 0; f < nf; ++f) {
    int best = -1;
    double best_area = 0.0;
    for (int k = 0; k < ni; ++k)
      if (cover[f][k] > best_area) best_area = cover[f][k], best = k;
    if (best >= 0 && best_area >= 0.5 * face_area[f]) {
      out.face_item[f] = best;
      out.coverage[f] = best_area / face_area[f];
    } else if (cover[f][ni + 1] > 0.0) {
      out.face_item[f] = -2;
    }
  }
  // Pins: vertices of the refinement where they lie in the mesh; else the nearest vertex.
  std::vector<int> user_of(s.mesh.num_vertices(), -1);
  for (size_t v = 0; v < r.input_vertex.size(); ++v) user_of[r.input_vertex[v]] = static_cast<int>(v);
  for (const Vec2& p : constraints.pins) {
    double d = 0.0;
    const int best = nearest_vertex(s.mesh.V, p, &d);
    fs.pin_vertex.push_back(best);
    out.pin_vertex.push_back(user_of[best]);
    out.pin_snap.push_back(d);
  }
  finish_mesh_solve(s, constraints, options, t0);

  // The user's vertices are vertices of the refinement: they move exactly with it.
  MatXd moved(V.rows(), 3);
  for (int v = 0; v < V.rows(); ++v) moved.row(v) = s.deformation.V.row(r.input_vertex[v]);
  out.deformed = mesh;
  out.deformed.V.col(0) = moved.col(0).array() + dom.x0;
  out.deformed.V.col(1) = moved.col(1).array() + dom.y0;
  out.refined_vertex = r.input_vertex;
  std::vector<char> flipped(nf, 0);
  for (int t = 0; t < user.num_faces(); ++t) {
    const double before = signed_area(V, F(t, 0), F(t, 1), F(t, 2));
    const double after = signed_area(moved, F(t, 0), F(t, 1), F(t, 2));
    if (!(before * after > 0.0)) flipped[tri_face[t]] = 1;
  }
  out.flipped_faces = static_cast<int>(std::count(flipped.begin(), flipped.end(), 1));
}

}  // namespace

MeshWarpSolution solve_mesh_warp(const PlanarMesh& mesh, const ConstraintSet& constraints,
                                 const WarpOptions& options, MeshSolve mode) {
  options.validate();
  MeshWarpSolution out;
  out.domain = mesh_domain(mesh);
  const MeshDomain& dom = out.domain;
  WarpSolution& s = out.warp;
  s.width = dom.width;
  s.height = dom.height;
  s.border = constraints.border;
  const auto t0 = std::chrono::steady_clock::now();
  if (options.progress) options.progress("triangulate", 0.0, options.progress_user);

  // Triangulate the file faces as the readers do, in domain coordinates.
  MatXd V(mesh.V.rows(), 3);
  V.col(0) = mesh.V.col(0).array() - dom.x0;
  V.col(1) = mesh.V.col(1).array() - dom.y0;
  V.col(2).setZero();
  std::vector<std::array<int, 3>> tris;
  std::vector<int> tri_face;
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const std::vector<int>& c = mesh.faces[f];
    for (int id : c)
      if (id < 0 || id >= V.rows())
        throw InvalidInput(mesh.source + ": face " + std::to_string(f) + " refers to vertex " +
                           std::to_string(id) + " out of range");
    if (c.size() < 3)
      throw InvalidInput(mesh.source + ": face " + std::to_string(f) + " has fewer than 3 corners");
    std::vector<Vec3> P;
    for (int id : c) P.push_back(V.row(id).transpose());
    const PolygonTriangulation split = triangulate_polygon(P);
    if (split.status != PolygonTriangulation::Status::ok)
      throw InvalidInput(mesh.source + ": face " + std::to_string(f) +
                         " cannot be triangulated (degenerate or self-intersecting)");
    for (const auto& t : split.triangles) {
      tris.push_back({c[t[0]], c[t[1]], c[t[2]]});
      tri_face.push_back(static_cast<int>(f));
    }
  }
  MatXi F(static_cast<int>(tris.size()), 3);
  for (size_t t = 0; t < tris.size(); ++t)
    for (int k = 0; k < 3; ++k) F(t, k) = tris[t][k];
  s.mesh = make_tri_mesh(V, F, mesh.source);
  out.boundary_loops = count_boundary_loops(s.mesh);
  if (mode == MeshSolve::refined) {
    solve_refined(mesh, constraints, options, V, F, tri_face, t0, out);
    return out;
  }

  // Owner of each file face by covered area: 9 equal-area samples per triangle.
  const int nf = static_cast<int>(mesh.faces.size());
  const int ni = static_cast<int>(constraints.items.size());
  std::vector<std::vector<double>> cover(nf, std::vector<double>(ni + 1, 0.0));
  std::vector<double> face_area(nf, 0.0);
  std::vector<Vec2> centroid(nf, Vec2::Zero());
  for (int t = 0; t < s.mesh.num_faces(); ++t) {
    const int f = tri_face[t];
    const Vec2 a = V.row(F(t, 0)).head<2>().transpose(), b = V.row(F(t, 1)).head<2>().transpose(),
               c = V.row(F(t, 2)).head<2>().transpose();
    const double area = std::abs(signed_area(V, F(t, 0), F(t, 1), F(t, 2)));
    face_area[f] += area;
    centroid[f] += area * (a + b + c) / 3.0;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; i + j < 3; ++j) {
        // Centroids of the 9 sub-triangles of the 3 x 3 subdivision.
        for (int up = 0; up < 2; ++up) {
          if (up == 1 && i + j + 1 >= 3) continue;
          const double u = (up == 0) ? (i + 1.0 / 3.0) / 3.0 : (i + 2.0 / 3.0) / 3.0;
          const double w = (up == 0) ? (j + 1.0 / 3.0) / 3.0 : (j + 2.0 / 3.0) / 3.0;
          const Vec2 p = a + u * (b - a) + w * (c - a);
          int owner = ni;  // none
          for (int k = ni - 1; k >= 0; --k)
            if (detail::region_contains(constraints.items[k].where, p)) {
              owner = k;
              break;
            }
          cover[f][owner] += area / 9.0;
        }
      }
  }
  const bool keep_border = constraints.border != ConstraintSet::Border::free;
  std::vector<char> face_on_boundary(nf, 0);
  for (int t = 0; t < s.mesh.num_faces(); ++t)
    for (int k = 0; k < 3; ++k)
      if (s.mesh.boundary_vertex(F(t, k))) face_on_boundary[tri_face[t]] = 1;
  out.face_item.assign(nf, -1);
  out.coverage.assign(nf, 0.0);
  std::vector<Mat2> face_S(nf, Mat2::Identity());
  for (int f = 0; f < nf; ++f) {
    centroid[f] /= face_area[f];
    int best = -1;
    double best_area = 0.0;
    for (int k = 0; k < ni; ++k)
      if (cover[f][k] > best_area) {
        best_area = cover[f][k];
        best = k;
      }
    if (best >= 0 && best_area >= 0.5 * face_area[f]) {
      out.face_item[f] = best;
      out.coverage[f] = best_area / face_area[f];
      const ConstraintItem& item = constraints.items[best];
      face_S[f] = detail::stretch_at_point(item, detail::arc_lengths(item.where.points), centroid[f]);
    } else if (keep_border && face_on_boundary[f]) {
      out.face_item[f] = -2;
    }
  }
  FaceStretch& fs = s.face_stretch;
  for (int t = 0; t < s.mesh.num_faces(); ++t) {
    const int f = tri_face[t];
    if (out.face_item[f] == -1) continue;
    fs.faces.push_back(t);
    fs.stretch.push_back(face_S[f]);
    fs.item.push_back(out.face_item[f] >= 0 ? out.face_item[f] : -1);
  }
  for (const Vec2& p : constraints.pins) {
    double d = 0.0;
    const int best = nearest_vertex(V, p, &d);
    fs.pin_vertex.push_back(best);
    out.pin_vertex.push_back(best);
    out.pin_snap.push_back(d);
  }
  finish_mesh_solve(s, constraints, options, t0);

  out.deformed = mesh;
  out.deformed.V.col(0) = s.deformation.V.col(0).array() + dom.x0;
  out.deformed.V.col(1) = s.deformation.V.col(1).array() + dom.y0;
  std::vector<char> flipped(nf, 0);
  for (int t = 0; t < s.mesh.num_faces(); ++t) {
    const double before = signed_area(V, F(t, 0), F(t, 1), F(t, 2));
    const double after = signed_area(s.deformation.V, F(t, 0), F(t, 1), F(t, 2));
    if (!(before * after > 0.0)) flipped[tri_face[t]] = 1;
  }
  out.flipped_faces = static_cast<int>(std::count(flipped.begin(), flipped.end(), 1));
  return out;
}

}  // namespace framefield
