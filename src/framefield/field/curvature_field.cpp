#include "framefield/field/curvature_field.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include "framefield/core/error.h"
#include "framefield/core/frame.h"
#include "framefield/core/laplacian.h"
#include "framefield/field/detail/face_systems.h"

namespace framefield {
namespace {

using Complex = std::complex<double>;
using VecXc = Eigen::VectorXcd;
const double kSqrt2 = std::sqrt(2.0);

// Per-face shape operator in tensor coordinates (a, sqrt2 b, c), averaged `smoothing`
// times with the edge neighbours (transported).
MatXd shape_operator_coords(const TriMesh& mesh, int smoothing) {
  const int nf = mesh.num_faces(), nv = mesh.num_vertices();
  MatXd VN = MatXd::Zero(nv, 3);
  for (int f = 0; f < nf; ++f)
    for (int i = 0; i < 3; ++i) VN.row(mesh.F(f, i)) += mesh.area(f) * mesh.N.row(f);
  for (int v = 0; v < nv; ++v) {
    const double n = VN.row(v).norm();
    if (n > 0) VN.row(v) /= n;
  }
  MatXd X(nf, 3);
  for (int f = 0; f < nf; ++f) {
    Mat3 AtA = Mat3::Zero();
    Vec3 Atb = Vec3::Zero();
    for (int i = 0; i < 3; ++i) {
      const int a = mesh.F(f, i), b = mesh.F(f, (i + 1) % 3);
      const Vec2 e = mesh.to_local(f, (mesh.V.row(b) - mesh.V.row(a)).transpose());
      const Vec2 dn = mesh.to_local(f, (VN.row(b) - VN.row(a)).transpose());
      const Vec3 r0(e(0), e(1), 0.0), r1(0.0, e(0), e(1));  // rows for (a, b, c)
      AtA += r0 * r0.transpose() + r1 * r1.transpose();
      Atb += r0 * dn(0) + r1 * dn(1);
    }
    const Vec3 abc = AtA.ldlt().solve(Atb);
    X.row(f) << abc(0), kSqrt2 * abc(1), abc(2);
  }
  for (int it = 0; it < smoothing; ++it) {
    MatXd Y = X.array().colwise() * mesh.area.array();
    VecXd wsum = mesh.area;
    for (int e = 0; e < mesh.num_edges(); ++e) {
      const int f0 = mesh.EF(e, 0), f1 = mesh.EF(e, 1);
      if (f1 < 0) continue;
      // angle in f0 = angle in f1 + k: a tensor of f1 reads T(k) x in f0.
      const Mat3 T = tensor_transport(mesh.transport(e));
      Y.row(f0) += mesh.area(f1) * (T * X.row(f1).transpose()).transpose();
      Y.row(f1) += mesh.area(f0) * (T.transpose() * X.row(f0).transpose()).transpose();
      wsum(f0) += mesh.area(f1);
      wsum(f1) += mesh.area(f0);
    }
    X = Y.array().colwise() / wsum.array();
  }
  return X;
}

// One implicit heat step of time radius^2 for symmetric tensors in coordinates
// x = (a, sqrt2 b, c). In t = (a + c) / sqrt2 and z = (a - c) / sqrt2 + i sqrt2 b,
// transport keeps t and turns z by exp(2 i k) (see frame_field_interpolation.cpp), so the
// step is a scalar and a complex connection solve on all faces.
class TensorDiffusion {
 public:
  TensorDiffusion(const TriMesh& mesh, double radius) : mesh_(mesh) {
    const int nf = mesh.num_faces();
    ff_ = detail::order_free_faces(mesh, std::vector<char>(nf, 1),
                                   face_edge_weights(mesh, FaceWeights::geometric));
    mass_ = mesh.area / (radius * radius);
    const VecXd zero = VecXd::Zero(nf);
    const VecXc zeroc = VecXc::Zero(nf);
    SpMat A;
    VecXd b;
    detail::assemble(mesh, ff_, zero, [](double) { return 1.0; }, A, b, &mass_, &zero);
    scalar_.factor(A, "curvature smoothing");
    Eigen::SparseMatrix<Complex> Ac;
    VecXc bc;
    detail::assemble(
        mesh, ff_, zeroc, [](double k) { return std::polar(1.0, 2.0 * k); }, Ac, bc, &mass_,
        &zeroc);
    connection_.factor(Ac, "curvature smoothing");
  }

  // #F x 3 coordinates (a, sqrt2 b, c) in, smoothed out.
  MatXd apply(const MatXd& X) const {
    const int nf = mesh_.num_faces();
    VecXd T(nf);
    VecXc Z(nf);
    for (int f = 0; f < nf; ++f) {
      T(f) = (X(f, 0) + X(f, 2)) / kSqrt2;
      Z(f) = Complex((X(f, 0) - X(f, 2)) / kSqrt2, X(f, 1));
    }
    VecXd bt = VecXd::Zero(ff_.count);
    VecXc bz = VecXc::Zero(ff_.count);
    for (int f = 0; f < nf; ++f) {
      bt(ff_.index[f]) = mass_(f) * T(f);
      bz(ff_.index[f]) = mass_(f) * Z(f);
    }
    const VecXd t = scalar_.solve(bt);
    const VecXc z = connection_.solve(bz);
    MatXd Y(nf, 3);
    for (int f = 0; f < nf; ++f) {
      const int i = ff_.index[f];
      Y.row(f) << (t(i) + z(i).real()) / kSqrt2, z(i).imag(), (t(i) - z(i).real()) / kSqrt2;
    }
    return Y;
  }

 private:
  const TriMesh& mesh_;
  detail::FreeFaces ff_;
  VecXd mass_;
  detail::PreorderedCholesky<double> scalar_;
  detail::PreorderedCholesky<Complex> connection_;
};

FaceCurvature principal_curvatures(const MatXd& X) {
  const int nf = static_cast<int>(X.rows());
  FaceCurvature out;
  out.d1.resize(nf, 2);
  out.k1.resize(nf);
  out.k2.resize(nf);
  for (int f = 0; f < nf; ++f) {
    const Mat2 S = coords_to_tensor(X.row(f).transpose());
    Eigen::SelfAdjointEigenSolver<Mat2> es(S);
    const Vec2 lambda = es.eigenvalues();
    const int i = std::abs(lambda(1)) >= std::abs(lambda(0)) ? 1 : 0;
    out.d1.row(f) = es.eigenvectors().col(i).normalized().transpose();
    out.k1(f) = lambda(i);
    out.k2(f) = lambda(1 - i);
  }
  return out;
}

// Angle (face basis) of the boundary edge a face is aligned to, or NaN for a face
// without a boundary edge. Of two boundary edges the longer one wins.
double boundary_angle(const TriMesh& mesh, int f) {
  double best = -1.0, angle = std::nan("");
  for (int i = 0; i < 3; ++i) {
    if (mesh.TT(f, i) >= 0) continue;
    const Vec3 e = (mesh.V.row(mesh.F(f, (i + 1) % 3)) - mesh.V.row(mesh.F(f, i))).transpose();
    if (e.norm() > best) {
      best = e.norm();
      const Vec2 d = mesh.to_local(f, e);
      angle = std::atan2(d(1), d(0));
    }
  }
  return angle;
}

}  // namespace

FaceCurvature face_curvature(const TriMesh& mesh, int smoothing) {
  if (smoothing < 0) throw InvalidInput("face_curvature: smoothing must be >= 0");
  return principal_curvatures(shape_operator_coords(mesh, smoothing));
}

FaceCurvature face_curvature_at_scale(const TriMesh& mesh, double radius, int smoothing) {
  if (smoothing < 0) throw InvalidInput("face_curvature_at_scale: smoothing must be >= 0");
  if (!(radius > 0.0) || !std::isfinite(radius))
    throw InvalidInput("face_curvature_at_scale: radius must be finite and > 0");
  const TensorDiffusion diffusion(mesh, radius);
  return principal_curvatures(diffusion.apply(shape_operator_coords(mesh, smoothing)));
}

CurvatureField curvature_frame_field(const TriMesh& mesh,
                                     const CurvatureConstraintOptions& options) {
  const char* fn = "curvature_frame_field";
  options.validate();
  const int nf = mesh.num_faces();
  const double diag = mesh.bbox_diagonal();

  // 1. Curvature at scale.
  const TensorDiffusion diffusion(mesh, options.curvature_radius * diag);
  const MatXd S = diffusion.apply(shape_operator_coords(mesh, options.smoothing));
  CurvatureField out;
  out.curvature = principal_curvatures(S);

  // 2. Soft alignment of the cross. z = |z| exp(2 i phi) with phi the direction of the
  // larger eigenvalue; |z| sqrt2 = k_max - k_min, the anisotropy of the shape operator.
  std::vector<char> free(nf, 1);
  VecXd theta_boundary = VecXd::Constant(nf, std::nan(""));
  for (int f = 0; f < nf; ++f) {
    theta_boundary(f) = boundary_angle(mesh, f);
    if (std::isfinite(theta_boundary(f))) free[f] = 0;
  }
  out.confidence.resize(nf);
  VecXc target(nf), fixed = VecXc::Zero(nf);
  VecXd weight(nf);
  const double a0 = options.confident_anisotropy;
  const double data = 1.0 / std::pow(options.alignment_length * diag, 2);
  for (int f = 0; f < nf; ++f) {
    const Complex z((S(f, 0) - S(f, 2)) / kSqrt2, S(f, 1));
    const double a = kSqrt2 * std::abs(z) * diag;
    out.confidence(f) = free[f] ? a * a / (a * a + a0 * a0) : 1.0;
    target(f) = std::abs(z) > 0.0 ? (z * z) / std::norm(z) : Complex(1.0, 0.0);
    // A floor keeps the system definite on a closed component without any anisotropy.
    weight(f) = data * mesh.area(f) * std::max(out.confidence(f), 1e-9);
    if (!free[f]) fixed(f) = std::polar(1.0, 4.0 * theta_boundary(f));
  }
  const detail::FreeFaces cross_faces =
      detail::order_free_faces(mesh, free, face_edge_weights(mesh, FaceWeights::geometric));
  VecXc U = fixed;
  if (cross_faces.count > 0) {
    Eigen::SparseMatrix<Complex> A;
    VecXc b;
    detail::assemble(
        mesh, cross_faces, fixed, [](double k) { return std::polar(1.0, 4.0 * k); }, A, b,
        &weight, &target);
    detail::PreorderedCholesky<Complex> solver;
    const VecXc x = solver.solve(A, b, std::string(fn) + " cross system");
    for (int f = 0; f < nf; ++f)
      if (cross_faces.index[f] >= 0) U(f) = x(cross_faces.index[f]);
  }
  out.field.theta.resize(nf);
  for (int f = 0; f < nf; ++f)
    out.field.theta(f) = wrap_positive(
        free[f] ? 0.25 * std::arg(U(f)) : theta_boundary(f), 0.5 * kPi);

  // 3. Lengths along the cross axes from the normal curvatures, clamped, then smoothed.
  const double lo = options.min_length * diag, hi = options.max_length * diag;
  auto length = [&](double kappa) {
    const double a = std::abs(kappa);
    return a > 0.0 ? std::clamp(1.0 / a, lo, hi) : hi;
  };
  MatXd X(nf, 3);
  for (int f = 0; f < nf; ++f) {
    const Mat2 Sf = coords_to_tensor(S.row(f).transpose());
    const Mat2 R = rotation(out.field.theta(f));
    const Vec2 a1 = R.col(0), a2 = R.col(1);
    const Mat2 W = length(a1.dot(Sf * a1)) * a1 * a1.transpose() +
                   length(a2.dot(Sf * a2)) * a2 * a2.transpose();
    X.row(f) = tensor_to_coords(W).transpose();
  }
  X = diffusion.apply(X);
  out.field.W.resize(nf, 3);
  for (int f = 0; f < nf; ++f) {
    Mat2 W = coords_to_tensor(X.row(f).transpose());
    // The step keeps SPD (and the eigenvalues within [lo, hi]) up to rounding.
    Eigen::SelfAdjointEigenSolver<Mat2> es(W);
    const Vec2 l = es.eigenvalues().cwiseMax(lo).cwiseMin(hi);
    W = es.eigenvectors() * l.asDiagonal() * es.eigenvectors().transpose();
    out.field.W.row(f) << W(0, 0), 0.5 * (W(0, 1) + W(1, 0)), W(1, 1);
  }

  // 4. Where the field is trusted.
  std::vector<int> confident;
  for (int f = 0; f < nf; ++f) {
    const double a1 = std::abs(out.curvature.k1(f)), a2 = std::abs(out.curvature.k2(f));
    if (free[f] && a1 > 0.0 && a1 * diag >= options.min_curvature &&
        (a1 - a2) / a1 >= options.anisotropy)
      confident.push_back(f);
  }
  if (!confident.empty()) {
    for (int f = 0; f < nf; ++f) {
      if (free[f] && (confident.empty() || !std::binary_search(confident.begin(),
                                                               confident.end(), f)))
        continue;
      Mat2 frame = out.field.frame(f);
      if (frame.col(0).norm() > frame.col(1).norm()) {
        // Same cross and tensor (Lemma 3.1): (v, w) -> (w, -v) keeps det > 0.
        const Vec2 v = frame.col(0);
        frame.col(0) = frame.col(1);
        frame.col(1) = -v;
      }
      out.constraints.faces.push_back(f);
      out.constraints.frames.push_back(frame);
    }
  }
  return out;
}

FrameConstraints curvature_constraints(const TriMesh& mesh,
                                       const CurvatureConstraintOptions& options) {
  return curvature_frame_field(mesh, options).constraints;
}

}  // namespace framefield
