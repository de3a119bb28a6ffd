#include "framefield/field/frame_field_interpolation.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <future>
#include <string>
#include <utility>
#include <vector>

#include "framefield/core/error.h"
#include "framefield/core/frame.h"
#include "framefield/core/sparse_solver.h"
#include "framefield/core/topology.h"
#include "framefield/field/detail/face_systems.h"
#include "framefield/field/detail/interpolation_values.h"

namespace framefield {
namespace {

using Complex = std::complex<double>;
using SpMatC = Eigen::SparseMatrix<Complex>;
using VecXc = Eigen::VectorXcd;

using detail::assemble;
using detail::constraint_slots;
using detail::PreorderedCholesky;

// The unknowns of a constrained problem: the unconstrained faces of the components that
// hold a constraint (detail::FreeFaces), plus the components for the unconstrained ones.
struct FreeFaces : detail::FreeFaces {
  std::vector<int> comp;               // #F component label
  int num_comps = 0;                   // number of components
  std::vector<char> constrained_comp;  // per component: 1 if it holds a constraint
};

FreeFaces free_faces(const TriMesh& mesh, const std::vector<int>& slot,
                     const std::vector<int>& faces, const InterpolationOptions& options) {
  options.validate();
  const int nf = mesh.num_faces();
  FreeFaces ff;
  FaceComponents components = face_components(mesh);
  ff.comp = std::move(components.label);
  ff.num_comps = components.count();
  ff.constrained_comp.assign(ff.num_comps, 0);
  for (int f : faces) ff.constrained_comp[ff.comp[f]] = 1;
  std::vector<char> free(nf, 0);
  for (int f = 0; f < nf; ++f) free[f] = slot[f] < 0 && ff.constrained_comp[ff.comp[f]];
  static_cast<detail::FreeFaces&>(ff) =
      detail::order_free_faces(mesh, free, face_edge_weights(mesh, options.weights));
  return ff;
}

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

// Faces of components without a constraint get the smoothest field, i.e. the eigenvector
// of the smallest eigenvalue of the (PSD) energy matrix, by inverse iteration with a tiny
// shift; written into U (#F), the other faces untouched.
void smoothest_unconstrained(const TriMesh& mesh, const FreeFaces& ff, VecXc& U, const char* fn) {
  const int nf = mesh.num_faces();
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

  smoothest_unconstrained(mesh, ff, U, fn);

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

// Decomposes constraint i (Lemma 3.1) with interpolate_frame_field's message on failure.
CrossTensor decompose_checked(const char* fn, const FrameConstraints& constraints, size_t i) {
  try {
    return decompose_frame(constraints.frames[i]);
  } catch (const InvalidInput& e) {
    throw InvalidInput(std::string(fn) + ": constraint " + std::to_string(i) + " (face " +
                       std::to_string(constraints.faces[i]) + "): " + e.what());
  }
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
  detail::check_constraint_faces(fn, mesh, constraints);
  for (size_t i = 0; i < nc; ++i) decompose_checked(fn, constraints, i);
  return FrameFieldInterpolator(mesh, constraints.faces, options).interpolate(constraints.frames);
}

// The right-hand sides of the systems on the free faces depend on the constraint values
// through the edges between a free and a constrained face only: b(i) += w r x_fixed, with
// r = exp(i n k) (or its conjugate, by the side the free face is on).
struct Coupling {
  int free;       // unknown id
  int slot;       // constraint index of the fixed face
  double weight;  // w_e
  double angle;   // transport k_e as seen from the free face (sign folded in)
};

struct FrameFieldInterpolator::Impl {
  std::vector<int> faces;
  FreeFaces ff;
  std::vector<Coupling> couplings;
  PreorderedCholesky<Complex> cross;       // rotation exp(4 i k)
  PreorderedCholesky<Complex> connection;  // rotation exp(2 i k), tensor anisotropy
  PreorderedCholesky<double> scalar;       // tensor trace
  VecXc smoothest;                         // #F u on the faces of unconstrained components
  int num_faces = 0;

  template <class Scalar, class R>
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> rhs(const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& x,
                                               R r) const {
    Eigen::Matrix<Scalar, Eigen::Dynamic, 1> b =
        Eigen::Matrix<Scalar, Eigen::Dynamic, 1>::Zero(ff.count);
    for (const Coupling& c : couplings) b(c.free) += c.weight * r(c.angle) * x(c.slot);
    return b;
  }
};

FrameFieldInterpolator::FrameFieldInterpolator(const TriMesh& mesh, const std::vector<int>& faces,
                                               const InterpolationOptions& options)
    : impl_(std::make_unique<Impl>()) {
  const char* fn = "FrameFieldInterpolator";
  if (faces.empty()) throw InvalidInput(std::string(fn) + ": no constrained face");
  const std::vector<int> slot = constraint_slots(fn, mesh, faces, "faces");
  Impl& m = *impl_;
  m.faces = faces;
  m.num_faces = mesh.num_faces();
  m.ff = free_faces(mesh, slot, faces, options);
  for (int e = 0; e < mesh.num_edges(); ++e) {
    if (!detail::couples(mesh, m.ff.w, e)) continue;
    const int f0 = mesh.EF(e, 0), f1 = mesh.EF(e, 1);
    const int i0 = m.ff.index[f0], i1 = m.ff.index[f1];
    // As in detail::assemble: b(i0) += w r(k) x_f1, b(i1) += w conj(r(k)) x_f0 = w r(-k) x_f0.
    if (i0 >= 0 && i1 < 0 && slot[f1] >= 0)
      m.couplings.push_back({i0, slot[f1], m.ff.w(e), mesh.transport(e)});
    if (i1 >= 0 && i0 < 0 && slot[f0] >= 0)
      m.couplings.push_back({i1, slot[f0], m.ff.w(e), -mesh.transport(e)});
  }
  if (m.ff.count > 0) {
    // The three systems share the ordering and nothing else: the tensor's two are
    // assembled and factored on a second thread while this one does the cross field's
    // (the largest share of an interpolator's set-up; a live drag builds one per step).
    std::future<void> tensor = std::async(std::launch::async, [&] {
      const VecXc zc = VecXc::Zero(m.num_faces);
      const VecXd zr = VecXd::Zero(m.num_faces);
      SpMatC A;
      VecXc b;
      assemble(
          mesh, m.ff, zc, [](double k) { return std::polar(1.0, 2.0 * k); }, A, b);
      m.connection.factor(A, "harmonic_tensor_field system");
      SpMat As;
      VecXd bs;
      assemble(
          mesh, m.ff, zr, [](double) { return 1.0; }, As, bs);
      m.scalar.factor(As, "harmonic_tensor_field system");
    });
    const VecXc zc = VecXc::Zero(m.num_faces);
    SpMatC A;
    VecXc b;
    assemble(
        mesh, m.ff, zc, [](double k) { return std::polar(1.0, 4.0 * k); }, A, b);
    try {
      m.cross.factor(A, "smooth_cross_field system");
    } catch (...) {
      tensor.wait();
      throw;
    }
    tensor.get();
  }
  m.smoothest = VecXc::Zero(m.num_faces);
  smoothest_unconstrained(mesh, m.ff, m.smoothest, "smooth_cross_field");
}

FrameFieldInterpolator::~FrameFieldInterpolator() = default;
FrameFieldInterpolator::FrameFieldInterpolator(FrameFieldInterpolator&&) noexcept = default;
FrameFieldInterpolator& FrameFieldInterpolator::operator=(FrameFieldInterpolator&&) noexcept =
    default;

const std::vector<int>& FrameFieldInterpolator::faces() const { return impl_->faces; }

FrameField FrameFieldInterpolator::interpolate(const std::vector<Mat2>& frames) const {
  const char* fn = "FrameFieldInterpolator::interpolate";
  const Impl& m = *impl_;
  const size_t nc = m.faces.size();
  if (frames.size() != nc)
    throw InvalidInput(std::string(fn) + ": " + std::to_string(frames.size()) +
                       " frames for " + std::to_string(nc) + " constrained faces");
  const int nf = m.num_faces;
  FrameField field;
  const detail::ConstraintValues v = detail::constraint_values(fn, m.faces, frames, nf, field);
  for (int f = 0; f < nf; ++f)
    if (m.ff.index[f] < 0 && !m.ff.constrained_comp[m.ff.comp[f]])
      field.theta(f) = wrap_positive(0.25 * std::arg(m.smoothest(f)), 0.5 * kPi);
  if (m.ff.count == 0) return field;
  const VecXc x = m.cross.solve(m.rhs(v.u, [](double k) { return std::polar(1.0, 4.0 * k); }));
  const VecXd tt = m.scalar.solve(m.rhs(v.t, [](double) { return 1.0; }));
  const VecXc zz =
      m.connection.solve(m.rhs(v.z, [](double k) { return std::polar(1.0, 2.0 * k); }));
  detail::store_solution(m.ff.index, x, tt, zz, field);
  return field;
}

namespace detail {

std::vector<int> check_constraint_faces(const char* fn, const TriMesh& mesh,
                                        const FrameConstraints& constraints) {
  const size_t nc = constraints.faces.size();
  if (constraints.frames.size() != nc)
    throw InvalidInput(std::string(fn) + ": constraints.faces has " + std::to_string(nc) +
                       " entries but constraints.frames has " +
                       std::to_string(constraints.frames.size()));
  if (nc == 0) throw InvalidInput(std::string(fn) + ": no constraint");
  return constraint_slots(fn, mesh, constraints.faces, "constraints.faces");
}

ConstraintValues constraint_values(const char* fn, const std::vector<int>& faces,
                                   const std::vector<Mat2>& frames, int num_faces,
                                   FrameField& field) {
  const size_t nc = faces.size();
  const double r2 = std::sqrt(2.0);
  ConstraintValues v;
  v.u.resize(nc);
  v.z.resize(nc);
  v.t.resize(nc);
  field.theta.resize(num_faces);
  field.W.resize(num_faces, 3);
  field.W.col(0).setOnes();  // faces of unconstrained components: W = I
  field.W.col(1).setZero();
  field.W.col(2).setOnes();
  for (size_t i = 0; i < nc; ++i) {
    CrossTensor ct;
    try {
      ct = decompose_frame(frames[i]);
    } catch (const InvalidInput& e) {
      throw InvalidInput(std::string(fn) + ": frame " + std::to_string(i) + " (face " +
                         std::to_string(faces[i]) + "): " + e.what());
    }
    const int f = faces[i];
    const double a = ct.W(0, 0), b = ct.W(0, 1), c = ct.W(1, 1);
    field.theta(f) = wrap_positive(ct.theta, 0.5 * kPi);
    field.W.row(f) << a, b, c;
    v.u(i) = std::polar(1.0, 4.0 * ct.theta);
    v.t(i) = (a + c) / r2;
    v.z(i) = Complex((a - c) / r2, r2 * b);
  }
  return v;
}

void store_solution(const std::vector<int>& index, const Eigen::VectorXcd& x, const VecXd& t,
                    const Eigen::VectorXcd& z, FrameField& field) {
  const double r2 = std::sqrt(2.0);
  for (size_t f = 0; f < index.size(); ++f) {
    const int i = index[f];
    if (i < 0) continue;
    const Eigen::Index r = static_cast<Eigen::Index>(f);
    field.theta(r) = wrap_positive(0.25 * std::arg(x(i)), 0.5 * kPi);
    field.W.row(r) << (t(i) + z(i).real()) / r2, z(i).imag() / r2, (t(i) - z(i).real()) / r2;
  }
}

}  // namespace detail

}  // namespace framefield
