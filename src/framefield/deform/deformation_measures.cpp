#include "framefield/deform/deformation_measures.h"

#include <algorithm>
#include <cmath>

#include "framefield/core/error.h"
#include "framefield/core/frame.h"
#include "framefield/deform/detail/deform_checks.h"
#include "framefield/deform/detail/rotation_fit.h"

namespace framefield {

using detail::check_field;
using detail::check_mesh;
using detail::check_positions;
using detail::str;
using detail::vertex_of;
using Mat32 = Eigen::Matrix<double, 3, 2>;

bool is_planar(const TriMesh& mesh) {
  if (mesh.num_vertices() == 0 || mesh.N.rows() != mesh.num_faces()) return false;
  const double tol = 1e-12 * std::max(1.0, mesh.bbox_diagonal());
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (std::abs(mesh.V(v, 2)) > tol) return false;
  for (int f = 0; f < mesh.num_faces(); ++f)
    if (!(mesh.N(f, 2) > 0.5)) return false;
  return true;
}

Eigen::Matrix<double, 3, 2> face_jacobian(const TriMesh& rest, const MatXd& V_deformed, int f) {
  check_mesh(rest, "face_jacobian");
  if (V_deformed.rows() != rest.num_vertices() ||
      (V_deformed.cols() != 3 && V_deformed.cols() != 2))
    throw InvalidInput(
        "face_jacobian: V_deformed must be #V x 3 (#V = " + str(rest.num_vertices()) + "), got " +
        str(V_deformed.rows()) + " x " + str(V_deformed.cols()));
  if (f < 0 || f >= rest.num_faces())
    throw InvalidInput("face_jacobian: face " + str(f) + " is out of range [0, " +
                       str(rest.num_faces()) + ")");
  const Vec3 p0 = vertex_of(V_deformed, rest.F(f, 0));
  Mat32 D;
  D.col(0) = vertex_of(V_deformed, rest.F(f, 1)) - p0;
  D.col(1) = vertex_of(V_deformed, rest.F(f, 2)) - p0;
  return D * rest.local_edges(f).inverse();
}

double deformation_error(const TriMesh& rest, const MatXd& V_deformed, const FrameField& field) {
  check_mesh(rest, "deformation_error");
  check_positions(rest, V_deformed, "deformation_error", "V_deformed");
  check_field(rest, field, "deformation_error");
  double sum = 0.0;
  for (int f = 0; f < rest.num_faces(); ++f) {
    const Mat32 M = face_jacobian(rest, V_deformed, f) * field.frame(f);
    // sqrt(M^T M) has the singular values of M as eigenvalues; the closed form
    // spd_sqrt stays accurate near the identity, where E_d is small.
    const double err = (spd_sqrt(M.transpose() * M) - Mat2::Identity()).norm();
    sum += rest.area(f) * err;
  }
  return sum / rest.total_area();
}

int count_flipped_triangles(const TriMesh& rest, const MatXd& V_deformed) {
  check_mesh(rest, "count_flipped_triangles");
  check_positions(rest, V_deformed, "count_flipped_triangles", "V_deformed");
  const int nf = rest.num_faces();
  int flipped = 0;
  if (is_planar(rest)) {
    for (int f = 0; f < nf; ++f) {
      const Vec3 p0 = vertex_of(V_deformed, rest.F(f, 0));
      const Vec3 n = (vertex_of(V_deformed, rest.F(f, 1)) - p0)
                         .cross(vertex_of(V_deformed, rest.F(f, 2)) - p0);
      if (!(n.z() > 0.0)) ++flipped;
    }
    return flipped;
  }
  for (int f = 0; f < nf; ++f) {
    const Vec3 p0 = vertex_of(V_deformed, rest.F(f, 0));
    const Vec3 n =
        (vertex_of(V_deformed, rest.F(f, 1)) - p0).cross(vertex_of(V_deformed, rest.F(f, 2)) - p0);
    if (!(n.dot(detail::carried_rest_normal(rest, V_deformed, f)) > 0.0)) ++flipped;
  }
  return flipped;
}

int count_folded_edges(const TriMesh& rest, const MatXd& V_deformed) {
  check_mesh(rest, "count_folded_edges");
  check_positions(rest, V_deformed, "count_folded_edges", "V_deformed");
  const int nf = rest.num_faces();
  MatXd N(nf, 3);
  for (int f = 0; f < nf; ++f) {
    const Vec3 p0 = vertex_of(V_deformed, rest.F(f, 0));
    N.row(f) = (vertex_of(V_deformed, rest.F(f, 1)) - p0)
                   .cross(vertex_of(V_deformed, rest.F(f, 2)) - p0)
                   .transpose();
  }
  int folded = 0;
  for (int f = 0; f < nf; ++f)
    for (int i = 0; i < 3; ++i) {
      const int g = rest.TT(f, i);
      if (g <= f) continue;  // each interior edge once
      const bool was_open = rest.N.row(f).dot(rest.N.row(g)) > 0.0;
      if (was_open && !(N.row(f).dot(N.row(g)) > 0.0)) ++folded;
    }
  return folded;
}

}  // namespace framefield
