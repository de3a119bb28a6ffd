#include "framefield/deform/deformed_field.h"

#include <cmath>

#include "framefield/core/error.h"
#include "framefield/core/frame.h"
#include "framefield/deform/deformation_measures.h"
#include "framefield/deform/detail/deform_checks.h"

namespace framefield {

using detail::check_field;
using detail::check_mesh;
using detail::str;
using Mat32 = Eigen::Matrix<double, 3, 2>;

DeformedField deformed_frame_field(const TriMesh& rest, const TriMesh& deformed,
                                   const FrameField& field) {
  check_mesh(rest, "deformed_frame_field");
  check_mesh(deformed, "deformed_frame_field");
  if (deformed.num_faces() != rest.num_faces() || deformed.num_vertices() != rest.num_vertices())
    throw InvalidInput("deformed_frame_field: deformed mesh has " + str(deformed.num_vertices()) +
                       " vertices and " + str(deformed.num_faces()) + " faces, rest has " +
                       str(rest.num_vertices()) + " and " + str(rest.num_faces()));
  for (int f = 0; f < rest.num_faces(); ++f)
    if (deformed.F.row(f) != rest.F.row(f))
      throw InvalidInput("deformed_frame_field: face " + str(f) +
                         " of the deformed mesh differs from the rest mesh");
  check_field(rest, field, "deformed_frame_field");
  const int nf = rest.num_faces();
  DeformedField out;
  out.frames.theta.resize(nf);
  out.frames.W.resize(nf, 3);
  out.cross.resize(nf);
  for (int f = 0; f < nf; ++f) {
    const Mat32 M = face_jacobian(rest, deformed.V, f) * field.frame(f);
    Mat2 A;
    A.col(0) = deformed.to_local(f, M.col(0));
    A.col(1) = deformed.to_local(f, M.col(1));
    CrossTensor ct;
    try {
      ct = decompose_frame(A);
    } catch (const InvalidInput& e) {
      throw InvalidInput("deformed_frame_field: face " + str(f) + ": " + e.what());
    }
    out.frames.theta(f) = ct.theta;
    out.frames.W.row(f) << ct.W(0, 0), ct.W(0, 1), ct.W(1, 1);
    const double phi = std::atan2(A(1, 0) - A(0, 1), A(0, 0) + A(1, 1));
    out.cross(f) = wrap_positive(phi, 0.5 * kPi);
  }
  return out;
}

}  // namespace framefield
