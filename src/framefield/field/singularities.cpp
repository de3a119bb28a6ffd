#include "framefield/field/singularities.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "framefield/core/error.h"
#include "framefield/core/frame.h"

namespace framefield {

Singularities cross_field_singularities(const TriMesh& mesh, const VecXd& theta) {
  const char* fn = "cross_field_singularities";
  const int nf = mesh.num_faces(), nv = mesh.num_vertices();
  if (theta.size() != nf)
    throw InvalidInput(std::string(fn) + ": theta must have #F = " + std::to_string(nf) +
                       " entries, got " + std::to_string(theta.size()));
  for (int f = 0; f < nf; ++f)
    if (!std::isfinite(theta(f)))
      throw InvalidInput(std::string(fn) + ": theta(" + std::to_string(f) + ") is not finite");

  // One incident corner (face, local index) per vertex, and the angle sum.
  std::vector<int> corner_face(nv, -1), corner_index(nv, -1);
  VecXd angle_sum = VecXd::Zero(nv);
  for (int f = 0; f < nf; ++f)
    for (int i = 0; i < 3; ++i) {
      const int v = mesh.F(f, i);
      const Vec3 p = mesh.V.row(v);
      const Vec3 a = mesh.V.row(mesh.F(f, (i + 1) % 3)).transpose() - p;
      const Vec3 b = mesh.V.row(mesh.F(f, (i + 2) % 3)).transpose() - p;
      angle_sum(v) += std::atan2(a.cross(b).norm(), a.dot(b));
      if (corner_face[v] < 0) {
        corner_face[v] = f;
        corner_index[v] = i;
      }
    }

  Singularities s;
  s.index = VecXd::Zero(nv);
  s.boundary_index = VecXd::Zero(nv);
  // Boundary vertices start their walk at the face whose edge leaving v is a boundary edge.
  for (int f = 0; f < nf; ++f)
    for (int i = 0; i < 3; ++i)
      if (mesh.TT(f, i) < 0) {
        corner_face[mesh.F(f, i)] = f;
        corner_index[mesh.F(f, i)] = i;
      }
  // Angle (basis of f) of edge j of f.
  auto edge_angle = [&](int f, int j) {
    const Vec3 d = (mesh.V.row(mesh.F(f, (j + 1) % 3)) - mesh.V.row(mesh.F(f, j))).transpose();
    const Vec2 l = mesh.to_local(f, d);
    return std::atan2(l(1), l(0));
  };
  for (int v = 0; v < nv; ++v) {
    if (corner_face[v] < 0) continue;
    const bool boundary = mesh.boundary_vertex(v) != 0;
    // Walk the faces around v counter-clockwise (seen from outside). In face f with
    // corner i at v, the next face shares the edge (F(f, i+2), v), edge index i+2.
    double turning = 0.0;
    int f = corner_face[v], i = corner_index[v];
    const int start = f;
    if (boundary) turning += wrap_centered(theta(f) - edge_angle(f, i), 0.5 * kPi);
    while (true) {
      const int j = (i + 2) % 3;
      const int g = mesh.TT(f, j);
      if (g < 0) {  // boundary: the edge entering v ends the walk
        turning += wrap_centered(edge_angle(f, j) - theta(f), 0.5 * kPi);
        break;
      }
      const int e = mesh.FE(f, j);
      // Angle in g = angle in f + t (mesh.transport: angle in EF(e,0) = angle in EF(e,1) + k).
      const double t = (mesh.EF(e, 0) == g) ? mesh.transport(e) : -mesh.transport(e);
      turning += wrap_centered(theta(g) - theta(f) - t, 0.5 * kPi);
      int k = 0;
      while (mesh.F(g, k) != v) ++k;
      f = g;
      i = k;
      if (f == start) break;
    }
    const double defect = (boundary ? kPi : 2.0 * kPi) - angle_sum(v);
    // The index is a multiple of 1/4 up to rounding (the residual turnings are wrapped to
    // the cross's period); snap it so that counts and sums are exact.
    const double raw = (defect + turning) / (2.0 * kPi);
    const double index = std::round(4.0 * raw) / 4.0;
    s.max_rounding = std::max(s.max_rounding, std::abs(raw - index));
    if (boundary) {
      s.boundary_index(v) = index;
      if (index > 0.125) ++s.boundary_positive;
      if (index < -0.125) ++s.boundary_negative;
      s.boundary_index_sum += index;
    } else {
      s.index(v) = index;
      if (index > 0.125) ++s.positive;
      if (index < -0.125) ++s.negative;
      s.index_sum += index;
    }
  }
  s.total_index_sum = s.index_sum + s.boundary_index_sum;
  return s;
}

}  // namespace framefield
