#include "framefield/core/polygon_triangulation.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

namespace framefield {
namespace {

double cross2(const Vec2& a, const Vec2& b) {
  return a(0) * b(1) - a(1) * b(0);
}

// Twice the signed area of (a, b, c): > 0 when c is left of a -> b.
double orient(const Vec2& a, const Vec2& b, const Vec2& c) {
  return cross2(b - a, c - a);
}

// A uniform grid over the bounding box of the polygon with about one cell per corner.
// Cells hold corner or edge ids; which, is up to the user. Every row, word of cells and
// cell visited, and every id in a visited cell, is taken from `work`; the visits stop
// (return false) once it is used up.
class Grid {
 public:
  Grid(const std::vector<Vec2>& Q, long long& work) : work_(work) {
    lo_ = hi_ = Q[0];
    for (const Vec2& q : Q) {
      lo_ = lo_.cwiseMin(q);
      hi_ = hi_.cwiseMax(q);
    }
    const Vec2 ext = hi_ - lo_;
    const double n = static_cast<double>(Q.size());
    pad_ = 1e-9 * (ext(0) + ext(1));
    // Square-ish cells: nx / ny follows the aspect ratio, nx * ny ~ n.
    if (ext(0) <= 0.0 || ext(1) <= 0.0) {
      nx_ = ext(0) > 0.0 ? static_cast<int>(n) : 1;
      ny_ = ext(1) > 0.0 ? static_cast<int>(n) : 1;
    } else {
      const double aspect = ext(0) / ext(1);
      ny_ = static_cast<int>(std::clamp(std::round(std::sqrt(n / aspect)), 1.0, n));
      nx_ = static_cast<int>(std::clamp(std::round(n / ny_), 1.0, n));
    }
    inv_w_ = ext(0) > 0.0 ? nx_ / ext(0) : 0.0;
    inv_h_ = ext(1) > 0.0 ? ny_ / ext(1) : 0.0;
    if (!std::isfinite(inv_w_)) inv_w_ = 0.0, nx_ = 1;
    if (!std::isfinite(inv_h_)) inv_h_ = 0.0, ny_ = 1;
    cells_.assign(static_cast<size_t>(nx_) * ny_, {});
    occupied_.assign(cells_.size() / 64 + 1, 0);
  }

  std::vector<int>& cell(int c) { return cells_[c]; }
  int cell_of(const Vec2& p) const { return row(p(1)) * nx_ + col(p(0)); }

  // Calls f(cell) for every cell the triangle (a, b, c) meets (conservatively); f returns
  // false to stop.
  template <class F>
  bool for_triangle(const Vec2& a, const Vec2& b, const Vec2& c, const F& f) const {
    const double ylo = std::min({a(1), b(1), c(1)}), yhi = std::max({a(1), b(1), c(1)});
    const int r0 = row(ylo - pad_), r1 = row(yhi + pad_);
    for (int r = r0; r <= r1; ++r) {
      if (--work_ < 0) return false;
      double xa = std::numeric_limits<double>::infinity(), xb = -xa;
      for (const auto& [p, q] : {std::pair(&a, &b), std::pair(&b, &c), std::pair(&c, &a)})
        span_in_row(*p, *q, r, r0 == r1, xa, xb);
      if (!(xa <= xb)) continue;
      if (!for_occupied(r, col(xa - pad_), col(xb + pad_), f)) return false;
    }
    return true;
  }

  // Calls f(cell) for every cell the segment p -> q passes through (and a few next to
  // it: the test is conservative); f returns false to stop.
  template <class F>
  bool for_segment(const Vec2& p, const Vec2& q, const F& f) const {
    const int r0 = row(std::min(p(1), q(1)) - pad_), r1 = row(std::max(p(1), q(1)) + pad_);
    for (int r = r0; r <= r1; ++r) {
      double xa = std::numeric_limits<double>::infinity(), xb = -xa;
      span_in_row(p, q, r, r0 == r1, xa, xb);
      if (!(xa <= xb)) continue;
      const int c0 = col(xa - pad_), c1 = col(xb + pad_);
      for (int c = c0; c <= c1; ++c) {
        work_ -= 1 + static_cast<long long>(cells_[r * nx_ + c].size());
        if (work_ < 0 || !f(r * nx_ + c)) return false;
      }
    }
    return true;
  }

  // A corner id kept in one cell at a time, removable in O(1).
  void insert(int id, const Vec2& p) {
    const int c = cell_of(p);
    where_.resize(std::max<size_t>(where_.size(), id + 1), {-1, -1});
    where_[id] = {c, static_cast<int>(cells_[c].size())};
    if (cells_[c].empty()) occupied_[c >> 6] |= uint64_t{1} << (c & 63);
    cells_[c].push_back(id);
  }
  void erase(int id) {
    const auto [c, k] = where_[id];
    if (c < 0) return;
    const int last = cells_[c].back();
    cells_[c][k] = last;
    where_[last].second = k;
    cells_[c].pop_back();
    where_[id] = {-1, -1};
    if (cells_[c].empty()) occupied_[c >> 6] &= ~(uint64_t{1} << (c & 63));
  }

 private:
  static int index(double t, int cells) {
    if (!(t > 0.0)) return 0;  // NaN too
    return t < cells - 1 ? static_cast<int>(t) : cells - 1;
  }
  int col(double x) const { return index((x - lo_(0)) * inv_w_, nx_); }
  int row(double y) const { return index((y - lo_(1)) * inv_h_, ny_); }

  // Calls f(cell) for the cells of row r, columns c0 .. c1, that hold an id inserted with
  // insert(): empty cells are skipped 64 at a time (long thin ears cross many of them).
  template <class F>
  bool for_occupied(int r, int c0, int c1, const F& f) const {
    const int first = r * nx_ + c0, last = r * nx_ + c1;
    for (int w = first >> 6; w <= last >> 6; ++w) {
      if (--work_ < 0) return false;
      uint64_t bits = occupied_[w];
      if (w == first >> 6) bits &= ~uint64_t{0} << (first & 63);
      if (w == last >> 6 && (last & 63) != 63) bits &= (uint64_t{1} << ((last & 63) + 1)) - 1;
      while (bits) {
        const int c = (w << 6) + __builtin_ctzll(bits);
        bits &= bits - 1;
        work_ -= 1 + static_cast<long long>(cells_[c].size());
        if (work_ < 0 || !f(c)) return false;
      }
    }
    return true;
  }

  // Widens [xa, xb] by the x extent of the segment p -> q inside row r (all of it when
  // `one_row`); leaves it alone when the segment misses the row.
  void span_in_row(const Vec2& p, const Vec2& q, int r, bool one_row, double& xa,
                   double& xb) const {
    const double ylo = std::min(p(1), q(1)), yhi = std::max(p(1), q(1));
    double y0 = ylo, y1 = yhi;
    if (!one_row) {
      y0 = std::max(ylo, lo_(1) + r / inv_h_ - pad_);
      y1 = std::min(yhi, lo_(1) + (r + 1) / inv_h_ + pad_);
      if (y0 > y1) return;
    }
    const double dy = q(1) - p(1);
    if (dy == 0.0 || one_row) {
      xa = std::min({xa, p(0), q(0)});
      xb = std::max({xb, p(0), q(0)});
      return;
    }
    const double x0 = p(0) + (y0 - p(1)) * (q(0) - p(0)) / dy;
    const double x1 = p(0) + (y1 - p(1)) * (q(0) - p(0)) / dy;
    xa = std::min({xa, x0, x1});
    xb = std::max({xb, x0, x1});
  }

  long long& work_;
  Vec2 lo_, hi_;
  double pad_ = 0.0, inv_w_ = 0.0, inv_h_ = 0.0;
  int nx_ = 1, ny_ = 1;
  std::vector<std::vector<int>> cells_;
  std::vector<std::pair<int, int>> where_;  // cell and slot of each inserted id
  std::vector<uint64_t> occupied_;          // one bit per cell: holds an inserted id
};

// Elementary steps (cells visited, corner or edge tests) one polygon may take before it is
// refused as too intricate: about a second on one core, whatever the shape.
constexpr long long kWorkBudget = 60'000'000;

enum class Outcome { done, failed, out_of_budget };

// Segments p1-p2 and q1-q2 cross at a point inside both (touching and collinear overlaps
// do not count). `tol` is the orientation below which a corner counts as on the line.
bool cross_properly(const Vec2& p1, const Vec2& p2, const Vec2& q1, const Vec2& q2, double tol) {
  const double d1 = orient(p1, p2, q1), d2 = orient(p1, p2, q2);
  if (!((d1 > tol && d2 < -tol) || (d1 < -tol && d2 > tol))) return false;
  const double d3 = orient(q1, q2, p1), d4 = orient(q1, q2, p2);
  return (d3 > tol && d4 < -tol) || (d3 < -tol && d4 > tol);
}

// The first pair of crossing edges (edge i joins Q[i] and Q[i + 1]): done when found.
// Edges are added to the grid one by one, each tested against those already in its cells.
// `round` is the rounding error of a coordinate difference (length units).
Outcome find_crossing(const std::vector<Vec2>& Q, double round, long long& work, int& ea, int& eb) {
  const int n = static_cast<int>(Q.size());
  Grid grid(Q, work);
  std::vector<int> stamp(n, -1), cells;
  std::vector<double> length(n);
  for (int i = 0; i < n; ++i) length[i] = (Q[(i + 1) % n] - Q[i]).norm();
  for (int i = 0; i < n; ++i) {
    const Vec2& p = Q[i];
    const Vec2& q = Q[(i + 1) % n];
    cells.clear();
    int hit = -1;
    grid.for_segment(p, q, [&](int c) {
      cells.push_back(c);
      for (int j : grid.cell(c)) {
        if (stamp[j] == i) continue;
        stamp[j] = i;
        if (j == i - 1 || (i == n - 1 && j == 0)) continue;  // shares a corner
        if (cross_properly(p, q, Q[j], Q[(j + 1) % n], round * (length[i] + length[j]))) {
          hit = j;
          return false;
        }
      }
      return true;
    });
    if (hit >= 0) {
      ea = hit;
      eb = i;
      return Outcome::done;
    }
    if (work < 0) return Outcome::out_of_budget;
    for (int c : cells) grid.cell(c).push_back(i);
  }
  return Outcome::failed;
}

// Ear clipping of a counter-clockwise polygon without crossing edges. An ear is a
// strictly convex corner whose triangle holds no other remaining corner that is not
// strictly convex (if it holds any corner, it holds such a one); corners at the same
// position as the ear's own are ignored, so polygons that touch themselves clip too.
// Corners only become more convex as ears are cut, and a corner's ear status changes only
// when one of its neighbours is cut, so each cut re-tests two corners: the grid holds the
// corners that are not strictly convex, and a work list the ears. When the list runs dry
// early (rounding), every corner is tested again, then with an open test (corners on the
// ear's border allowed), before giving up.
Outcome clip_ears(const std::vector<Vec2>& Q, double round, long long& work,
                  PolygonTriangulation& out) {
  const int n = static_cast<int>(Q.size());
  std::vector<int> prev(n), next(n);
  std::vector<char> alive(n, 1), convex(n, 0), listed(n, 0);
  for (int i = 0; i < n; ++i) {
    prev[i] = (i + n - 1) % n;
    next[i] = (i + 1) % n;
  }
  auto is_convex = [&](int i) {
    const Vec2 &a = Q[prev[i]], &b = Q[i], &c = Q[next[i]];
    return orient(a, b, c) > round * ((b - a).norm() + (c - b).norm());
  };
  Grid grid(Q, work);
  for (int i = 0; i < n; ++i) {
    convex[i] = is_convex(i);
    if (!convex[i]) grid.insert(i, Q[i]);
  }
  auto is_ear = [&](int b, bool open) {
    if (!convex[b]) return false;
    const int a = prev[b], c = next[b];
    const Vec2 &A = Q[a], &B = Q[b], &C = Q[c];
    return grid.for_triangle(A, B, C, [&](int cell) {
      for (int j : grid.cell(cell)) {
        if (j == a || j == c) continue;
        const Vec2& P = Q[j];
        if (P == A || P == B || P == C) continue;
        const double o1 = orient(A, B, P), o2 = orient(B, C, P), o3 = orient(C, A, P);
        if (open ? (o1 > 0 && o2 > 0 && o3 > 0) : (o1 >= 0 && o2 >= 0 && o3 >= 0)) return false;
      }
      return true;
    });
  };
  // Ears waiting to be cut, first in first out (cuts spread over the polygon instead of
  // fanning out from one corner). An entry whose corner stopped being an ear is skipped.
  std::vector<int> ears;
  size_t head = 0;
  auto offer = [&](int i, bool open) {
    const bool ear = alive[i] && is_ear(i, open);
    if (ear && !listed[i]) ears.push_back(i);
    listed[i] = ear;
  };
  out.triangles.reserve(n - 2);
  int remaining = n;
  for (int i = 0; i < n; ++i) offer(i, false);
  for (int pass = 0; remaining > 3 && work >= 0;) {
    if (head == ears.size()) {
      // Rounding can hide an ear from the local updates: look everywhere, then openly.
      if (pass == 2) break;
      const bool open = pass++ == 1;
      ears.clear();
      head = 0;
      for (int i = 0; i < n; ++i) offer(i, open);
      continue;
    }
    const int b = ears[head++];
    if (!listed[b] || !alive[b]) continue;
    listed[b] = 0;
    const int a = prev[b], c = next[b];
    out.triangles.push_back({a, b, c});
    next[a] = c;
    prev[c] = a;
    alive[b] = 0;
    --remaining;
    pass = 0;
    for (int k : {a, c}) {
      const bool was = convex[k];
      convex[k] = is_convex(k);
      if (!was && convex[k]) grid.erase(k);
      if (was && !convex[k]) grid.insert(k, Q[k]);
      offer(k, false);
    }
    if (head > 4096 && 2 * head > ears.size()) {
      ears.erase(ears.begin(), ears.begin() + static_cast<long>(head));
      head = 0;
    }
  }
  if (work < 0) return Outcome::out_of_budget;
  if (remaining > 3) {
    out.triangles_done = static_cast<int>(out.triangles.size());
    out.triangles.clear();
    return Outcome::failed;
  }
  int b = 0;
  while (!alive[b]) ++b;
  out.triangles.push_back({prev[b], b, next[b]});
  return Outcome::done;
}

}  // namespace

PolygonTriangulation triangulate_polygon(const std::vector<Vec3>& P) {
  using Status = PolygonTriangulation::Status;
  PolygonTriangulation out;
  const int n = static_cast<int>(P.size());
  if (n > kMaxPolygonCorners) {
    out.status = Status::too_many_corners;
    return out;
  }
  if (n == 3) {
    out.triangles.push_back({0, 1, 2});
    return out;
  }
  // Scaled by a power of two to coordinates within [-1, 1] (exact), so that no product
  // below overflows or underflows whatever the file's units.
  double largest = 0.0;
  for (const Vec3& p : P) largest = std::max(largest, p.cwiseAbs().maxCoeff());
  int exponent = 0;
  std::frexp(largest, &exponent);
  const double unit = std::ldexp(1.0, -exponent);
  Vec3 c = Vec3::Zero();
  for (const Vec3& p : P) c += unit * p;
  c /= n;
  // Newell normal: twice the vector area, normal of the best-fit plane.
  Vec3 normal = Vec3::Zero();
  double scale = 0.0;
  for (int i = 0; i < n; ++i) {
    normal += (unit * P[i] - c).cross(unit * P[(i + 1) % n] - c);
    scale = std::max(scale, (unit * P[i] - c).norm());
  }
  const double eps = 1e-14 * scale * scale;
  if (!(normal.norm() > eps)) {
    out.status = Status::degenerate;
    return out;
  }
  normal.normalize();
  const Vec3 u = normal.unitOrthogonal();
  const Vec3 v = normal.cross(u);
  std::vector<Vec2> Q(n);
  for (int i = 0; i < n; ++i) Q[i] = Vec2((unit * P[i] - c).dot(u), (unit * P[i] - c).dot(v));
  // (u, v, normal) is right-handed, so the polygon is counter-clockwise in Q.

  // Rounding error of a coordinate difference, and of orient() per unit of edge length.
  const double round = 8.0 * std::numeric_limits<double>::epsilon() * scale;

  // Convex (strictly, turning once): a fan from corner 0.
  bool convex = true;
  double turning = 0.0;
  for (int i = 0; i < n && convex; ++i) {
    const Vec2 a = Q[(i + 1) % n] - Q[i], b = Q[(i + 2) % n] - Q[(i + 1) % n];
    const double cr = cross2(a, b);
    if (!(cr > round * (a.norm() + b.norm()))) convex = false;
    turning += std::atan2(cr, a.dot(b));
  }
  if (convex && std::abs(turning - 2.0 * 3.14159265358979323846) < 1e-6) {
    for (int k = 1; k + 1 < n; ++k) out.triangles.push_back({0, k, k + 1});
    return out;
  }
  long long work = kWorkBudget;
  Outcome o = find_crossing(Q, round, work, out.edge_a, out.edge_b);
  if (o == Outcome::done) out.status = Status::self_intersecting;
  if (o == Outcome::failed) {
    o = clip_ears(Q, round, work, out);
    if (o == Outcome::failed) out.status = Status::no_ear;
  }
  if (o == Outcome::out_of_budget) {
    out.status = Status::too_intricate;
    out.triangles.clear();
  }
  return out;
}

}  // namespace framefield
