#include "framefield/deform/frame_deformer.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <utility>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <Eigen/SparseCholesky>

#include "framefield/core/error.h"
#include "framefield/core/frame.h"
#include "framefield/core/laplacian.h"
#include "framefield/core/sparse_solver.h"
#include "framefield/core/topology.h"
#include "framefield/deform/anderson.h"
#include "framefield/deform/barrier.h"
#include "framefield/deform/injectivity.h"
#include "framefield/deform/lbfgs.h"

namespace framefield {
namespace {

using Mat32 = Eigen::Matrix<double, 3, 2>;

std::string str(long long i) {
  return std::to_string(i);
}

/// Vertex i of a #V x 3 or #V x 2 (z = 0) position array.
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

/// Gradient operator of face f: J = sum_i p_i G.row(i), rows indexed by corner.
Mat32 gradient_operator(const TriMesh& mesh, int f) {
  const Mat2 Einv = mesh.local_edges(f).inverse();
  Mat32 G;
  G.row(0) = -(Einv.row(0) + Einv.row(1));
  G.row(1) = Einv.row(0);
  G.row(2) = Einv.row(1);
  return G;
}

/// The rotation R in SO(2) that maximises tr(R^T M) (any M, det < 0 included).
Mat2 best_rotation(const Mat2& M) {
  const double c = M(0, 0) + M(1, 1), s = M(1, 0) - M(0, 1);
  const double r = std::hypot(c, s);
  if (!(r > 0.0)) return Mat2::Identity();
  Mat2 R;
  R << c / r, -s / r, s / r, c / r;
  return R;
}

/// The 3 x 2 matrix Q with orthonormal columns that maximises tr(Q^T M).
Mat32 polar_factor(const Mat32& M) {
  const Mat2 S = M.transpose() * M;
  const double tr = S.trace(), det = S.determinant();
  if (tr > 0.0 && det > 1e-12 * tr * tr) {
    // S^(-1/2) = t (S + sqrt(det) I)^-1, t = sqrt(tr + 2 sqrt(det)).
    const double sd = std::sqrt(det);
    const double t = std::sqrt(tr + 2.0 * sd);
    const double a = S(0, 0) + sd, b = S(0, 1), d = S(1, 1) + sd;
    const double k = t / (a * d - b * b);
    Mat2 inv;
    inv << k * d, -k * b, -k * b, k * a;
    return M * inv;
  }
  Eigen::JacobiSVD<Mat32> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.matrixU().leftCols<2>() * svd.matrixV().transpose();
}

bool has_flip_2d(const MatXd& P, const MatXi& F, int* first = nullptr) {
  for (int f = 0; f < F.rows(); ++f)
    if (!(signed_area2(P, F, f) > 0.0)) {
      if (first) *first = f;
      return true;
    }
  return false;
}

/// Best rigid motion (area weights m, no scaling) of P onto P0, applied to P.
void place_rigidly(MatXd& P, const MatXd& P0, const VecXd& m, bool planar) {
  const double total = m.sum();
  if (!(total > 0.0)) return;
  const Vec3 c = (P.transpose() * m) / total, c0 = (P0.transpose() * m) / total;
  Mat3 H = Mat3::Zero();  // sum m (p0 - c0)(p - c)^T
  for (int v = 0; v < P.rows(); ++v) {
    if (m(v) == 0.0) continue;
    H += m(v) * (P0.row(v).transpose() - c0) * (P.row(v).transpose() - c).transpose();
  }
  Mat3 R = Mat3::Identity();
  if (planar) {
    R.topLeftCorner<2, 2>() = best_rotation(H.topLeftCorner<2, 2>());
  } else {
    Eigen::JacobiSVD<Mat3> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Mat3 D = Mat3::Identity();
    D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
    R = svd.matrixU() * D * svd.matrixV().transpose();
  }
  for (int v = 0; v < P.rows(); ++v) P.row(v) = (R * (P.row(v).transpose() - c) + c0).transpose();
  if (planar) P.col(2).setZero();
}

}  // namespace

const char* to_string(DeformStatus status) {
  switch (status) {
    case DeformStatus::converged:
      return "converged";
    case DeformStatus::iteration_cap:
      return "iteration_cap";
    case DeformStatus::stalled:
      return "stalled";
    case DeformStatus::stopped:
      return "stopped";
  }
  return "unknown";
}

bool is_planar(const TriMesh& mesh) {
  if (mesh.num_vertices() == 0 || mesh.N.rows() != mesh.num_faces()) return false;
  const double tol = 1e-12 * std::max(1.0, mesh.bbox_diagonal());
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (std::abs(mesh.V(v, 2)) > tol) return false;
  for (int f = 0; f < mesh.num_faces(); ++f)
    if (!(mesh.N(f, 2) > 0.5)) return false;
  return true;
}

// ---------------------------------------------------------------------------

struct FrameDeformer::Impl {
  TriMesh mesh;
  FrameField field;
  DeformOptions opt;
  bool planar = false;
  int dim = 3;
  int nv = 0, nf = 0;
  double total_area = 0.0;

  std::vector<Mat32> G;    // per-face gradient operators
  std::vector<Mat32> wG;   // w_t G_t (right-hand side of the global step)
  std::vector<Mat2> Winv;  // per-face W^-1
  VecXd w;                 // c_t A_t / A

  MatXd P0;      // #V x 3 rest positions
  MatXd Pstart;  // #V x 3 start: rest with hard pins at their targets
  SpMat K;       // cotan stiffness
  VecXd Dinv;    // 1 / lumped area on interior vertices, 0 on the boundary
  VecXd mass;    // lumped areas (final placement)

  std::vector<int> free_id;  // #V: index among free vertices, -1 if fixed
  std::vector<int> free_vertices;
  int n_free = 0;
  /// Constant part of the right-hand side, one row per unknown of the factored system.
  /// direct: lambda L p0 + mu x_pin - A_fc x_c (#free rows); augmented: the data rows
  /// mu x_pin - D_fc x_c followed by the regulariser rows S K_I (p0 - x_c) (#free + #interior).
  MatXd rhs_const;
  GlobalSolver kind = GlobalSolver::direct;
  SpdSolver solver;                                 // direct
  Eigen::SimplicialLLT<SpMat, Eigen::Lower> llt;    // direct_simplicial
  Eigen::SimplicialLDLT<SpMat, Eigen::Lower> ldlt;  // augmented
  double mu = 0.0;                                  // soft pin weight
  std::vector<Pin> pins;
  std::vector<int> anchor_of;    // #V: the fixed anchor vertex of v's unpinned component, or -1
  std::atomic<bool> stop_requested{false};

  void set_targets(const FrameField& f) {
    check_field(mesh, f, "FrameDeformer");
    field = f;
    Winv.resize(nf);
    Wt.resize(nf);
    barrier_scale.resize(nf);
    Wt_max.resize(nf);
    for (int t = 0; t < nf; ++t) {
      const Mat2 W = field.tensor(t);
      Winv[t] = W.inverse();
      // The barrier measures a face against the smaller of its rest size and its
      // requested size in each direction: W with its eigenvalues raised to >= 1
      // (a frame that asks a face to grow does not move the barrier closer).
      const Eigen::SelfAdjointEigenSolver<Mat2> eig(W);
      Wt[t] = eig.eigenvectors() * eig.eigenvalues().cwiseMax(1.0).asDiagonal() *
              eig.eigenvectors().transpose();
      // ||Wt^-1||^2 / 2 is the scale of J per unit of M = J Wt (1 / k^2 for k I), so
      // the barrier weighs like the data term.
      barrier_scale[t] = 0.5 * Wt[t].inverse().squaredNorm();
      Wt_max[t] = eig.eigenvalues().cwiseMax(1.0).maxCoeff();
    }
  }

  SpMat soft_pin_matrix;   // #V x #V, mu on soft-pinned vertices (empty without)
  SpMat precond_const;     // #free x #free: regulariser and soft pins
  VecXd precond_weight;    // #F: face weights of the factored preconditioner
  SpdSolver precond;       // factored preconditioner_matrix(precond_weight)

  /// The rows and columns of the free vertices of a #V x #V matrix.
  SpMat restrict_to_free(const SpMat& A) const {
    std::vector<Triplet> ff;
    ff.reserve(A.nonZeros());
    for (int j = 0; j < A.outerSize(); ++j)
      for (SpMat::InnerIterator it(A, j); it; ++it) {
        const int fr = free_id[it.row()], fc = free_id[it.col()];
        if (fr >= 0 && fc >= 0) ff.emplace_back(fr, fc, it.value());
      }
    SpMat out(n_free, n_free);
    out.setFromTriplets(ff.begin(), ff.end());
    return out;
  }

  /// The global matrix on the free vertices with face t's data term scaled by
  /// omega(t): the Hessian of the quadratic model with the barrier's curvature.
  /// Every entry of the pattern is kept (explicit zeros included) so that the
  /// symbolic factorisation can be reused.
  SpMat preconditioner_matrix(const VecXd& omega) const {
    std::vector<Triplet> trip;
    trip.reserve(9 * nf + precond_const.nonZeros());
    for (int t = 0; t < nf; ++t) {
      const Mat3 C = omega(t) * (wG[t] * G[t].transpose());
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          const int r = free_id[mesh.F(t, i)], c = free_id[mesh.F(t, j)];
          if (r >= 0 && c >= 0) trip.emplace_back(r, c, C(i, j));
        }
    }
    for (int j = 0; j < precond_const.outerSize(); ++j)
      for (SpMat::InnerIterator it(precond_const, j); it; ++it)
        trip.emplace_back(it.row(), it.col(), it.value());
    SpMat A(n_free, n_free);
    A.setFromTriplets(trip.begin(), trip.end());
    return A;
  }

  /// Face weights for the preconditioner at P: 1 + the barrier's curvature along the
  /// face's most compressed direction relative to the data term's (2 w_t per unit of J).
  VecXd barrier_curvature_weights(const MatXd& P) const {
    VecXd omega = VecXd::Ones(nf);
    const double t0 = opt.barrier_threshold;
    for (int t = 0; t < nf; ++t) {
      const Mat2 M = orientation_frame(t).transpose() * jacobian(P, t) * Wt[t];
      const double s = signed_singular_values(M)(1);
      if (!(s < t0) || !(s > 0.0)) continue;
      const double phi2 = 2.0 * t0 / (s * s * s) * (3.0 * t0 / s - 2.0);
      const double wmax = Wt_max[t];
      omega(t) += 0.5 * opt.barrier_weight * barrier_scale[t] * wmax * wmax * phi2;
    }
    return omega;
  }

  std::vector<Mat2> Wt;               // per-face barrier tensor (see set_targets)
  std::vector<double> barrier_scale;  // per-face scale of the barrier (see set_targets)
  std::vector<double> Wt_max;         // largest eigenvalue of Wt
  MatXd frame_normal;                 // #F x 3: plane in which orientation is kept

  /// Jacobian of face t at positions P (3 x 2, from the rest face basis).
  Mat32 jacobian(const MatXd& P, int t) const {
    const int a = mesh.F(t, 0), b = mesh.F(t, 1), c = mesh.F(t, 2);
    Mat32 J;
    for (int k = 0; k < 3; ++k) {
      J(k, 0) = P(a, k) * G[t](0, 0) + P(b, k) * G[t](1, 0) + P(c, k) * G[t](2, 0);
      J(k, 1) = P(a, k) * G[t](0, 1) + P(b, k) * G[t](1, 1) + P(c, k) * G[t](2, 1);
    }
    return J;
  }

  /// Orthonormal 3 x 2 basis (t1, t2) of the plane normal to frame_normal.row(t),
  /// t1 x t2 = the normal. Planar meshes: the (x, y) plane.
  Mat32 orientation_frame(int t) const {
    Mat32 Fr = Mat32::Zero();
    if (planar) {
      Fr(0, 0) = Fr(1, 1) = 1.0;
      return Fr;
    }
    const Vec3 n = frame_normal.row(t).transpose();
    Vec3 t1 = mesh.B1.row(t).transpose();
    t1 -= t1.dot(n) * n;
    if (!(t1.norm() > 1e-8)) t1 = n.unitOrthogonal();
    t1.normalize();
    Fr.col(0) = t1;
    Fr.col(1) = n.cross(t1);
    return Fr;
  }

  /// Surfaces: the plane in which each face keeps its orientation during the next
  /// line search, the area-weighted mean normal of its edge neighbours at P (so a
  /// face cannot turn over against its neighbourhood); the face's own normal where
  /// that mean is undefined or already more than ~84 degrees away.
  void update_frame_normals(const MatXd& P) {
    if (planar) return;
    MatXd N(nf, 3);
    for (int t = 0; t < nf; ++t) {
      const Vec3 p0 = P.row(mesh.F(t, 0)).transpose();
      const Vec3 e1 = P.row(mesh.F(t, 1)).transpose() - p0;
      const Vec3 e2 = P.row(mesh.F(t, 2)).transpose() - p0;
      N.row(t) = e1.cross(e2).transpose();
    }
    frame_normal.resize(nf, 3);
    for (int t = 0; t < nf; ++t) {
      Vec3 own = N.row(t).transpose(), mean = Vec3::Zero();
      for (int i = 0; i < 3; ++i)
        if (mesh.TT(t, i) >= 0) mean += N.row(mesh.TT(t, i)).transpose();
      const double on = own.norm(), mn = mean.norm();
      Vec3 n = own;
      if (mn > 0.0 && on > 0.0 && own.dot(mean) > 0.1 * on * mn) n = mean;
      frame_normal.row(t) = (n.norm() > 0.0 ? n.normalized() : Vec3::UnitZ()).transpose();
    }
  }

  /// The fold-free objective at P: the energy of local_step plus the injectivity
  /// barrier of every face (barrier.h) in its orientation frame, weighted like the
  /// data term. +inf if a face is degenerate or inverted in its frame. If `grad` is
  /// given, it receives dE/dP (#V x dim) where the value is finite, and `data_grad`
  /// (if given) the part of it without the barrier.
  double objective(const MatXd& P, std::vector<Mat32>& T, MatXd* grad,
                   MatXd* data_grad = nullptr) const {
    const double E = local_step(P, T, nullptr);
    if (!std::isfinite(E)) return E;
    if (grad) {
      grad->setZero(nv, dim);
      for (int t = 0; t < nf; ++t) {
        // d/dJ of w ||J - T||^2 at the optimal rotation (T = Q W^-1).
        const Mat3 C = (2.0 * w(t) * (jacobian(P, t) - T[t])) * G[t].transpose();
        for (int i = 0; i < 3; ++i)
          for (int k = 0; k < dim; ++k) (*grad)(mesh.F(t, i), k) += C(k, i);
      }
      if (opt.lambda > 0.0) {
        const MatXd Z = Dinv.asDiagonal() * (K * (P - P0).leftCols(dim));
        *grad += 2.0 * opt.lambda * (K.transpose() * Z);
      }
      if (opt.soft_pins)
        for (const Pin& p : pins)
          grad->row(p.vertex) +=
              2.0 * mu * (P.row(p.vertex).leftCols(dim) - p.position.head(dim).transpose());
      if (data_grad) *data_grad = *grad;
    }
    return E + barrier_term(P, grad);
  }

  /// Surfaces: interior edges whose dihedral angle is below 90 degrees at rest, as
  /// (face, face) pairs, with the cosine below which their hinge barrier acts.
  std::vector<std::array<int, 2>> hinges;
  std::vector<double> hinge_threshold;

  void find_hinges() {
    hinges.clear();
    hinge_threshold.clear();
    if (planar) return;
    for (int f = 0; f < nf; ++f)
      for (int i = 0; i < 3; ++i) {
        const int g = mesh.TT(f, i);
        if (g <= f) continue;
        const double c = mesh.N.row(f).dot(mesh.N.row(g));
        if (!(c > 1e-3)) continue;
        hinges.push_back({f, g});
        hinge_threshold.push_back(std::min(0.25, 0.5 * c));
      }
  }

  /// The hinge barrier: for every hinge, phi(cos of the angle between the two
  /// deformed normals) with barrier.h's phi and the hinge's threshold, weighted like
  /// the data terms of its faces; +inf once an edge bends to 90 degrees or more.
  /// This keeps creases from folding over, which the per-face orientation alone
  /// cannot (a band of faces can turn over together).
  double hinge_term(const MatXd& P, MatXd* grad) const {
    if (hinges.empty()) return 0.0;
    std::vector<Vec3> n(nf);
    for (int t = 0; t < nf; ++t) {
      const Vec3 p0 = P.row(mesh.F(t, 0)).transpose();
      const Vec3 e1 = P.row(mesh.F(t, 1)).transpose() - p0;
      const Vec3 e2 = P.row(mesh.F(t, 2)).transpose() - p0;
      n[t] = e1.cross(e2);
    }
    double total = 0.0;
    for (size_t h = 0; h < hinges.size(); ++h) {
      const int f = hinges[h][0], g = hinges[h][1];
      const double lf = n[f].norm(), lg = n[g].norm();
      if (!(lf > 0.0) || !(lg > 0.0)) return std::numeric_limits<double>::infinity();
      const Vec3 uf = n[f] / lf, ug = n[g] / lg;
      const double c = uf.dot(ug), t0 = hinge_threshold[h];
      if (!(c > 0.0)) return std::numeric_limits<double>::infinity();
      if (c >= t0) continue;
      const double u = t0 / c - 1.0;
      const double weight = opt.barrier_weight * 0.5 * (w(f) + w(g));
      total += weight * u * u;
      if (!grad) continue;
      const double dc = weight * (-2.0 * u * t0 / (c * c));  // dE/dc
      // dc/dn_f = (u_g - c u_f) / |n_f|, and n = e1 x e2 of each face.
      const std::array<std::pair<int, Vec3>, 2> sides = {
          std::make_pair(f, Vec3(dc * (ug - c * uf) / lf)),
          std::make_pair(g, Vec3(dc * (uf - c * ug) / lg))};
      for (const auto& [t, a] : sides) {
        const Vec3 p0 = P.row(mesh.F(t, 0)).transpose();
        const Vec3 e1 = P.row(mesh.F(t, 1)).transpose() - p0;
        const Vec3 e2 = P.row(mesh.F(t, 2)).transpose() - p0;
        const Vec3 g1 = e2.cross(a), g2 = a.cross(e1);
        grad->row(mesh.F(t, 1)) += g1.transpose();
        grad->row(mesh.F(t, 2)) += g2.transpose();
        grad->row(mesh.F(t, 0)) -= (g1 + g2).transpose();
      }
    }
    return total;
  }

  /// The barrier part of objective(); adds its gradient to `grad` if given.
  double barrier_term(const MatXd& P, MatXd* grad) const {
    return face_barrier_term(P, grad) + hinge_term(P, grad);
  }

  double face_barrier_term(const MatXd& P, MatXd* grad) const {
    const double t0 = opt.barrier_threshold, beta = opt.barrier_weight;
    double barrier = 0.0;
    for (int t = 0; t < nf; ++t) {
      const Mat32 J = jacobian(P, t);
      const Mat32 Fr = orientation_frame(t);
      const Mat2 M = Fr.transpose() * J * Wt[t];
      Mat2 dM;
      const double b = injectivity_barrier(M, t0, grad ? &dM : nullptr);
      if (!std::isfinite(b)) return std::numeric_limits<double>::infinity();
      if (b == 0.0) continue;
      const double c = beta * w(t) * barrier_scale[t];
      barrier += c * b;
      if (!grad) continue;
      const Mat3 C = (c * Fr * dM * Wt[t]) * G[t].transpose();  // coordinate x corner
      for (int i = 0; i < 3; ++i)
        for (int k = 0; k < dim; ++k) (*grad)(mesh.F(t, i), k) += C(k, i);
    }
    return barrier;
  }

  /// Free coordinates of P, column-major (x of every free vertex, then y, ...).
  VecXd flatten(const MatXd& P) const;
  /// Pstart with the free coordinates replaced by x.
  MatXd unflatten(const VecXd& x) const;
  /// Runs the configured solver from P and fills the result.
  DeformResult run(MatXd P);
  /// The paper's local/global iteration with Anderson acceleration (may fold).
  void solve_local_global(MatXd& P, DeformResult& res);
  /// L-BFGS on the energy plus the injectivity barrier, preconditioned by the
  /// global matrix, with steps limited to before the first inversion.
  void solve_fold_free(MatXd& P, DeformResult& res);

  /// Local step at P: fills T_t = Q_t W_t^-1 and returns E(P, Q).
  double local_step(const MatXd& P, std::vector<Mat32>& T, std::mt19937* rng) const {
    std::uniform_real_distribution<double> uni(-opt.perturbation, opt.perturbation);
    double data = 0.0;
    for (int t = 0; t < nf; ++t) {
      const int a = mesh.F(t, 0), b = mesh.F(t, 1), c = mesh.F(t, 2);
      Mat32 J;
      for (int k = 0; k < 3; ++k) {
        J(k, 0) = P(a, k) * G[t](0, 0) + P(b, k) * G[t](1, 0) + P(c, k) * G[t](2, 0);
        J(k, 1) = P(a, k) * G[t](0, 1) + P(b, k) * G[t](1, 1) + P(c, k) * G[t](2, 1);
      }
      const Mat32 M = J * Winv[t];
      Mat32 Q;
      if (planar) {
        Q.topRows<2>() = best_rotation(M.topRows<2>());
        Q.row(2).setZero();
      } else {
        Q = polar_factor(M);
      }
      if (rng && opt.perturbation > 0.0) Q = Q * rotation(uni(*rng));
      T[t] = Q * Winv[t];
      data += w(t) * (J - T[t]).squaredNorm();
    }
    double reg = 0.0;
    if (opt.lambda > 0.0) {
      const MatXd Z = K * (P - P0).leftCols(dim);
      reg = opt.lambda * (Dinv.asDiagonal() * Z.cwiseAbs2()).sum();
    }
    double pin = 0.0;
    if (opt.soft_pins)
      for (const Pin& p : pins)
        pin +=
            mu * (P.row(p.vertex).leftCols(dim) - p.position.head(dim).transpose()).squaredNorm();
    return data + reg + pin;
  }

  /// Global step: the minimiser of E(., Q) for the targets T.
  MatXd global_step(const std::vector<Mat32>& T) const {
    MatXd b = rhs_const;
    for (int t = 0; t < nf; ++t) {
      const Mat3 C = wG[t] * T[t].transpose();  // corner x coordinate
      for (int i = 0; i < 3; ++i) {
        const int r = free_id[mesh.F(t, i)];
        if (r < 0) continue;
        for (int k = 0; k < dim; ++k) b(r, k) += C(i, k);
      }
    }
    MatXd X;
    switch (kind) {
      case GlobalSolver::direct:
        X = solver.solve(b);
        break;
      case GlobalSolver::direct_simplicial:
        X = llt.solve(b);
        break;
      case GlobalSolver::augmented:
        X = ldlt.solve(b);  // b holds the regulariser rows too
        break;
    }
    MatXd P = Pstart;
    for (int i = 0; i < n_free; ++i)
      for (int k = 0; k < dim; ++k) P(free_vertices[i], k) = X(i, k);
    return P;
  }
};

FrameDeformer::FrameDeformer(const TriMesh& mesh, const FrameField& field,
                             const std::vector<int>& weighted_faces, const std::vector<Pin>& pins,
                             const DeformOptions& options)
    : impl_(new Impl) {
  try {
    Impl& m = *impl_;
    const char* fn = "FrameDeformer";
    check_mesh(mesh, fn);
    const DeformOptions& o = options;
    o.validate();

    m.mesh = mesh;
    m.opt = options;
    m.nv = mesh.num_vertices();
    m.nf = mesh.num_faces();
    m.planar = is_planar(mesh);
    m.dim = m.planar ? 2 : 3;
    m.set_targets(field);

    std::vector<char> weighted(m.nf, 0);
    for (size_t i = 0; i < weighted_faces.size(); ++i) {
      const int f = weighted_faces[i];
      if (f < 0 || f >= m.nf)
        throw InvalidInput("FrameDeformer: weighted_faces[" + str(i) + "] = " + str(f) +
                           " is out of range [0, " + str(m.nf) + ")");
      weighted[f] = 1;
    }
    std::vector<int> pin_of(m.nv, -1);
    for (size_t i = 0; i < pins.size(); ++i) {
      const Pin& p = pins[i];
      if (p.vertex < 0 || p.vertex >= m.nv)
        throw InvalidInput("FrameDeformer: pins[" + str(i) + "].vertex = " + str(p.vertex) +
                           " is out of range [0, " + str(m.nv) + ")");
      if (!p.position.allFinite())
        throw InvalidInput("FrameDeformer: pins[" + str(i) + "].position is not finite");
      if (pin_of[p.vertex] >= 0)
        throw InvalidInput("FrameDeformer: pins[" + str(i) + "] repeats vertex " + str(p.vertex) +
                           " of pins[" + str(pin_of[p.vertex]) + "]");
      if (m.planar && p.position.z() != 0.0)
        throw InvalidInput("FrameDeformer: pins[" + str(i) +
                           "].position has z != 0 on a planar mesh");
      pin_of[p.vertex] = static_cast<int>(i);
    }
    m.pins = pins;

    m.total_area = mesh.total_area();
    m.P0 = mesh.V;
    m.kind = o.global_solver;
    m.w.resize(m.nf);
    m.G.resize(m.nf);
    m.wG.resize(m.nf);
    for (int t = 0; t < m.nf; ++t) {
      m.G[t] = gradient_operator(mesh, t);
      m.w(t) = (weighted[t] ? o.fidelity : 1.0) * mesh.area(t) / m.total_area;
      m.wG[t] = m.w(t) * m.G[t];
    }

    // Data-term matrix D (the same for every coordinate column).
    std::vector<Triplet> trip;
    trip.reserve(9 * m.nf);
    for (int t = 0; t < m.nf; ++t) {
      const Mat3 C = m.wG[t] * m.G[t].transpose();
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) trip.emplace_back(mesh.F(t, i), mesh.F(t, j), C(i, j));
    }
    SpMat A(m.nv, m.nv);
    A.setFromTriplets(trip.begin(), trip.end());

    // Regulariser: lambda K^T D K, D = diag(1 / interior lumped area).
    m.K = cotan_laplacian(mesh);
    m.mass = vertex_areas(mesh);
    // R(d) = (1 / n) sum_k d_k^T K_I^T M_I^-1 K_I d_k, n = number of vertices in faces:
    // the mean over vertices of M_v |Laplacian of d|_v^2 (dimensionless, see the header).
    int n_used = 0;
    for (int v = 0; v < m.nv; ++v)
      if (m.mass(v) > 0.0) ++n_used;
    m.Dinv = VecXd::Zero(m.nv);
    for (int v = 0; v < m.nv; ++v)
      if (!mesh.boundary_vertex(v) && m.mass(v) > 0.0) m.Dinv(v) = 1.0 / (n_used * m.mass(v));
    const bool regularise = o.lambda > 0.0;
    // K in row-major order: row v of K_I is one inner vector.
    const Eigen::SparseMatrix<double, Eigen::RowMajor> K_rows(m.K);

    // Soft pins; mu is relative to the mean diagonal entry of D + lambda L.
    std::vector<char> fixed(m.nv, 0);
    MatXd pin_rhs = MatXd::Zero(m.nv, m.dim);  // mu x_pin
    if (!pins.empty() && o.soft_pins) {
      VecXd reg_diag = VecXd::Zero(m.nv);  // diagonal of L = K_I^T Dinv K_I
      if (regularise)
        for (int u = 0; u < m.nv; ++u)
          if (m.Dinv(u) > 0.0)
            for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(K_rows, u); it;
                 ++it)
              reg_diag(it.col()) += m.Dinv(u) * it.value() * it.value();
      double diag = 0.0;
      int used = 0;
      for (int v = 0; v < m.nv; ++v)
        if (m.mass(v) > 0.0) {
          diag += A.coeff(v, v) + o.lambda * reg_diag(v);
          ++used;
        }
      m.mu = o.pin_weight * diag / std::max(1, used);
      std::vector<Triplet> pt;
      for (const Pin& p : pins) {
        pt.emplace_back(p.vertex, p.vertex, m.mu);
        pin_rhs.row(p.vertex) += m.mu * p.position.head(m.dim).transpose();
      }
      SpMat Pm(m.nv, m.nv);
      Pm.setFromTriplets(pt.begin(), pt.end());
      A += Pm;
      m.soft_pin_matrix = Pm;
    } else {
      for (const Pin& p : pins) fixed[p.vertex] = 1;
    }

    // Start shape; vertices of no face and one vertex per unpinned component are fixed.
    m.Pstart = m.P0;
    if (!o.soft_pins)
      for (const Pin& p : pins) m.Pstart.row(p.vertex) = p.position.transpose();
    const std::vector<int> comp = vertex_components(mesh);  // -1: a vertex of no face
    std::vector<char> anchored(m.nv, 0);
    for (const Pin& p : pins)
      if (comp[p.vertex] >= 0) anchored[comp[p.vertex]] = 1;
    std::vector<int> anchor_vertex(m.nv, -1);  // per component
    for (int v = 0; v < m.nv; ++v) {
      if (comp[v] < 0) {
        fixed[v] = 1;
        continue;
      }
      const int r = comp[v];
      if (!anchored[r]) {
        anchored[r] = 1;
        fixed[v] = 1;
        anchor_vertex[r] = v;
      }
    }
    m.anchor_of.assign(m.nv, -1);
    for (int v = 0; v < m.nv; ++v)
      if (comp[v] >= 0) m.anchor_of[v] = anchor_vertex[comp[v]];

    m.free_id.assign(m.nv, -1);
    for (int v = 0; v < m.nv; ++v)
      if (!fixed[v]) {
        m.free_id[v] = static_cast<int>(m.free_vertices.size());
        m.free_vertices.push_back(v);
      }
    m.n_free = static_cast<int>(m.free_vertices.size());
    const int n_free = m.n_free;
    const char* what = "FrameDeformer: global step matrix";

    if (m.kind == GlobalSolver::augmented) {
      // [[D_ff, K_If^T S], [S K_If, -d I]] [x; z] = [r; S K_I (p0 - x_c)]: eliminating z
      // gives (D_ff + (lambda / n) K_If^T M_I^-1 K_If) x = r + lambda L_f p0 - ..., the
      // system of `direct`. Rows of the regulariser: interior vertices with an area.
      std::vector<int> reg_rows;
      if (regularise)
        for (int v = 0; v < m.nv; ++v)
          if (m.Dinv(v) > 0.0) reg_rows.push_back(v);
      const int n_reg = static_cast<int>(reg_rows.size());
      m.rhs_const = MatXd::Zero(n_free + n_reg, m.dim);
      std::vector<Triplet> aug;
      aug.reserve(A.nonZeros() + 2 * K_rows.nonZeros() + n_reg);
      double diag = 0.0;
      for (int j = 0; j < A.outerSize(); ++j)
        for (SpMat::InnerIterator it(A, j); it; ++it) {
          const int fr = m.free_id[it.row()], fc = m.free_id[it.col()];
          if (fr < 0) continue;
          if (fc >= 0) {
            aug.emplace_back(fr, fc, it.value());
            if (fr == fc) diag += it.value();
          } else {
            m.rhs_const.row(fr) -= it.value() * m.Pstart.row(it.col()).leftCols(m.dim);
          }
        }
      for (int i = 0; i < n_free; ++i) m.rhs_const.row(i) += pin_rhs.row(m.free_vertices[i]);
      // Scale the multipliers so that their diagonal block is -d I, d the mean diagonal
      // entry of D_ff: the two blocks then have comparable magnitudes.
      const double d = n_free > 0 ? diag / n_free : 1.0;
      for (int k = 0; k < n_reg; ++k) {
        const int v = reg_rows[k], row = n_free + k;
        const double scale = std::sqrt(d * o.lambda * m.Dinv(v));
        for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(K_rows, v); it; ++it) {
          const int c = static_cast<int>(it.col()), fc = m.free_id[c];
          const double value = scale * it.value();
          Vec3 delta = m.P0.row(c).transpose();
          if (fc >= 0) {
            aug.emplace_back(row, fc, value);
            aug.emplace_back(fc, row, value);
          } else {
            delta -= m.Pstart.row(c).transpose();
          }
          m.rhs_const.row(row) += value * delta.head(m.dim).transpose();
        }
        aug.emplace_back(row, row, -d);
      }
      if (n_free > 0) {
        SpMat Aaug(n_free + n_reg, n_free + n_reg);
        Aaug.setFromTriplets(aug.begin(), aug.end());
        m.ldlt.compute(Aaug);
        if (m.ldlt.info() != Eigen::Success)
          throw SolverError(std::string(what) + ": LDL^T factorisation failed");
        // Quasi-definite: exactly #free positive pivots, else D_ff is not positive definite.
        const VecXd& pivots = m.ldlt.vectorD();
        if ((pivots.array() > 0.0).count() != n_free || (pivots.array() < 0.0).count() != n_reg)
          throw SolverError(std::string(what) +
                            ": LDL^T factorisation failed (matrix not positive definite)");
      }
    } else {
      MatXd rhs_full = pin_rhs;
      if (regularise) {
        const SpMat DK = m.Dinv.asDiagonal() * m.K;
        const SpMat L = SpMat(m.K.transpose()) * DK;
        A += o.lambda * L;
        rhs_full += o.lambda * (L * m.P0.leftCols(m.dim));
      }
      m.rhs_const = MatXd::Zero(n_free, m.dim);
      for (int i = 0; i < n_free; ++i) m.rhs_const.row(i) = rhs_full.row(m.free_vertices[i]);
      std::vector<Triplet> ff;
      ff.reserve(A.nonZeros());
      for (int j = 0; j < A.outerSize(); ++j)
        for (SpMat::InnerIterator it(A, j); it; ++it) {
          const int r = static_cast<int>(it.row()), c = static_cast<int>(it.col());
          const int fr = m.free_id[r], fc = m.free_id[c];
          if (fr < 0) continue;
          if (fc >= 0)
            ff.emplace_back(fr, fc, it.value());
          else
            m.rhs_const.row(fr) -= it.value() * m.Pstart.row(c).leftCols(m.dim);
        }
      if (n_free > 0) {
        SpMat Aff(n_free, n_free);
        Aff.setFromTriplets(ff.begin(), ff.end());
        if (m.kind == GlobalSolver::direct) {
          m.solver.factor(Aff, what);
        } else {
          m.llt.compute(Aff);
          if (m.llt.info() != Eigen::Success)
            throw SolverError(std::string(what) +
                              ": Cholesky factorisation failed (matrix not positive definite)");
        }
      }
    }

    if (o.prevent_flips) {
      // The fold-free solver's preconditioner: the global matrix with per-face
      // weights (all 1 to start), refactored with the same pattern as they change.
      SpMat C = m.soft_pin_matrix.rows() == m.nv ? m.soft_pin_matrix : SpMat(m.nv, m.nv);
      if (regularise) C += o.lambda * (SpMat(m.K.transpose()) * (m.Dinv.asDiagonal() * m.K));
      m.precond_const = m.restrict_to_free(C);
      m.precond_weight = VecXd::Ones(m.nf);
      if (n_free > 0)
        m.precond.factor(m.preconditioner_matrix(m.precond_weight),
                         "FrameDeformer: fold-free preconditioner");
    }
    if (o.prevent_flips) m.find_hinges();
    if (o.prevent_flips && m.planar) {
      int f = -1;
      if (has_flip_2d(m.Pstart, mesh.F, &f))
        throw InvalidInput(
            "FrameDeformer: with options.prevent_flips the start shape (rest "
            "shape with hard pins at their targets) must be flip-free; face " +
            str(f) + " is inverted");
    }
  } catch (...) {
    delete impl_;
    impl_ = nullptr;
    throw;
  }
}

FrameDeformer::~FrameDeformer() {
  delete impl_;
}
FrameDeformer::FrameDeformer(FrameDeformer&& other) noexcept : impl_(other.impl_) {
  other.impl_ = nullptr;
}
FrameDeformer& FrameDeformer::operator=(FrameDeformer&& other) noexcept {
  if (this != &other) {
    delete impl_;
    impl_ = other.impl_;
    other.impl_ = nullptr;
  }
  return *this;
}

void FrameDeformer::set_field(const FrameField& field) {
  if (!impl_) throw InvalidInput("FrameDeformer::set_field: deformer was moved from");
  impl_->set_targets(field);
}

namespace {

void check_finite(double E, const MatXd& P, int it) {
  if (!std::isfinite(E) || !P.allFinite())
    throw SolverError("FrameDeformer::solve: iteration " + str(it) +
                      " produced non-finite positions or energy");
}

}  // namespace

VecXd FrameDeformer::Impl::flatten(const MatXd& P) const {
  VecXd x(n_free * dim);
  for (int i = 0; i < n_free; ++i)
    for (int k = 0; k < dim; ++k) x(k * n_free + i) = P(free_vertices[i], k);
  return x;
}

MatXd FrameDeformer::Impl::unflatten(const VecXd& x) const {
  MatXd P = Pstart;
  for (int i = 0; i < n_free; ++i)
    for (int k = 0; k < dim; ++k) P(free_vertices[i], k) = x(k * n_free + i);
  return P;
}

void FrameDeformer::Impl::solve_local_global(MatXd& P, DeformResult& res) {
  const DeformOptions& o = opt;
  std::mt19937 rng(o.seed);
  std::vector<Mat32> T(nf), Tc(nf);
  double E = local_step(P, T, &rng);
  check_finite(E, P, 0);
  res.initial_energy = E;
  if (n_free == 0 || o.max_iterations == 0) {
    res.status = n_free == 0 ? DeformStatus::converged : DeformStatus::iteration_cap;
    return;
  }
  AndersonAcceleration aa(o.anderson_depth);
  MatXd Pg = global_step(T);
  check_finite(0.0, Pg, 0);
  if (o.perturbation == 0.0) aa.push(flatten(P), flatten(Pg));
  for (int it = 1; it <= o.max_iterations; ++it) {
    if (stop_requested) {
      res.status = DeformStatus::stopped;
      return;
    }
    MatXd C;
    double Ec = 0.0;
    bool accepted = false;
    if (o.accelerate && aa.ready()) {
      C = unflatten(aa.extrapolate());
      if (C.allFinite()) {
        Ec = local_step(C, Tc, nullptr);
        accepted = std::isfinite(Ec) && Ec < E;
      }
      if (!accepted) {
        aa.clear();
        aa.push(flatten(P), flatten(Pg));
      }
    }
    if (accepted) {
      ++res.accelerated_steps;
    } else {
      C = Pg;
      Ec = local_step(C, Tc, nullptr);
    }
    check_finite(Ec, C, it);
    P.swap(C);
    T.swap(Tc);
    res.energy.push_back(Ec);
    res.iterations = it;
    const bool stop = (E - Ec) <= o.tolerance * std::abs(E);
    E = Ec;
    if (o.progress)
      o.progress("deform", static_cast<double>(it) / o.max_iterations, o.progress_user);
    if (stop) {
      res.status = DeformStatus::converged;
      return;
    }
    if (it == o.max_iterations) break;
    Pg = global_step(T);
    check_finite(0.0, Pg, it);
    aa.push(flatten(P), flatten(Pg));
  }
  res.status = DeformStatus::iteration_cap;
}

void FrameDeformer::Impl::solve_fold_free(MatXd& P, DeformResult& res) {
  const DeformOptions& o = opt;
  std::vector<Mat32> T(nf), Tc(nf);
  MatXd grad, grad_c, data_grad;
  update_frame_normals(P);
  double E = objective(P, T, &grad);
  if (!std::isfinite(E))
    throw SolverError(
        "FrameDeformer::solve: the start shape has a degenerate or inverted triangle");
  res.initial_energy = E;
  if (n_free == 0 || o.max_iterations == 0) {
    res.status = n_free == 0 ? DeformStatus::converged : DeformStatus::iteration_cap;
    return;
  }
  // H0 = (1/2) A^-1: A is the Hessian of the quadratic model of one local/global
  // step (gradient 2 (A x - b)), so the first full step is a local/global step.
  const auto apply_h0 = [this](const VecXd& g) {
    MatXd B(n_free, dim);
    for (int k = 0; k < dim; ++k) B.col(k) = g.segment(k * n_free, n_free);
    const MatXd X = precond.solve(B);
    VecXd r(g.size());
    for (int k = 0; k < dim; ++k) r.segment(k * n_free, n_free) = 0.5 * X.col(k);
    return r;
  };
  const auto full_motion = [this](const VecXd& d) {
    MatXd D = MatXd::Zero(nv, 3);
    for (int i = 0; i < n_free; ++i)
      for (int k = 0; k < dim; ++k) D(free_vertices[i], k) = d(k * n_free + i);
    return D;
  };

  LbfgsHistory history(o.lbfgs_memory);
  VecXd g = flatten(grad);
  int quiet_iterations = 0, last_refactor = 0;
  bool last_step_full = true;
  for (int it = 1; it <= o.max_iterations; ++it) {
    if (stop_requested) {
      res.status = DeformStatus::stopped;
      return;
    }
    // Refactor the preconditioner where the barrier's curvature has changed a face's
    // weight by more than 2x since the last factorisation, at most every fourth
    // iteration unless the last line search had to shorten its step.
    if (it - last_refactor >= 4 || !last_step_full) {
      const VecXd omega = barrier_curvature_weights(P);
      if (((omega.array() / precond_weight.array()).log().abs() > std::log(2.0)).any()) {
        precond_weight = omega;
        precond.refactor(preconditioner_matrix(precond_weight));
        res.refactorisations++;
        last_refactor = it;
      }
    }
    VecXd d;
    if (it == 1 && o.perturbation > 0.0) {
      // A seeded perturbation of the first rotations: the first direction is the
      // perturbed local/global step.
      std::mt19937 rng(o.seed);
      std::vector<Mat32> Tp(nf);
      local_step(P, Tp, &rng);
      d = flatten(global_step(Tp)) - flatten(P);
    } else {
      d = history.direction(g, apply_h0);
    }
    if (!(g.dot(d) < 0.0)) {
      history.clear();
      d = -apply_h0(g);
    }
    const MatXd D = full_motion(d);
    const double a_max = planar ? max_step_keeping_orientation_2d(P, D, mesh.F)
                                : max_step_keeping_orientation(P, D, mesh.F, frame_normal);
    const double slope = g.dot(d);
    double a = std::min(1.0, 0.9 * a_max);
    MatXd C;
    double Ec = std::numeric_limits<double>::infinity();
    bool found = false, first_trial = true;
    for (int k = 0; k < 60 && a > 0.0; ++k, a *= 0.5) {
      C = P + a * D;
      Ec = objective(C, Tc, &grad_c, &data_grad);
      if (std::isfinite(Ec) && Ec <= E + 1e-4 * a * slope) {
        found = true;
        first_trial = k == 0;
        break;
      }
    }
    if (!found) {
      if (history.size() > 0) {  // retry once along the preconditioned gradient
        history.clear();
        --it;
        continue;
      }
      res.status = DeformStatus::stalled;
      return;
    }
    check_finite(Ec, C, it);
    // The decrease is measured in the orientation planes of this step; on surfaces
    // the planes then move with the surface, which changes the barrier's value.
    const double decrease = E - Ec;
    if (!planar) {
      const double old_barrier = face_barrier_term(C, nullptr);
      update_frame_normals(C);
      grad_c = data_grad;
      Ec += face_barrier_term(C, &grad_c) - old_barrier + hinge_term(C, &grad_c);
      check_finite(Ec, C, it);
    }
    const VecXd gc = flatten(grad_c);
    history.push(a * d, gc - g);
    last_step_full = first_trial;
    res.energy.push_back(Ec);
    res.iterations = it;
    P.swap(C);
    T.swap(Tc);
    g = gc;
    const double E_before = E;
    E = Ec;
    if (o.progress)
      o.progress("deform", static_cast<double>(it) / o.max_iterations, o.progress_user);
    // A quiet full step has converged; a step the line search had to shorten only
    // counts if the next one is quiet too (it may have followed a poor direction).
    if (decrease <= o.tolerance * std::abs(E_before)) {
      if (first_trial || ++quiet_iterations >= 2) {
        res.status = DeformStatus::converged;
        return;
      }
    } else {
      quiet_iterations = 0;
    }
  }
  res.status = DeformStatus::iteration_cap;
}

void FrameDeformer::request_stop() {
  if (impl_) impl_->stop_requested = true;
}

DeformResult FrameDeformer::solve() {
  if (!impl_) throw InvalidInput("FrameDeformer::solve: deformer was moved from");
  return impl_->run(impl_->Pstart);
}

DeformResult FrameDeformer::solve(const MatXd& start) {
  if (!impl_) throw InvalidInput("FrameDeformer::solve: deformer was moved from");
  Impl& m = *impl_;
  check_positions(m.mesh, start, "FrameDeformer::solve", "start");
  MatXd P(m.nv, 3);
  for (int v = 0; v < m.nv; ++v) P.row(v) = vertex_of(start, v).transpose();
  if (m.planar) P.col(2).setZero();
  // Components without pins: translate so that the anchor sits at its rest place.
  std::vector<Vec3> shift(m.nv, Vec3::Zero());
  for (int v = 0; v < m.nv; ++v) {
    const int a = m.anchor_of[v];
    if (a >= 0) shift[v] = (m.Pstart.row(a) - P.row(a)).transpose();
  }
  for (int v = 0; v < m.nv; ++v) {
    if (m.anchor_of[v] >= 0)
      P.row(v) += shift[v].transpose();
    else if (m.free_id[v] < 0)
      P.row(v) = m.Pstart.row(v);  // hard pins and unused vertices
  }
  if (m.opt.prevent_flips && m.planar) {
    int f = -1;
    if (has_flip_2d(P, m.mesh.F, &f))
      throw InvalidInput("FrameDeformer::solve: start has an inverted triangle (face " + str(f) +
                         ")");
  }
  return m.run(P);
}

DeformResult FrameDeformer::Impl::run(MatXd P) {
  Impl& m = *this;
  m.stop_requested = false;
  DeformResult res;
  if (m.opt.prevent_flips)
    m.solve_fold_free(P, res);
  else
    m.solve_local_global(P, res);
  res.converged = res.status == DeformStatus::converged;
  if (m.planar) P.col(2).setZero();
  if (m.pins.empty() && m.opt.rigid_placement) place_rigidly(P, m.P0, m.mass, m.planar);
  res.V = P;
  res.E_d = deformation_error(m.mesh, P, m.field);
  res.flipped_triangles = count_flipped_triangles(m.mesh, P);
  res.folded_edges = count_folded_edges(m.mesh, P);
  return res;
}

DeformResult deform_to_frame_field(const TriMesh& mesh, const FrameField& field,
                                   const std::vector<int>& weighted_faces,
                                   const std::vector<Pin>& pins, const DeformOptions& options) {
  FrameDeformer deformer(mesh, field, weighted_faces, pins, options);
  return deformer.solve();
}

// ---------------------------------------------------------------------------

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
    int ids[6];
    int k = 0;
    for (int i = 0; i < 3; ++i) ids[k++] = rest.F(f, i);
    for (int i = 0; i < 3; ++i) {
      const int g = rest.TT(f, i);
      if (g < 0) continue;
      for (int j = 0; j < 3; ++j) {
        const int v = rest.F(g, j);
        if (v != rest.F(f, i) && v != rest.F(f, (i + 1) % 3)) ids[k++] = v;
      }
    }
    Vec3 c = Vec3::Zero(), c0 = Vec3::Zero();
    for (int i = 0; i < k; ++i) {
      c += vertex_of(V_deformed, ids[i]);
      c0 += rest.V.row(ids[i]).transpose();
    }
    c /= k;
    c0 /= k;
    Mat3 H = Mat3::Zero();  // sum (q - c)(p0 - c0)^T: rest -> deformed
    for (int i = 0; i < k; ++i)
      H += (vertex_of(V_deformed, ids[i]) - c) * (rest.V.row(ids[i]).transpose() - c0).transpose();
    Eigen::JacobiSVD<Mat3> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Mat3 D = Mat3::Identity();
    D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
    const Mat3 R = svd.matrixU() * D * svd.matrixV().transpose();
    const Vec3 p0 = vertex_of(V_deformed, rest.F(f, 0));
    const Vec3 n =
        (vertex_of(V_deformed, rest.F(f, 1)) - p0).cross(vertex_of(V_deformed, rest.F(f, 2)) - p0);
    if (!(n.dot(R * rest.N.row(f).transpose()) > 0.0)) ++flipped;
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
