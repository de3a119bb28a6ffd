#include "framefield/deform/frame_deformer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <utility>

#include <Eigen/SVD>
#include <Eigen/SparseCholesky>

#include "framefield/core/error.h"
#include "framefield/core/frame.h"
#include "framefield/core/laplacian.h"
#include "framefield/core/sparse_solver.h"
#include "framefield/deform/anderson.h"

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

/// Smallest positive root of q a^2 + b a + c (c > 0), +inf if there is none.
double first_positive_root(double q, double b, double c) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  const double scale = std::max(std::abs(b), std::abs(c));
  if (std::abs(q) <= 1e-14 * scale) return b < 0.0 ? -c / b : inf;
  const double disc = b * b - 4.0 * q * c;
  if (disc < 0.0) return inf;
  const double t = -0.5 * (b + std::copysign(std::sqrt(disc), b));
  double best = inf;
  if (t != 0.0) {
    const double r1 = t / q, r2 = c / t;
    if (r1 > 0.0) best = std::min(best, r1);
    if (r2 > 0.0) best = std::min(best, r2);
  }
  return best;
}

/// Twice the signed (x, y) area of face f under positions P (#V x >= 2).
double signed_area2(const MatXd& P, const MatXi& F, int f) {
  const double ax = P(F(f, 1), 0) - P(F(f, 0), 0), ay = P(F(f, 1), 1) - P(F(f, 0), 1);
  const double bx = P(F(f, 2), 0) - P(F(f, 0), 0), by = P(F(f, 2), 1) - P(F(f, 0), 1);
  return ax * by - ay * bx;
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

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
};

}  // namespace

const char* to_string(DeformStatus status) {
  switch (status) {
    case DeformStatus::converged:
      return "converged";
    case DeformStatus::iteration_cap:
      return "iteration_cap";
    case DeformStatus::stalled:
      return "stalled";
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

  void set_targets(const FrameField& f) {
    check_field(mesh, f, "FrameDeformer");
    field = f;
    Winv.resize(nf);
    for (int t = 0; t < nf; ++t) Winv[t] = field.tensor(t).inverse();
  }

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
        X = ldlt.solve(b);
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
    if (!std::isfinite(o.lambda) || o.lambda < 0.0)
      throw InvalidInput("FrameDeformer: options.lambda must be finite and >= 0, got " +
                         std::to_string(o.lambda));
    if (o.max_iterations < 0)
      throw InvalidInput("FrameDeformer: options.max_iterations must be >= 0, got " +
                         str(o.max_iterations));
    if (!std::isfinite(o.tolerance) || o.tolerance < 0.0)
      throw InvalidInput("FrameDeformer: options.tolerance must be finite and >= 0");
    if (!std::isfinite(o.fidelity) || !(o.fidelity > 0.0))
      throw InvalidInput("FrameDeformer: options.fidelity must be finite and > 0, got " +
                         std::to_string(o.fidelity));
    if (!std::isfinite(o.perturbation) || o.perturbation < 0.0)
      throw InvalidInput("FrameDeformer: options.perturbation must be finite and >= 0");
    if (o.anderson_depth < 1)
      throw InvalidInput("FrameDeformer: options.anderson_depth must be >= 1, got " +
                         str(o.anderson_depth));
    if (!std::isfinite(o.pin_weight) || !(o.pin_weight > 0.0))
      throw InvalidInput("FrameDeformer: options.pin_weight must be finite and > 0");
    if (o.global_solver != GlobalSolver::augmented && o.global_solver != GlobalSolver::direct &&
        o.global_solver != GlobalSolver::direct_simplicial)
      throw InvalidInput("FrameDeformer: options.global_solver is not a GlobalSolver value");

    m.mesh = mesh;
    m.opt = options;
    m.nv = mesh.num_vertices();
    m.nf = mesh.num_faces();
    m.planar = is_planar(mesh);
    m.dim = m.planar ? 2 : 3;
    if (o.prevent_flips && !m.planar)
      throw InvalidInput(
          "FrameDeformer: options.prevent_flips needs a planar mesh (z = 0, normals +z)");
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
    } else {
      for (const Pin& p : pins) fixed[p.vertex] = 1;
    }

    // Start shape; vertices of no face and one vertex per unpinned component are fixed.
    m.Pstart = m.P0;
    if (!o.soft_pins)
      for (const Pin& p : pins) m.Pstart.row(p.vertex) = p.position.transpose();
    UnionFind uf(m.nv);
    std::vector<char> used(m.nv, 0);
    for (int t = 0; t < m.nf; ++t)
      for (int i = 0; i < 3; ++i) {
        used[mesh.F(t, i)] = 1;
        uf.parent[uf.find(mesh.F(t, i))] = uf.find(mesh.F(t, (i + 1) % 3));
      }
    std::vector<char> anchored(m.nv, 0);
    for (const Pin& p : pins) anchored[uf.find(p.vertex)] = 1;
    for (int v = 0; v < m.nv; ++v) {
      if (!used[v]) {
        fixed[v] = 1;
        continue;
      }
      const int r = uf.find(v);
      if (!anchored[r]) {
        anchored[r] = 1;
        fixed[v] = 1;
      }
    }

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

DeformResult FrameDeformer::solve() {
  if (!impl_) throw InvalidInput("FrameDeformer::solve: deformer was moved from");
  Impl& m = *impl_;
  const DeformOptions& o = m.opt;
  const int n = static_cast<int>(m.free_vertices.size()) * m.dim;
  auto flatten = [&](const MatXd& P) {
    VecXd x(n);
    for (size_t i = 0; i < m.free_vertices.size(); ++i)
      for (int k = 0; k < m.dim; ++k) x(k * m.free_vertices.size() + i) = P(m.free_vertices[i], k);
    return x;
  };
  auto unflatten = [&](const VecXd& x) {
    MatXd P = m.Pstart;
    for (size_t i = 0; i < m.free_vertices.size(); ++i)
      for (int k = 0; k < m.dim; ++k) P(m.free_vertices[i], k) = x(k * m.free_vertices.size() + i);
    return P;
  };
  auto check_finite = [](double E, const MatXd& P, int it) {
    if (!std::isfinite(E) || !P.allFinite())
      throw SolverError("FrameDeformer::solve: iteration " + str(it) +
                        " produced non-finite positions or energy");
  };

  DeformResult res;
  std::mt19937 rng(o.seed);
  MatXd P = m.Pstart;
  std::vector<Mat32> T(m.nf), Tc(m.nf);
  double E = m.local_step(P, T, &rng);
  check_finite(E, P, 0);
  res.initial_energy = E;

  if (n > 0 && o.max_iterations > 0) {
    AndersonAcceleration aa(o.anderson_depth);
    MatXd Pg = m.global_step(T);
    check_finite(0.0, Pg, 0);
    if (o.perturbation == 0.0) aa.push(flatten(P), flatten(Pg));
    for (int it = 1; it <= o.max_iterations; ++it) {
      MatXd C;
      double Ec = 0.0;
      bool accepted = false;
      if (o.accelerate && aa.ready()) {
        C = unflatten(aa.extrapolate());
        if (C.allFinite() && (!o.prevent_flips || !has_flip_2d(C, m.mesh.F))) {
          Ec = m.local_step(C, Tc, nullptr);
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
        if (o.prevent_flips) {
          double a_max = std::numeric_limits<double>::infinity();
          for (int f = 0; f < m.nf; ++f) {
            const int i0 = m.mesh.F(f, 0), i1 = m.mesh.F(f, 1), i2 = m.mesh.F(f, 2);
            const double px = P(i1, 0) - P(i0, 0), py = P(i1, 1) - P(i0, 1);
            const double qx = P(i2, 0) - P(i0, 0), qy = P(i2, 1) - P(i0, 1);
            const double ux = (Pg(i1, 0) - Pg(i0, 0)) - px, uy = (Pg(i1, 1) - Pg(i0, 1)) - py;
            const double vx = (Pg(i2, 0) - Pg(i0, 0)) - qx, vy = (Pg(i2, 1) - Pg(i0, 1)) - qy;
            // det([p + a u, q + a v]) = c + b a + q2 a^2
            const double c = px * qy - py * qx;
            const double b = px * vy - py * vx + ux * qy - uy * qx;
            const double q2 = ux * vy - uy * vx;
            a_max = std::min(a_max, first_positive_root(q2, b, c));
          }
          double a = std::min(1.0, 0.9 * a_max);
          MatXd D = Pg - P;
          C = P + a * D;
          for (int halve = 0; halve < 60 && has_flip_2d(C, m.mesh.F); ++halve) {
            a *= 0.5;
            C = P + a * D;
          }
          if (has_flip_2d(C, m.mesh.F)) C = P;
        }
        Ec = m.local_step(C, Tc, nullptr);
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
        res.converged = true;
        res.status = DeformStatus::converged;
        break;
      }
      if (it == o.max_iterations) break;
      Pg = m.global_step(T);
      check_finite(0.0, Pg, it);
      aa.push(flatten(P), flatten(Pg));
    }
  } else if (n == 0) {
    res.converged = true;
    res.status = DeformStatus::converged;
  }

  if (m.planar) P.col(2).setZero();
  if (m.pins.empty() && o.rigid_placement) place_rigidly(P, m.P0, m.mass, m.planar);
  res.V = P;
  res.E_d = deformation_error(m.mesh, P, m.field);
  res.flipped_triangles = count_flipped_triangles(m.mesh, P);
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
