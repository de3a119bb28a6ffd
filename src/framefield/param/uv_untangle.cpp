#include "framefield/param/uv_untangle.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace framefield {
namespace {

// A corner's UV as a function of its vertex's root: uv = Q y_v + t (Q = 0 if v is fixed).
struct CornerMap {
  Mat2 Q = Mat2::Zero();
  Vec2 t = Vec2::Zero();
  int vertex = -1;  ///< movable vertex, or -1
};

struct Face {
  Vec2 a[3];          ///< M = sum_k uv_k a_k^T
  double weight = 0;  ///< A_f w_f
};

Mat2 cofactor(const Mat2& M) {
  Mat2 C;
  C << M(1, 1), -M(1, 0), -M(0, 1), M(0, 0);
  return C;
}

class Untangler {
 public:
  Untangler(const TriMesh& mesh, const CombedCut& cut, const SeamlessLayout& layout, double h,
            const VecXd& weights, const VecXd& xi, VecXd& xc, const UntangleOptions& o)
      : mesh_(mesh), layout_(layout), xc_(xc), xi_(xi), o_(o) {
    const int nf = mesh.num_faces(), nv = mesh.num_vertices();
    corner_.resize(3 * nf);
    for (int r = 0; r < 3 * nf; ++r) {
      const int v = mesh.F(r / 3, r % 3);
      CornerMap& c = corner_[r];
      const bool movable = free_components(v) > 0;
      for (const CopyTerm& term : layout.copy_expr[cut.corner_copy(r)]) {
        const Mat2 M = term.M.cast<double>();
        if (term.block == v && movable) {
          c.Q = M;
          c.vertex = v;
          continue;
        }
        for (int comp = 0; comp < 2; ++comp) {
          const int col = layout.integer_index(2 * term.block + comp);
          if (col >= 0) c.t += M.col(comp) * xi(col);
        }
      }
    }
    face_.resize(nf);
    const Vec2 cs[3] = {Vec2(-1.0, -1.0), Vec2(1.0, 0.0), Vec2(0.0, 1.0)};
    for (int f = 0; f < nf; ++f) {
      const Mat2 EinvT = mesh.local_edges(f).inverse().transpose();
      const double c = std::cos(cut.theta(f)), s = std::sin(cut.theta(f));
      Mat2 T;
      T << c, s, -s, c;
      for (int k = 0; k < 3; ++k) face_[f].a[k] = h * T * EinvT * cs[k];
      face_[f].weight = mesh.area(f) * weights(f);
    }
    fan_start_.assign(nv + 1, 0);
    for (int r = 0; r < 3 * nf; ++r) ++fan_start_[mesh.F(r / 3, r % 3) + 1];
    for (int v = 0; v < nv; ++v) fan_start_[v + 1] += fan_start_[v];
    fan_.resize(3 * nf);
    std::vector<int> fill(fan_start_.begin(), fan_start_.end() - 1);
    for (int r = 0; r < 3 * nf; ++r) fan_[fill[mesh.F(r / 3, r % 3)]++] = r;
  }

  // A vertex moves in its continuous components; a boundary vertex held on an integer line
  // (seamless_system.h) has one of each and slides along the line.
  int free_components(int v) const {
    return (layout_.continuous_index(2 * v) >= 0) + (layout_.continuous_index(2 * v + 1) >= 0);
  }
  Vec2 root(int v) const {
    Vec2 y;
    for (int a = 0; a < 2; ++a) {
      const int c = layout_.continuous_index(2 * v + a), i = layout_.integer_index(2 * v + a);
      y(a) = c >= 0 ? xc_(c) : i >= 0 ? xi_(i) : 0.0;
    }
    return y;
  }
  void set_root(int v, const Vec2& y) {
    for (int a = 0; a < 2; ++a) {
      const int c = layout_.continuous_index(2 * v + a);
      if (c >= 0) xc_(c) = y(a);
    }
  }
  Vec2 uv(int r) const {
    const CornerMap& c = corner_[r];
    return c.vertex >= 0 ? Vec2(c.Q * root(c.vertex) + c.t) : c.t;
  }
  Mat2 jacobian(int f) const {
    Mat2 M = Mat2::Zero();
    for (int k = 0; k < 3; ++k) M += uv(3 * f + k) * face_[f].a[k].transpose();
    return M;
  }
  double det(int f) const { return jacobian(f).determinant(); }
  bool has_movable_corner(int f) const {
    for (int k = 0; k < 3; ++k)
      if (corner_[3 * f + k].vertex >= 0) return true;
    return false;
  }

  // Energy of a face; its gradient G and (projected to positive semi-definite) Hessian H4
  // with respect to vec(M) = (m00, m10, m01, m11) if asked.
  double face_energy(int f, const Mat2& M, double eps, Mat2* G,
                     Eigen::Matrix4d* H4 = nullptr) const {
    const double d = M.determinant();
    const double s = std::sqrt(d * d + eps * eps);
    const double chi = 0.5 * (d + s);
    const double num = M.squaredNorm() + d * d + 1.0;
    const Mat2 R = M - Mat2::Identity();
    const double w = face_[f].weight;
    if (G) {
      const Mat2 C = cofactor(M);
      const double dchi = chi / s;
      *G = w * (2.0 * o_.fit * R + (2.0 * M + 2.0 * d * C) / chi - (num * dchi / (chi * chi)) * C);
      if (H4) {
        const double ddchi = 0.5 * eps * eps / (s * s * s);
        Eigen::Vector4d c, m, gn, gu;
        c << C(0, 0), C(1, 0), C(0, 1), C(1, 1);
        m << M(0, 0), M(1, 0), M(0, 1), M(1, 1);
        Eigen::Matrix4d Hd = Eigen::Matrix4d::Zero();
        Hd(0, 3) = Hd(3, 0) = 1.0;
        Hd(1, 2) = Hd(2, 1) = -1.0;
        const double u = 1.0 / chi;
        gn = 2.0 * m + 2.0 * d * c;
        gu = -dchi * u * u * c;
        const Eigen::Matrix4d Hn =
            2.0 * Eigen::Matrix4d::Identity() + 2.0 * c * c.transpose() + 2.0 * d * Hd;
        const Eigen::Matrix4d Hu =
            (2.0 * dchi * dchi * u * u * u - ddchi * u * u) * c * c.transpose() -
            dchi * u * u * Hd;
        Eigen::Matrix4d H = u * Hn + gn * gu.transpose() + gu * gn.transpose() + num * Hu;
        H = 0.5 * (H + H.transpose()).eval();
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(H);
        const Eigen::Vector4d lam = es.eigenvalues().cwiseMax(0.0);
        *H4 = w * (2.0 * o_.fit * Eigen::Matrix4d::Identity() +
                   es.eigenvectors() * lam.asDiagonal() * es.eigenvectors().transpose());
      }
    }
    return w * (o_.fit * R.squaredNorm() + num / chi);
  }

  // Energy of the fan of v with its root at y, its gradient and Hessian in y if asked.
  double fan_energy(int v, const Vec2& y, double eps, Vec2* g, Mat2* H = nullptr) const {
    double e = 0.0;
    if (g) g->setZero();
    if (H) H->setZero();
    for (int j = fan_start_[v]; j < fan_start_[v + 1]; ++j) {
      const int r = fan_[j], f = r / 3, k = r % 3;
      Mat2 M = Mat2::Zero();
      for (int i = 0; i < 3; ++i) {
        const Vec2 u = i == k ? Vec2(corner_[r].Q * y + corner_[r].t) : uv(3 * f + i);
        M += u * face_[f].a[i].transpose();
      }
      Mat2 G;
      Eigen::Matrix4d H4;
      e += face_energy(f, M, eps, g ? &G : nullptr, H ? &H4 : nullptr);
      const Vec2& a = face_[f].a[k];
      if (g) *g += corner_[r].Q.transpose() * G * a;
      if (H) {
        Eigen::Matrix<double, 4, 2> B;  // vec(dM) = B dy, dM = Q dy a^T
        for (int p = 0; p < 2; ++p)
          for (int q = 0; q < 2; ++q)
            for (int jj = 0; jj < 2; ++jj) B(p + 2 * q, jj) = corner_[r].Q(p, jj) * a(q);
        *H += B.transpose() * H4 * B;
      }
    }
    return e;
  }

  // One projected Newton step with a backtracking line search on the fan of v.
  void relax_vertex(int v, double eps) {
    const Vec2 y = root(v);
    Vec2 g;
    Mat2 H;
    const double e0 = fan_energy(v, y, eps, &g, &H);
    if (!std::isfinite(e0) || g.norm() < 1e-300) return;
    Vec2 p = -(H + 1e-12 * H.trace() * Mat2::Identity()).ldlt().solve(g);
    for (int a = 0; a < 2 && free_components(v) == 1; ++a)
      if (layout_.continuous_index(2 * v + a) >= 0) {  // along the line only
        p.setZero();
        if (H(a, a) > 0.0) p(a) = -g(a) / H(a, a);
      }
    if (!p.allFinite()) return;
    for (double t = 1.0; t > 1e-10; t *= 0.5) {
      const Vec2 y1 = y + t * p;
      const double e1 = fan_energy(v, y1, eps, nullptr);
      if (std::isfinite(e1) && e1 <= e0 + 1e-4 * t * g.dot(p)) {
        set_root(v, y1);
        return;
      }
    }
  }

  UntangleResult run(const std::vector<int>& flipped) {
    UntangleResult out;
    std::vector<int> bad = flipped;
    for (int rings = o_.rings; !bad.empty() && rings <= o_.max_rings; rings *= 2) {
      const std::vector<int> region = region_vertices(bad, rings);
      std::vector<int> faces = region_faces(region);
      out.region_vertices = static_cast<int>(region.size());
      out.rings = rings;
      if (region.empty()) break;
      auto measure = [&](double eps, double& dmin) {
        double e = 0.0;
        dmin = std::numeric_limits<double>::infinity();
        for (int f : faces) {
          const Mat2 M = jacobian(f);
          dmin = std::min(dmin, M.determinant());
          e += face_energy(f, M, eps, nullptr);
        }
        return e;
      };
      double dmin = 0.0;
      measure(1.0, dmin);
      double eps = std::max(1e-3, 2.0 * std::abs(std::min(dmin, 0.0)));
      double e_prev = measure(eps, dmin);
      double best = dmin;
      int stalled = 0;
      for (int step = 0; step < o_.max_eps_steps && dmin < o_.min_det && stalled < 6; ++step) {
        for (int sweep = 0; sweep < o_.sweeps; ++sweep) {
          for (int v : region) relax_vertex(v, eps);
          out.vertex_steps += static_cast<int>(region.size());
        }
        const double e = measure(eps, dmin);
        const double sigma = std::max(1.0 - e / e_prev, 0.5);
        const double mu = (1.0 - sigma) * 0.5 * (dmin + std::sqrt(dmin * dmin + eps * eps));
        eps = dmin < mu ? 2.0 * std::sqrt(mu * (mu - dmin)) : 1e-10;
        eps = std::max(eps, 1e-10);
        e_prev = measure(eps, dmin);
        // Stalled: the worst face no longer gains (an obstruction the fixed border or the
        // integers make), so the region grows or the repair gives up.
        stalled = dmin > best + 1e-3 * std::abs(best) ? 0 : stalled + 1;
        best = std::max(best, dmin);
      }
      faces.insert(faces.end(), flipped.begin(), flipped.end());
      bad.clear();
      for (int f : faces)
        if (!(det(f) >= o_.min_det)) bad.push_back(f);
      std::sort(bad.begin(), bad.end());
      bad.erase(std::unique(bad.begin(), bad.end()), bad.end());
    }
    out.remaining = bad;
    return out;
  }

 private:
  std::vector<int> region_vertices(const std::vector<int>& faces, int rings) const {
    std::vector<int> dist(mesh_.num_vertices(), -1), frontier;
    for (int f : faces)
      for (int k = 0; k < 3; ++k) {
        const int v = mesh_.F(f, k);
        if (dist[v] < 0) dist[v] = 0, frontier.push_back(v);
      }
    std::vector<int> all = frontier;
    for (int ring = 1; ring < rings; ++ring) {
      std::vector<int> next;
      for (int v : frontier)
        for (int j = fan_start_[v]; j < fan_start_[v + 1]; ++j) {
          const int f = fan_[j] / 3;
          for (int k = 0; k < 3; ++k) {
            const int w = mesh_.F(f, k);
            if (dist[w] < 0) dist[w] = ring, next.push_back(w);
          }
        }
      all.insert(all.end(), next.begin(), next.end());
      frontier.swap(next);
    }
    std::vector<int> movable;
    for (int v : all)
      if (free_components(v) > 0) movable.push_back(v);
    std::sort(movable.begin(), movable.end());
    return movable;
  }

  std::vector<int> region_faces(const std::vector<int>& vertices) const {
    std::vector<int> faces;
    for (int v : vertices)
      for (int j = fan_start_[v]; j < fan_start_[v + 1]; ++j) faces.push_back(fan_[j] / 3);
    std::sort(faces.begin(), faces.end());
    faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
    return faces;
  }

  const TriMesh& mesh_;
  const SeamlessLayout& layout_;
  VecXd& xc_;
  const VecXd& xi_;
  UntangleOptions o_;
  std::vector<CornerMap> corner_;
  std::vector<Face> face_;
  std::vector<int> fan_start_, fan_;
};

}  // namespace

UntangleResult untangle_uv_map(const TriMesh& mesh, const CombedCut& cut,
                               const SeamlessLayout& layout, double h, const VecXd& weights,
                               const VecXd& xi, VecXd& xc, const std::vector<int>& flipped,
                               const UntangleOptions& options) {
  options.validate();
  if (flipped.empty()) return {};
  Untangler u(mesh, cut, layout, h, weights, xi, xc, options);
  return u.run(flipped);
}

}  // namespace framefield
