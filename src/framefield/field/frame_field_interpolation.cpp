#include "framefield/field/frame_field_interpolation.h"

#include <cmath>
#include <string>
#include <vector>

#include "framefield/core/error.h"
#include "framefield/core/frame.h"
#include "framefield/core/sparse_solver.h"

namespace framefield {
namespace {

// Checks ids are in range and unique. Returns a per-face map: constraint index or -1.
std::vector<int> constraint_slots(const char* fn, const TriMesh& mesh,
                                  const std::vector<int>& faces, const char* arg) {
  const int nf = mesh.num_faces();
  std::vector<int> slot(nf, -1);
  for (size_t i = 0; i < faces.size(); ++i) {
    const int f = faces[i];
    if (f < 0 || f >= nf)
      throw InvalidInput(std::string(fn) + ": " + arg + "[" + std::to_string(i) + "] = " +
                         std::to_string(f) + " is out of range [0, " + std::to_string(nf) + ")");
    if (slot[f] >= 0)
      throw InvalidInput(std::string(fn) + ": " + arg + "[" + std::to_string(i) +
                         "] = " + std::to_string(f) + " repeats " + arg + "[" +
                         std::to_string(slot[f]) + "]");
    slot[f] = static_cast<int>(i);
  }
  return slot;
}

// Connected components of the face graph: label per face, number of components.
std::vector<int> face_components(const TriMesh& mesh, int& count) {
  const int nf = mesh.num_faces();
  std::vector<int> label(nf, -1), stack;
  count = 0;
  for (int s = 0; s < nf; ++s) {
    if (label[s] >= 0) continue;
    label[s] = count;
    stack.push_back(s);
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      for (int i = 0; i < 3; ++i) {
        const int g = mesh.TT(f, i);
        if (g >= 0 && label[g] < 0) {
          label[g] = count;
          stack.push_back(g);
        }
      }
    }
    ++count;
  }
  return label;
}

// Assembles and solves the constrained quadratic problem
//   min sum_e w_e ||x_f0 - R_e x_f1||^2,  R_e = block(e) orthogonal D x D,
// over the faces with index[f] >= 0, the others fixed at `fixed` (#F x D).
// Only the lower triangle of the symmetric system is assembled.
// `index` maps a face to its unknown block (or -1 when fixed / not solved).
template <int D, class BlockFn>
MatXd solve_constrained(const TriMesh& mesh, const VecXd& w, const std::vector<int>& index,
                        int num_free, const MatXd& fixed, BlockFn block, const std::string& what) {
  using MatD = Eigen::Matrix<double, D, D>;
  using VecD = Eigen::Matrix<double, D, 1>;
  std::vector<Triplet> t;
  t.reserve(static_cast<size_t>(D * D + 2 * D) * mesh.num_edges());
  VecXd rhs = VecXd::Zero(static_cast<Eigen::Index>(D) * num_free);
  for (int e = 0; e < mesh.num_edges(); ++e) {
    const int f0 = mesh.EF(e, 0), f1 = mesh.EF(e, 1);
    if (f1 < 0 || !(w(e) > 0.0)) continue;
    const int i0 = index[f0], i1 = index[f1];
    if (i0 < 0 && i1 < 0) continue;
    const MatD R = block(mesh.transport(e));
    const double we = w(e);
    if (i0 >= 0)
      for (int d = 0; d < D; ++d) t.emplace_back(D * i0 + d, D * i0 + d, we);
    if (i1 >= 0)
      for (int d = 0; d < D; ++d) t.emplace_back(D * i1 + d, D * i1 + d, we);
    if (i0 >= 0 && i1 >= 0) {
      // Lower triangle only (SpdSolver reads no more): block (i0, i1) = -w R.
      for (int r = 0; r < D; ++r)
        for (int c = 0; c < D; ++c) {
          if (i0 > i1)
            t.emplace_back(D * i0 + r, D * i1 + c, -we * R(r, c));
          else
            t.emplace_back(D * i1 + c, D * i0 + r, -we * R(r, c));
        }
    } else if (i0 >= 0) {
      const VecD x1 = fixed.row(f1).transpose();
      rhs.segment<D>(D * i0) += we * (R * x1);
    } else {
      const VecD x0 = fixed.row(f0).transpose();
      rhs.segment<D>(D * i1) += we * (R.transpose() * x0);
    }
  }
  SpMat A(D * num_free, D * num_free);
  A.setFromTriplets(t.begin(), t.end());
  SpdSolver solver;
  solver.factor(A, what);
  return solver.solve(rhs);
}

Mat2 cross_block(double k) {
  return rotation(4.0 * k);
}

}  // namespace

VecXd smooth_cross_field(const TriMesh& mesh, const std::vector<int>& faces,
                         const std::vector<double>& theta, const InterpolationOptions& options) {
  const char* fn = "smooth_cross_field";
  if (faces.size() != theta.size())
    throw InvalidInput(std::string(fn) + ": faces has " + std::to_string(faces.size()) +
                       " entries but theta has " + std::to_string(theta.size()));
  const std::vector<int> slot = constraint_slots(fn, mesh, faces, "faces");
  for (size_t i = 0; i < theta.size(); ++i)
    if (!std::isfinite(theta[i]))
      throw InvalidInput(std::string(fn) + ": theta[" + std::to_string(i) + "] (face " +
                         std::to_string(faces[i]) + ") is not finite");

  const int nf = mesh.num_faces();
  const VecXd w = face_edge_weights(mesh, options.weights);
  int ncomp = 0;
  const std::vector<int> comp = face_components(mesh, ncomp);
  std::vector<char> constrained_comp(ncomp, 0);
  for (int f : faces) constrained_comp[comp[f]] = 1;

  // u = exp(4 i theta) as (re, im) per face.
  MatXd U = MatXd::Zero(nf, 2);
  for (size_t i = 0; i < faces.size(); ++i)
    U.row(faces[i]) << std::cos(4.0 * theta[i]), std::sin(4.0 * theta[i]);

  // Free faces of constrained components: one linear solve with the constraints eliminated.
  std::vector<int> index(nf, -1);
  int nfree = 0;
  for (int f = 0; f < nf; ++f)
    if (slot[f] < 0 && constrained_comp[comp[f]]) index[f] = nfree++;
  if (nfree > 0) {
    const VecXd x =
        solve_constrained<2>(mesh, w, index, nfree, U, cross_block, std::string(fn) + " system");
    for (int f = 0; f < nf; ++f)
      if (index[f] >= 0) U.row(f) << x(2 * index[f]), x(2 * index[f] + 1);
  }

  // Components without a constraint: the smoothest field, i.e. the eigenvector of the
  // smallest eigenvalue of the (PSD) energy matrix, by inverse iteration with a tiny shift.
  for (int c = 0; c < ncomp; ++c) {
    if (constrained_comp[c]) continue;
    std::fill(index.begin(), index.end(), -1);
    int n = 0;
    for (int f = 0; f < nf; ++f)
      if (comp[f] == c) index[f] = n++;
    std::vector<Triplet> t;
    double max_diag = 0.0;
    VecXd diag = VecXd::Zero(2 * n);
    for (int e = 0; e < mesh.num_edges(); ++e) {
      const int f0 = mesh.EF(e, 0), f1 = mesh.EF(e, 1);
      if (f1 < 0 || index[f0] < 0 || !(w(e) > 0.0)) continue;
      const int i0 = index[f0], i1 = index[f1];
      const Mat2 R = cross_block(mesh.transport(e));
      for (int d = 0; d < 2; ++d) {
        diag(2 * i0 + d) += w(e);
        diag(2 * i1 + d) += w(e);
      }
      for (int r = 0; r < 2; ++r)
        for (int s = 0; s < 2; ++s) {
          t.emplace_back(2 * i0 + r, 2 * i1 + s, -w(e) * R(r, s));
          t.emplace_back(2 * i1 + s, 2 * i0 + r, -w(e) * R(r, s));
        }
    }
    max_diag = diag.size() ? diag.maxCoeff() : 0.0;
    const double shift = 1e-9 * std::max(max_diag, 1.0);
    for (int i = 0; i < 2 * n; ++i) t.emplace_back(i, i, diag(i) + shift);
    SpMat A(2 * n, 2 * n);
    A.setFromTriplets(t.begin(), t.end());
    SpdSolver solver;
    solver.factor(A, std::string(fn) + " eigen system");
    VecXd x = VecXd::Zero(2 * n);
    for (int i = 0; i < n; ++i) x(2 * i) = 1.0;  // u = 1 on every face of the component
    x.normalize();
    for (int it = 0; it < 500; ++it) {
      VecXd y = solver.solve(x);
      const double norm = y.norm();
      if (!(norm > 0.0)) break;
      y /= norm;
      const double change = (y - x).norm();
      x = y;
      if (change < 1e-11) break;
    }
    for (int f = 0; f < nf; ++f)
      if (index[f] >= 0) U.row(f) << x(2 * index[f]), x(2 * index[f] + 1);
  }

  VecXd result(nf);
  for (int f = 0; f < nf; ++f) {
    const int s = slot[f];
    result(f) = s >= 0 ? wrap_positive(theta[s], 0.5 * kPi)
                       : wrap_positive(0.25 * std::atan2(U(f, 1), U(f, 0)), 0.5 * kPi);
  }
  return result;
}

MatXd harmonic_tensor_field(const TriMesh& mesh, const std::vector<int>& faces, const MatXd& W,
                            const InterpolationOptions& options) {
  const char* fn = "harmonic_tensor_field";
  if (faces.empty()) throw InvalidInput(std::string(fn) + ": no constrained face");
  if (W.rows() != static_cast<Eigen::Index>(faces.size()) || W.cols() != 3)
    throw InvalidInput(std::string(fn) + ": W must be #C x 3 = " + std::to_string(faces.size()) +
                       " x 3, got " + std::to_string(W.rows()) + " x " + std::to_string(W.cols()));
  const std::vector<int> slot = constraint_slots(fn, mesh, faces, "faces");
  for (size_t i = 0; i < faces.size(); ++i) {
    const Eigen::Index r = static_cast<Eigen::Index>(i);
    if (!W.row(r).allFinite())
      throw InvalidInput(std::string(fn) + ": W row " + std::to_string(i) + " (face " +
                         std::to_string(faces[i]) + ") is not finite");
    Mat2 S;
    S << W(r, 0), W(r, 1), W(r, 1), W(r, 2);
    if (!is_spd(S))
      throw InvalidInput(std::string(fn) + ": W row " + std::to_string(i) + " (face " +
                         std::to_string(faces[i]) + ") is not positive definite");
  }

  const int nf = mesh.num_faces();
  const VecXd w = face_edge_weights(mesh, options.weights);
  int ncomp = 0;
  const std::vector<int> comp = face_components(mesh, ncomp);
  std::vector<char> constrained_comp(ncomp, 0);
  for (int f : faces) constrained_comp[comp[f]] = 1;

  // Coordinates x = (a, sqrt2 b, c); faces of unconstrained components get W = I.
  const double r2 = std::sqrt(2.0);
  MatXd X(nf, 3);
  X.col(0).setOnes();
  X.col(1).setZero();
  X.col(2).setOnes();
  for (size_t i = 0; i < faces.size(); ++i) {
    const Eigen::Index r = static_cast<Eigen::Index>(i);
    X.row(faces[i]) << W(r, 0), r2 * W(r, 1), W(r, 2);
  }
  std::vector<int> index(nf, -1);
  int nfree = 0;
  for (int f = 0; f < nf; ++f)
    if (slot[f] < 0 && constrained_comp[comp[f]]) index[f] = nfree++;
  if (nfree > 0) {
    const VecXd x = solve_constrained<3>(mesh, w, index, nfree, X, tensor_transport,
                                         std::string(fn) + " system");
    for (int f = 0; f < nf; ++f)
      if (index[f] >= 0) X.row(f) = x.segment<3>(3 * index[f]).transpose();
  }
  MatXd result(nf, 3);
  result.col(0) = X.col(0);
  result.col(1) = X.col(1) / r2;
  result.col(2) = X.col(2);
  return result;
}

FrameField interpolate_frame_field(const TriMesh& mesh, const FrameConstraints& constraints,
                                   const InterpolationOptions& options) {
  const char* fn = "interpolate_frame_field";
  const size_t nc = constraints.faces.size();
  if (constraints.frames.size() != nc)
    throw InvalidInput(std::string(fn) + ": constraints.faces has " + std::to_string(nc) +
                       " entries but constraints.frames has " +
                       std::to_string(constraints.frames.size()));
  if (nc == 0) throw InvalidInput(std::string(fn) + ": no constraint");
  constraint_slots(fn, mesh, constraints.faces, "constraints.faces");
  std::vector<double> theta(nc);
  MatXd W(static_cast<Eigen::Index>(nc), 3);
  for (size_t i = 0; i < nc; ++i) {
    CrossTensor ct;
    try {
      ct = decompose_frame(constraints.frames[i]);
    } catch (const InvalidInput& e) {
      throw InvalidInput(std::string(fn) + ": constraint " + std::to_string(i) + " (face " +
                         std::to_string(constraints.faces[i]) + "): " + e.what());
    }
    theta[i] = ct.theta;
    W.row(static_cast<Eigen::Index>(i)) << ct.W(0, 0), ct.W(0, 1), ct.W(1, 1);
  }
  FrameField field;
  field.theta = smooth_cross_field(mesh, constraints.faces, theta, options);
  field.W = harmonic_tensor_field(mesh, constraints.faces, W, options);
  return field;
}

}  // namespace framefield
