#include "framefield/deform/detail/deform_checks.h"

#include <cmath>

#include "framefield/core/error.h"
#include "framefield/core/frame.h"
#include "framefield/deform/injectivity.h"

namespace framefield {
namespace detail {

std::string str(long long i) {
  return std::to_string(i);
}

Vec3 vertex_of(const MatXd& V, int i) {
  if (V.cols() == 3) return V.row(i).transpose();
  return Vec3(V(i, 0), V(i, 1), 0.0);
}

void check_positions(const TriMesh& rest, const MatXd& V, const char* function,
                     const char* argument) {
  if (V.rows() != rest.num_vertices() || (V.cols() != 3 && V.cols() != 2))
    throw InvalidInput(std::string(function) + ": " + argument +
                       " must be #V x 3 (#V = " + str(rest.num_vertices()) + "), got " +
                       str(V.rows()) + " x " + str(V.cols()));
  for (int v = 0; v < V.rows(); ++v)
    if (!V.row(v).allFinite())
      throw InvalidInput(std::string(function) + ": " + argument + " row " + str(v) +
                         " is not finite");
}

void check_mesh(const TriMesh& mesh, const char* function) {
  const int nf = mesh.num_faces();
  if (nf == 0 || mesh.area.size() != nf || mesh.B1.rows() != nf || mesh.B2.rows() != nf ||
      mesh.N.rows() != nf || mesh.TT.rows() != nf || mesh.V.cols() != 3)
    throw InvalidInput(std::string(function) +
                       ": mesh is empty or not initialised (build it with make_tri_mesh)");
}

void check_field(const TriMesh& mesh, const FrameField& field, const char* function) {
  const int nf = mesh.num_faces();
  if (field.theta.size() != nf)
    throw InvalidInput(std::string(function) + ": field.theta must have #F = " + str(nf) +
                       " entries, got " + str(field.theta.size()));
  if (field.W.rows() != nf || field.W.cols() != 3)
    throw InvalidInput(std::string(function) + ": field.W must be #F x 3 (#F = " + str(nf) +
                       "), got " + str(field.W.rows()) + " x " + str(field.W.cols()));
  for (int f = 0; f < nf; ++f) {
    if (!std::isfinite(field.theta(f)) || !field.W.row(f).allFinite())
      throw InvalidInput(std::string(function) + ": field of face " + str(f) + " is not finite");
    if (!is_spd(field.tensor(f)))
      throw InvalidInput(std::string(function) + ": field.W of face " + str(f) +
                         " is not symmetric positive definite");
  }
}

void check_finite(double E, const MatXd& P, int it) {
  if (!std::isfinite(E) || !P.allFinite())
    throw SolverError("FrameDeformer::solve: iteration " + str(it) +
                      " produced non-finite positions or energy");
}

bool has_flip_2d(const MatXd& P, const MatXi& F, int* first) {
  for (int f = 0; f < F.rows(); ++f)
    if (!(signed_area2(P, F, f) > 0.0)) {
      if (first) *first = f;
      return true;
    }
  return false;
}

}  // namespace detail
}  // namespace framefield
