#include "framefield/surface/surface_distance.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "framefield/core/error.h"

namespace framefield {
namespace {

// The edge region of closest_point_on_triangle: the edge from `from` along `e`, with
// s0 = e.(p - from), s1 = e.(p - (from + e)) and `v` the (unnormalised) barycentric
// weight of the opposite vertex. p projects onto the edge when v <= 0, s0 >= 0 and
// s1 <= 0; the point is from + s0 / (s0 - s1) e (`from` on a degenerate edge).
std::optional<Vec3> on_edge(double v, double s0, double s1, const Vec3& from, const Vec3& e) {
  if (!(v <= 0.0 && s0 >= 0.0 && s1 <= 0.0)) return std::nullopt;
  const double den = s0 - s1;
  return den > 0.0 ? Vec3(from + (s0 / den) * e) : from;
}

}  // namespace

Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Voronoi regions of the vertices, edges and interior, in that order.
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (const auto q = on_edge(vc, d1, d3, a, ab)) return *q;
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (const auto q = on_edge(vb, d2, d6, a, ac)) return *q;
  const double va = d3 * d6 - d5 * d4;
  // Edge bc: (c - b).(p - b) = d4 - d3 and (c - b).(p - c) = d6 - d5.
  if (const auto q = on_edge(va, d4 - d3, d6 - d5, b, c - b)) return *q;
  const double sum = va + vb + vc;
  if (!(sum > 0.0)) {  // degenerate: the best of the three edges
    const Vec3 candidates[3] = {closest_point_on_triangle(p, a, b, b),
                                closest_point_on_triangle(p, b, c, c),
                                closest_point_on_triangle(p, c, a, a)};
    int best = 0;
    for (int i = 1; i < 3; ++i)
      if ((candidates[i] - p).squaredNorm() < (candidates[best] - p).squaredNorm()) best = i;
    return candidates[best];
  }
  return a + (vb / sum) * ab + (vc / sum) * ac;
}

TriangleLocator::TriangleLocator(const MatXd& V, const MatXi& F) : V_(V), F_(F) {
  if (F.rows() == 0 || F.cols() != 3 || V.cols() != 3)
    throw InvalidInput("TriangleLocator: needs #V x 3 positions and at least one #F x 3 face");
  if (!V.allFinite()) throw InvalidInput("TriangleLocator: a position is not finite");
  for (int f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (F(f, k) < 0 || F(f, k) >= V.rows())
        throw InvalidInput("TriangleLocator: face " + std::to_string(f) + " names vertex " +
                           std::to_string(F(f, k)) + " of " + std::to_string(V.rows()));
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (int f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      lo = lo.cwiseMin(V.row(F(f, k)).transpose());
      hi = hi.cwiseMax(V.row(F(f, k)).transpose());
    }
  const Vec3 ext = (hi - lo).cwiseMax(1e-12 * std::max(1.0, (hi - lo).norm()));
  // About one cell per triangle over the box's volume, or over its area when flat.
  const double target = std::max(1.0, static_cast<double>(F.rows()));
  double cell = std::cbrt(ext.prod() / target);
  const double flat = std::sqrt(std::max({ext.x() * ext.y(), ext.y() * ext.z(), ext.x() * ext.z()}) /
                                target);
  cell = std::max({cell, flat, 1e-300});
  for (int d = 0; d < 3; ++d)
    n_[d] = std::clamp(static_cast<int>(std::ceil(ext[d] / cell)), 1, 1024);
  origin_ = lo;
  cell_ = cell;
  for (int d = 0; d < 3; ++d) cell_ = std::max(cell_, ext[d] / n_[d]);
  const auto cell_of = [&](const Vec3& p, int d) {
    return std::clamp(static_cast<int>((p[d] - origin_[d]) / cell_), 0, n_[d] - 1);
  };
  const size_t cells = static_cast<size_t>(n_[0]) * n_[1] * n_[2];
  std::vector<int> count(cells + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1) {
      start_.assign(cells + 1, 0);
      for (size_t i = 0; i < cells; ++i) start_[i + 1] = start_[i] + count[i];
      items_.resize(start_[cells]);
      std::fill(count.begin(), count.end(), 0);
    }
    for (int f = 0; f < F.rows(); ++f) {
      Vec3 a = V.row(F(f, 0)).transpose(), b = a;
      for (int k = 1; k < 3; ++k) {
        a = a.cwiseMin(V.row(F(f, k)).transpose());
        b = b.cwiseMax(V.row(F(f, k)).transpose());
      }
      for (int i = cell_of(a, 0); i <= cell_of(b, 0); ++i)
        for (int j = cell_of(a, 1); j <= cell_of(b, 1); ++j)
          for (int k = cell_of(a, 2); k <= cell_of(b, 2); ++k) {
            const size_t c = (static_cast<size_t>(k) * n_[1] + j) * n_[0] + i;
            if (pass == 1) items_[start_[c] + count[c]] = f;
            ++count[c];
          }
    }
  }
}

TriangleLocator::Hit TriangleLocator::nearest(const Vec3& p) const {
  int c[3];
  Vec3 q = p;  // p clamped into the grid's box
  for (int d = 0; d < 3; ++d) {
    q[d] = std::clamp(p[d], origin_[d], origin_[d] + n_[d] * cell_);
    c[d] = std::clamp(static_cast<int>((q[d] - origin_[d]) / cell_), 0, n_[d] - 1);
  }
  const double outside = (p - q).norm();
  const int max_ring = std::max({n_[0], n_[1], n_[2]});
  Hit best;
  best.distance = 1e300;
  for (int r = 0; r <= max_ring; ++r) {
    for (int k = std::max(0, c[2] - r); k <= std::min(n_[2] - 1, c[2] + r); ++k)
      for (int j = std::max(0, c[1] - r); j <= std::min(n_[1] - 1, c[1] + r); ++j)
        for (int i = std::max(0, c[0] - r); i <= std::min(n_[0] - 1, c[0] + r); ++i) {
          if (std::max({std::abs(i - c[0]), std::abs(j - c[1]), std::abs(k - c[2])}) != r)
            continue;  // inner rings are done
          const size_t cell = (static_cast<size_t>(k) * n_[1] + j) * n_[0] + i;
          for (int t = start_[cell]; t < start_[cell + 1]; ++t) {
            const int f = items_[t];
            const Vec3 x = closest_point_on_triangle(p, V_.row(F_(f, 0)).transpose(),
                                                     V_.row(F_(f, 1)).transpose(),
                                                     V_.row(F_(f, 2)).transpose());
            const double dist = (x - p).norm();
            if (dist < best.distance) best = {f, x, dist};
          }
        }
    // Every triangle not seen yet lies in cells at least r cells away from q's cell.
    if (best.face >= 0 && best.distance <= r * cell_ - outside) break;
  }
  return best;
}

namespace {

// Area-spread samples of one mesh (vertices, centroids, and per-triangle points of an R2
// sequence) with their weights for the mean.
double one_sided(const MatXd& Va, const MatXi& Fa, const TriangleLocator& to_b, int samples,
                 double& mean) {
  VecXd area(Fa.rows());
  for (int f = 0; f < Fa.rows(); ++f) {
    const Vec3 a = Va.row(Fa(f, 0)).transpose();
    area(f) = 0.5 * (Vec3(Va.row(Fa(f, 1)).transpose()) - a)
                        .cross(Vec3(Va.row(Fa(f, 2)).transpose()) - a)
                        .norm();
  }
  const double total = area.sum();
  double max_d = 0.0, sum = 0.0, weight = 0.0;
  std::vector<char> used(Va.rows(), 0);
  for (int f = 0; f < Fa.rows(); ++f)
    for (int k = 0; k < 3; ++k) used[Fa(f, k)] = 1;
  for (int v = 0; v < Va.rows(); ++v)
    if (used[v]) max_d = std::max(max_d, to_b.nearest(Va.row(v).transpose()).distance);
  const double g = 1.32471795724474602596;  // the plastic number: R2 sequence
  const double a1 = 1.0 / g, a2 = 1.0 / (g * g);
  long long index = 0;
  for (int f = 0; f < Fa.rows(); ++f) {
    const Vec3 a = Va.row(Fa(f, 0)).transpose(), b = Va.row(Fa(f, 1)).transpose(),
               c = Va.row(Fa(f, 2)).transpose();
    const int m = total > 0.0 ? 1 + static_cast<int>(samples * area(f) / total) : 1;
    for (int s = 0; s < m; ++s, ++index) {
      Vec3 x = (a + b + c) / 3.0;
      if (s > 0) {
        double u = std::fmod(0.5 + a1 * index, 1.0), w = std::fmod(0.5 + a2 * index, 1.0);
        if (u + w > 1.0) u = 1.0 - u, w = 1.0 - w;
        x = a + u * (b - a) + w * (c - a);
      }
      const double d = to_b.nearest(x).distance;
      max_d = std::max(max_d, d);
      sum += d * area(f) / m;
      weight += area(f) / m;
    }
  }
  mean = weight > 0.0 ? sum / weight : 0.0;
  return max_d;
}

}  // namespace

SurfaceDistance surface_distance(const MatXd& Va, const MatXi& Fa, const MatXd& Vb,
                                 const MatXi& Fb, int samples) {
  if (samples < 1) throw InvalidInput("surface_distance: samples must be at least 1");
  const TriangleLocator to_a(Va, Fa), to_b(Vb, Fb);
  SurfaceDistance d;
  d.max_a_to_b = one_sided(Va, Fa, to_b, samples, d.mean_a_to_b);
  d.max_b_to_a = one_sided(Vb, Fb, to_a, samples, d.mean_b_to_a);
  return d;
}

}  // namespace framefield
