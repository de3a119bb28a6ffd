#include "framefield/field/frame_field_interpolation.h"

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <complex>
#include <string>
#include <utility>
#include <vector>

#include "framefield/core/error.h"
#include "framefield/core/frame.h"
#include "framefield/core/sparse_solver.h"
#include "framefield/core/topology.h"

namespace framefield {
namespace {

using Complex = std::complex<double>;
using SpMatC = Eigen::SparseMatrix<Complex>;
using VecXc = Eigen::VectorXcd;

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

// The unknowns of a constrained problem: the unconstrained faces of the components that
// hold a constraint. They are numbered in a fill-reducing (AMD) elimination order of
// their face graph; every energy below lives on that graph with the same sparsity, so
// the ordering is computed once and the systems are assembled already permuted.
struct FreeFaces {
  VecXd w;                             // #E edge weights
  std::vector<int> comp;               // #F component label
  int num_comps = 0;                   // number of components
  std::vector<char> constrained_comp;  // per component: 1 if it holds a constraint
  std::vector<int> index;              // #F unknown id (elimination order) or -1
  int count = 0;                       // number of unknowns
};

// True when edge e couples its two faces in the energies.
bool couples(const TriMesh& mesh, const VecXd& w, int e) {
  return mesh.EF(e, 1) >= 0 && w(e) > 0.0;
}

FreeFaces free_faces(const TriMesh& mesh, const std::vector<int>& slot,
                     const std::vector<int>& faces, const InterpolationOptions& options) {
  options.validate();
  const int nf = mesh.num_faces();
  FreeFaces ff;
  ff.w = face_edge_weights(mesh, options.weights);
  FaceComponents components = face_components(mesh);
  ff.comp = std::move(components.label);
  ff.num_comps = components.count();
  ff.constrained_comp.assign(ff.num_comps, 0);
  for (int f : faces) ff.constrained_comp[ff.comp[f]] = 1;
  std::vector<int> natural(nf, -1);
  int n = 0;
  for (int f = 0; f < nf; ++f)
    if (slot[f] < 0 && ff.constrained_comp[ff.comp[f]]) natural[f] = n++;
  ff.count = n;
  ff.index.assign(nf, -1);
  if (n == 0) return ff;

  // Symmetric pattern of the free-face graph, then its AMD ordering.
  std::vector<Triplet> t;
  t.reserve(static_cast<size_t>(n) + 2 * static_cast<size_t>(mesh.num_edges()));
  for (int i = 0; i < n; ++i) t.emplace_back(i, i, 1.0);
  for (int e = 0; e < mesh.num_edges(); ++e) {
    if (!couples(mesh, ff.w, e)) continue;
    const int i0 = natural[mesh.EF(e, 0)], i1 = natural[mesh.EF(e, 1)];
    if (i0 < 0 || i1 < 0) continue;
    t.emplace_back(i0, i1, 1.0);
    t.emplace_back(i1, i0, 1.0);
  }
  SpMat pattern(n, n);
  pattern.setFromTriplets(t.begin(), t.end());
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> order;
  Eigen::AMDOrdering<int>()(pattern, order);
  // order.indices()(k) is the natural id of the k-th unknown to eliminate.
  std::vector<int> position(n);
  for (int k = 0; k < n; ++k) position[order.indices()(k)] = k;
  for (int f = 0; f < nf; ++f)
    if (natural[f] >= 0) ff.index[f] = position[natural[f]];
  return ff;
}

// Lower triangle A and right-hand side b of the Hermitian positive definite system of
//   min sum_e w_e |x_f0 - r(k_e) x_f1|^2,  |r| = 1 (r = 1 for a scalar energy),
// over the free faces, the other faces fixed at `fixed` (#F values). Every free face
// gets a diagonal entry, so all systems on `ff` share one sparsity pattern.
template <class Scalar, class RotationFn>
void assemble(const TriMesh& mesh, const FreeFaces& ff,
              const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& fixed, RotationFn r,
              Eigen::SparseMatrix<Scalar>& A, Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& b) {
  using Eigen::numext::conj;
  std::vector<Eigen::Triplet<Scalar>> t;
  t.reserve(static_cast<size_t>(ff.count) + 3 * static_cast<size_t>(mesh.num_edges()));
  for (int i = 0; i < ff.count; ++i) t.emplace_back(i, i, Scalar(0));
  b.setZero(ff.count);
  for (int e = 0; e < mesh.num_edges(); ++e) {
    if (!couples(mesh, ff.w, e)) continue;
    const int f0 = mesh.EF(e, 0), f1 = mesh.EF(e, 1);
    const int i0 = ff.index[f0], i1 = ff.index[f1];
    if (i0 < 0 && i1 < 0) continue;
    const double we = ff.w(e);
    const Scalar re = r(mesh.transport(e));
    if (i0 >= 0) t.emplace_back(i0, i0, Scalar(we));
    if (i1 >= 0) t.emplace_back(i1, i1, Scalar(we));
    if (i0 >= 0 && i1 >= 0) {
      // A(i0, i1) = -w r and A(i1, i0) = -w conj(r); keep the one below the diagonal.
      if (i0 > i1)
        t.emplace_back(i0, i1, -we * re);
      else
        t.emplace_back(i1, i0, -we * conj(re));
    } else if (i0 >= 0) {
      b(i0) += we * re * fixed(f1);
    } else {
      b(i1) += we * conj(re) * fixed(f0);
    }
  }
  A.resize(ff.count, ff.count);
  A.setFromTriplets(t.begin(), t.end());
}

// Sparse Cholesky of systems assembled by `assemble` (already in elimination order).
// The symbolic analysis of the first system is reused for the later ones, which must
// come from the same FreeFaces (hence have the same pattern).
template <class Scalar>
class PreorderedCholesky {
 public:
  using Vec = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using Mat = Eigen::SparseMatrix<Scalar>;

  Vec solve(const Mat& A, const Vec& b, const std::string& what) {
    if (!analysed_) {
      llt_.analyzePattern(A);
      analysed_ = true;
    }
    llt_.factorize(A);
    if (llt_.info() != Eigen::Success)
      throw SolverError(what + ": Cholesky factorisation failed (matrix not positive definite)");
    Vec x = llt_.solve(b);
    if (llt_.info() != Eigen::Success || !x.allFinite())
      throw SolverError(what + ": triangular solve failed");
    return x;
  }

 private:
  Eigen::SimplicialLLT<Mat, Eigen::Lower, Eigen::NaturalOrdering<int>> llt_;
  bool analysed_ = false;
};

Mat2 cross_block(double k) {
  return rotation(4.0 * k);
}

// Checks the inputs of smooth_cross_field; returns the constraint slot of every face.
std::vector<int> check_cross_input(const char* fn, const TriMesh& mesh,
                                   const std::vector<int>& faces,
                                   const std::vector<double>& theta) {
  if (faces.size() != theta.size())
    throw InvalidInput(std::string(fn) + ": faces has " + std::to_string(faces.size()) +
                       " entries but theta has " + std::to_string(theta.size()));
  std::vector<int> slot = constraint_slots(fn, mesh, faces, "faces");
  for (size_t i = 0; i < theta.size(); ++i)
    if (!std::isfinite(theta[i]))
      throw InvalidInput(std::string(fn) + ": theta[" + std::to_string(i) + "] (face " +
                         std::to_string(faces[i]) + ") is not finite");
  return slot;
}

// Checks the inputs of harmonic_tensor_field; returns the constraint slot of every face.
std::vector<int> check_tensor_input(const char* fn, const TriMesh& mesh,
                                    const std::vector<int>& faces, const MatXd& W) {
  if (faces.empty()) throw InvalidInput(std::string(fn) + ": no constrained face");
  if (W.rows() != static_cast<Eigen::Index>(faces.size()) || W.cols() != 3)
    throw InvalidInput(std::string(fn) + ": W must be #C x 3 = " + std::to_string(faces.size()) +
                       " x 3, got " + std::to_string(W.rows()) + " x " + std::to_string(W.cols()));
  std::vector<int> slot = constraint_slots(fn, mesh, faces, "faces");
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
  return slot;
}

// smooth_cross_field on checked input. u = exp(4 i theta) is solved for as one complex
// unknown per face: the energy is the Hermitian form of the connection Laplacian with
// rotation exp(4 i k_e), an n x n complex system instead of the real 2n x 2n one.
VecXd cross_angles(const TriMesh& mesh, const FreeFaces& ff, const std::vector<int>& slot,
                   const std::vector<int>& faces, const std::vector<double>& theta,
                   PreorderedCholesky<Complex>& solver, const char* fn) {
  const int nf = mesh.num_faces();
  VecXc U = VecXc::Zero(nf);
  for (size_t i = 0; i < faces.size(); ++i) U(faces[i]) = std::polar(1.0, 4.0 * theta[i]);

  // Free faces of constrained components: one linear solve with the constraints eliminated.
  if (ff.count > 0) {
    SpMatC A;
    VecXc b;
    assemble(
        mesh, ff, U, [](double k) { return std::polar(1.0, 4.0 * k); }, A, b);
    const VecXc x = solver.solve(A, b, std::string(fn) + " system");
    for (int f = 0; f < nf; ++f)
      if (ff.index[f] >= 0) U(f) = x(ff.index[f]);
  }

  // Components without a constraint: the smoothest field, i.e. the eigenvector of the
  // smallest eigenvalue of the (PSD) energy matrix, by inverse iteration with a tiny shift.
  const VecXd& w = ff.w;
  std::vector<int> index(nf, -1);
  for (int c = 0; c < ff.num_comps; ++c) {
    if (ff.constrained_comp[c]) continue;
    std::fill(index.begin(), index.end(), -1);
    int n = 0;
    for (int f = 0; f < nf; ++f)
      if (ff.comp[f] == c) index[f] = n++;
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
    SpdSolver eigen_solver;
    eigen_solver.factor(A, std::string(fn) + " eigen system");
    VecXd x = VecXd::Zero(2 * n);
    for (int i = 0; i < n; ++i) x(2 * i) = 1.0;  // u = 1 on every face of the component
    x.normalize();
    for (int it = 0; it < 500; ++it) {
      VecXd y = eigen_solver.solve(x);
      const double norm = y.norm();
      if (!(norm > 0.0)) break;
      y /= norm;
      const double change = (y - x).norm();
      x = y;
      if (change < 1e-11) break;
    }
    for (int f = 0; f < nf; ++f)
      if (index[f] >= 0) U(f) = Complex(x(2 * index[f]), x(2 * index[f] + 1));
  }

  VecXd result(nf);
  for (int f = 0; f < nf; ++f) {
    const int s = slot[f];
    result(f) = s >= 0 ? wrap_positive(theta[s], 0.5 * kPi)
                       : wrap_positive(0.25 * std::arg(U(f)), 0.5 * kPi);
  }
  return result;
}

// harmonic_tensor_field on checked input. In the orthonormal coordinates
//   t = (a + c) / sqrt2,  z = (a - c) / sqrt2 + i sqrt2 b
// of x = (a, sqrt2 b, c), conjugation by R(k) keeps t and multiplies z by exp(2 i k), so
// ||x_f0 - T(k) x_f1||^2 = (t_f0 - t_f1)^2 + |z_f0 - exp(2 i k) z_f1|^2 exactly: the L^B
// system splits into a scalar face-Laplacian solve for t and an n x n complex
// connection-Laplacian solve for z.
MatXd tensor_entries(const TriMesh& mesh, const FreeFaces& ff, const std::vector<int>& faces,
                     const MatXd& W, PreorderedCholesky<double>& scalar_solver,
                     PreorderedCholesky<Complex>& connection_solver, const char* fn) {
  const int nf = mesh.num_faces();
  const double r2 = std::sqrt(2.0);
  // Faces of unconstrained components get W = I.
  MatXd result(nf, 3);
  result.col(0).setOnes();
  result.col(1).setZero();
  result.col(2).setOnes();
  for (size_t i = 0; i < faces.size(); ++i)
    result.row(faces[i]) = W.row(static_cast<Eigen::Index>(i));
  if (ff.count == 0) return result;

  VecXd T(nf);
  VecXc Z(nf);
  for (int f = 0; f < nf; ++f) {
    const double a = result(f, 0), b = result(f, 1), c = result(f, 2);
    T(f) = (a + c) / r2;
    Z(f) = Complex((a - c) / r2, r2 * b);
  }
  SpMat A;
  VecXd bt;
  assemble(
      mesh, ff, T, [](double) { return 1.0; }, A, bt);
  const VecXd t = scalar_solver.solve(A, bt, std::string(fn) + " system");
  SpMatC Az;
  VecXc bz;
  assemble(
      mesh, ff, Z, [](double k) { return std::polar(1.0, 2.0 * k); }, Az, bz);
  const VecXc z = connection_solver.solve(Az, bz, std::string(fn) + " system");
  for (int f = 0; f < nf; ++f) {
    const int i = ff.index[f];
    if (i < 0) continue;
    result.row(f) << (t(i) + z(i).real()) / r2, z(i).imag() / r2, (t(i) - z(i).real()) / r2;
  }
  return result;
}

}  // namespace

VecXd smooth_cross_field(const TriMesh& mesh, const std::vector<int>& faces,
                         const std::vector<double>& theta, const InterpolationOptions& options) {
  const char* fn = "smooth_cross_field";
  const std::vector<int> slot = check_cross_input(fn, mesh, faces, theta);
  const FreeFaces ff = free_faces(mesh, slot, faces, options);
  PreorderedCholesky<Complex> solver;
  return cross_angles(mesh, ff, slot, faces, theta, solver, fn);
}

MatXd harmonic_tensor_field(const TriMesh& mesh, const std::vector<int>& faces, const MatXd& W,
                            const InterpolationOptions& options) {
  const char* fn = "harmonic_tensor_field";
  const std::vector<int> slot = check_tensor_input(fn, mesh, faces, W);
  const FreeFaces ff = free_faces(mesh, slot, faces, options);
  PreorderedCholesky<double> scalar_solver;
  PreorderedCholesky<Complex> connection_solver;
  return tensor_entries(mesh, ff, faces, W, scalar_solver, connection_solver, fn);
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
  const std::vector<int> slot = constraint_slots(fn, mesh, constraints.faces, "constraints.faces");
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
  check_cross_input("smooth_cross_field", mesh, constraints.faces, theta);
  check_tensor_input("harmonic_tensor_field", mesh, constraints.faces, W);

  // Both parts live on the same free faces: one ordering and, for the two complex
  // connection Laplacians (rotations exp(4 i k) and exp(2 i k)), one symbolic analysis.
  const FreeFaces ff = free_faces(mesh, slot, constraints.faces, options);
  PreorderedCholesky<double> scalar_solver;
  PreorderedCholesky<Complex> connection_solver;
  FrameField field;
  field.theta = cross_angles(mesh, ff, slot, constraints.faces, theta, connection_solver,
                             "smooth_cross_field");
  field.W = tensor_entries(mesh, ff, constraints.faces, W, scalar_solver, connection_solver,
                           "harmonic_tensor_field");
  return field;
}

}  // namespace framefield
