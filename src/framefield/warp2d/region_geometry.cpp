#include "framefield/warp2d/region_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <utility>

#include "framefield/core/frame.h"

namespace framefield {
namespace {

bool on_segment_collinear(const Vec2& a, const Vec2& b, const Vec2& p) {
  return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= p.y() && p.y() <= std::max(a.y(), b.y());
}

int sign(double v) {
  return (v > 0) - (v < 0);
}

double angle_of(const Vec2& v) {
  return std::atan2(v.y(), v.x());
}

// Appends the points of the arc around c from angle a0 by delta > 0 (counter-
// clockwise in math orientation), excluding the start and including the end.
void append_arc(Loop& out, const Vec2& c, double r, double a0, double delta) {
  const int full = circle_segments(r);
  const int k = std::max(1, static_cast<int>(std::ceil(delta / (2.0 * kPi) * full - 1e-9)));
  for (int i = 1; i <= k; ++i) {
    const double a = a0 + delta * i / k;
    out.push_back(c + r * Vec2(std::cos(a), std::sin(a)));
  }
}

}  // namespace

double cross2(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

double orient(const Vec2& a, const Vec2& b, const Vec2& c) {
  return cross2(b - a, c - a);
}

// Closed segments [a, b] and [c, d] share at least one point.
bool segments_intersect(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const int o1 = sign(orient(a, b, c)), o2 = sign(orient(a, b, d));
  const int o3 = sign(orient(c, d, a)), o4 = sign(orient(c, d, b));
  if (o1 != o2 && o3 != o4 && o1 * o2 <= 0 && o3 * o4 <= 0) {
    if (o1 != 0 || o2 != 0) return true;
  }
  if (o1 == 0 && on_segment_collinear(a, b, c)) return true;
  if (o2 == 0 && on_segment_collinear(a, b, d)) return true;
  if (o3 == 0 && on_segment_collinear(c, d, a)) return true;
  if (o4 == 0 && on_segment_collinear(c, d, b)) return true;
  return false;
}

// Distance from p to segment [a, b] and the clamped parameter of the projection.
double segment_distance(const Vec2& a, const Vec2& b, const Vec2& p, double* param) {
  const Vec2 d = b - a;
  const double len2 = d.squaredNorm();
  double t = len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  if (param) *param = t;
  return (a + t * d - p).norm();
}

// Winding number of a closed polyline around p (0 outside).
int winding_number(const Loop& loop, const Vec2& p) {
  int w = 0;
  const size_t n = loop.size();
  for (size_t i = 0; i < n; ++i) {
    const Vec2& a = loop[i];
    const Vec2& b = loop[(i + 1) % n];
    if (a.y() <= p.y()) {
      if (b.y() > p.y() && orient(a, b, p) > 0) ++w;
    } else if (b.y() <= p.y() && orient(a, b, p) < 0) {
      --w;
    }
  }
  return w;
}

bool inside_polygon_or_on(const Loop& poly, const Vec2& p) {
  for (size_t i = 0; i < poly.size(); ++i) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[(i + 1) % poly.size()];
    if (orient(a, b, p) == 0.0 && on_segment_collinear(a, b, p)) return true;
  }
  return winding_number(poly, p) != 0;
}

int circle_segments(double r) {
  if (!(r > kOutlineDeviation)) return kMinArcSegments;  // also NaN
  // For a huge r the half angle rounds to 0 (1 - 0.5 / r == 1): the cap applies
  // before anything is cast to int.
  const double half_angle = std::acos(1.0 - kOutlineDeviation / r);
  if (!(half_angle > kPi / kMaxArcSegments)) return kMaxArcSegments;
  const int n = static_cast<int>(std::ceil(kPi / half_angle));
  return std::clamp(n, kMinArcSegments, kMaxArcSegments);
}

Loop disk_polygon(const Vec2& c, double r) {
  Loop out;
  const int n = circle_segments(r);
  out.reserve(n);
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * kPi * i / n;
    out.push_back(c + r * Vec2(std::cos(a), std::sin(a)));
  }
  return out;
}

// The closed curve around a stroke: the right offset forwards, the end cap, the
// left offset backwards, the start cap. Outer sides of joins get round arcs; inner
// sides pass through the polyline vertex. The curve is the sum of counter-
// clockwise pieces (one rectangle per segment, one wedge per join, two half
// disks), so its winding number is > 0 exactly on the union of the capsules.
Loop stroke_curve(const std::vector<Vec2>& p, double r) {
  const size_t m = p.size() - 1;  // segments
  std::vector<Vec2> d(m), n(m);
  for (size_t i = 0; i < m; ++i) {
    d[i] = (p[i + 1] - p[i]).normalized();
    n[i] = Vec2(-d[i].y(), d[i].x());
  }
  // Signed turning angle at interior vertex i (between segments i - 1 and i).
  auto turn = [&](size_t i) { return std::atan2(cross2(d[i - 1], d[i]), d[i - 1].dot(d[i])); };
  Loop out;
  out.push_back(p[0] - r * n[0]);
  for (size_t i = 0; i < m; ++i) {
    out.push_back(p[i + 1] - r * n[i]);
    if (i + 1 < m) {
      const double t = turn(i + 1);
      if (t > 0.0 || (t == 0.0 && d[i].dot(d[i + 1]) < 0)) {
        append_arc(out, p[i + 1], r, angle_of(-n[i]), t > 0.0 ? t : kPi);
        out.pop_back();  // the next segment's start, pushed below
        out.push_back(p[i + 1] - r * n[i + 1]);
      } else if (t < 0.0) {
        out.push_back(p[i + 1]);
        out.push_back(p[i + 1] - r * n[i + 1]);
      }
    }
  }
  append_arc(out, p[m], r, angle_of(-n[m - 1]), kPi);
  out.pop_back();
  out.push_back(p[m] + r * n[m - 1]);
  for (size_t i = m; i-- > 0;) {
    out.push_back(p[i] + r * n[i]);
    if (i > 0) {
      const double t = turn(i);
      if (t < 0.0) {
        append_arc(out, p[i], r, angle_of(n[i]), -t);
        out.pop_back();
        out.push_back(p[i] + r * n[i - 1]);
      } else if (t > 0.0 || d[i - 1].dot(d[i]) < 0) {
        out.push_back(p[i]);
        out.push_back(p[i] + r * n[i - 1]);
      }
    }
  }
  append_arc(out, p[0], r, angle_of(n[0]), kPi);
  out.pop_back();  // equals out.front()
  // Drop consecutive duplicates (collinear joins give them).
  Loop clean;
  for (const Vec2& q : out)
    if (clean.empty() || (q - clean.back()).norm() > 1e-12 * (1.0 + r)) clean.push_back(q);
  while (clean.size() > 1 && (clean.front() - clean.back()).norm() <= 1e-12 * (1.0 + r))
    clean.pop_back();
  return clean;
}

std::vector<Loop> region_boundary(const Loop& curve, size_t max_pairs, size_t max_crossings,
                                  BoundaryStatus* status) {
  const size_t n = curve.size();
  *status = BoundaryStatus::ok;
  struct Cut {
    double t;
    Vec2 p;
  };
  std::vector<std::vector<Cut>> cuts(n);
  auto seg_a = [&](size_t i) -> const Vec2& { return curve[i]; };
  auto seg_b = [&](size_t i) -> const Vec2& { return curve[(i + 1) % n]; };
  auto param_on = [&](size_t i, const Vec2& q) {
    const Vec2 d = seg_b(i) - seg_a(i);
    return (q - seg_a(i)).dot(d) / d.squaredNorm();
  };
  std::vector<Vec2> ea(n), eb(n);
  for (size_t i = 0; i < n; ++i) {
    ea[i] = seg_a(i);
    eb[i] = seg_b(i);
  }
  bool full = false;
  const auto pairs = segment_candidate_pairs(ea, eb, max_pairs, &full);
  size_t crossings = 0;
  for (const auto& [ii, jj] : pairs) {
    const size_t i = static_cast<size_t>(ii), j = static_cast<size_t>(jj);
    if (j == i + 1 || (i == 0 && j == n - 1)) continue;  // neighbours share a vertex
    const Vec2 &a = seg_a(i), &b = seg_b(i), &c = seg_a(j), &d = seg_b(j);
    if (!segments_intersect(a, b, c, d)) continue;
    if (++crossings > max_crossings) {
      full = true;
      break;
    }
    const double o1 = orient(a, b, c), o2 = orient(a, b, d);
    const double o3 = orient(c, d, a), o4 = orient(c, d, b);
    if (o1 == 0 && o2 == 0) {
      // Collinear overlap: cut both at the other's endpoints.
      for (const Vec2* q : {&c, &d}) {
        const double t = param_on(i, *q);
        if (t > 0 && t < 1) cuts[i].push_back({t, *q});
      }
      for (const Vec2* q : {&a, &b}) {
        const double t = param_on(j, *q);
        if (t > 0 && t < 1) cuts[j].push_back({t, *q});
      }
      continue;
    }
    Vec2 x;
    if (o1 == 0)
      x = c;
    else if (o2 == 0)
      x = d;
    else if (o3 == 0)
      x = a;
    else if (o4 == 0)
      x = b;
    else
      x = a + (b - a) * (o3 / (o3 - o4));
    const double ti = param_on(i, x), tj = param_on(j, x);
    if (ti > 0 && ti < 1) cuts[i].push_back({ti, x});
    if (tj > 0 && tj < 1) cuts[j].push_back({tj, x});
  }
  if (full) {
    *status = BoundaryStatus::too_complex;
    return {};
  }
  // Pieces.
  const WindingIndex index({curve});
  struct Piece {
    Vec2 a, b;
  };
  std::vector<Piece> pieces;
  double scale = 0.0;
  for (const Vec2& q : curve) scale = std::max(scale, q.cwiseAbs().maxCoeff());
  for (size_t i = 0; i < n; ++i) {
    auto& c = cuts[i];
    std::sort(c.begin(), c.end(), [](const Cut& x, const Cut& y) { return x.t < y.t; });
    std::vector<Vec2> pts{seg_a(i)};
    for (const Cut& k : c)
      if (k.p != pts.back()) pts.push_back(k.p);
    if (seg_b(i) != pts.back()) pts.push_back(seg_b(i));
    for (size_t k = 0; k + 1 < pts.size(); ++k) {
      const Vec2 a = pts[k], b = pts[k + 1];
      const Vec2 mid = 0.5 * (a + b);
      const Vec2 dir = b - a;
      const double len = dir.norm();
      if (len == 0.0) continue;
      const Vec2 nrm = Vec2(-dir.y(), dir.x()) / len;
      const double eps = std::min(1e-7 * (1.0 + scale), 1e-3 * len);
      const bool left = index.winding(mid + eps * nrm) != 0;
      const bool right = index.winding(mid - eps * nrm) != 0;
      if (left && !right) pieces.push_back({a, b});
      if (right && !left) pieces.push_back({b, a});
    }
  }
  // Overlapping curve edges give identical pieces: keep one of each.
  auto key = [](const Vec2& p) { return std::make_pair(p.x(), p.y()); };
  {
    std::set<std::pair<std::pair<double, double>, std::pair<double, double>>> seen;
    std::vector<Piece> unique;
    for (const Piece& pc : pieces)
      if (seen.insert({key(pc.a), key(pc.b)}).second) unique.push_back(pc);
    pieces = std::move(unique);
  }
  // Chain the pieces by their exact end points.
  std::multimap<std::pair<double, double>, size_t> by_start;
  for (size_t k = 0; k < pieces.size(); ++k) by_start.emplace(key(pieces[k].a), k);
  std::vector<char> used(pieces.size(), 0);
  std::vector<Loop> loops;
  for (size_t s = 0; s < pieces.size(); ++s) {
    if (used[s]) continue;
    Loop loop;
    size_t k = s;
    bool closed = false;
    while (true) {
      used[k] = 1;
      loop.push_back(pieces[k].a);
      if (pieces[k].b == pieces[s].a) {
        closed = true;
        break;
      }
      auto range = by_start.equal_range(key(pieces[k].b));
      size_t next = pieces.size();
      for (auto it = range.first; it != range.second; ++it)
        if (!used[it->second]) {
          next = it->second;
          break;
        }
      if (next == pieces.size()) break;
      k = next;
    }
    if (!closed) {
      *status = BoundaryStatus::unresolved;
      return {};
    }
    if (loop.size() >= 3) loops.push_back(std::move(loop));
  }
  if (loops.empty()) *status = BoundaryStatus::unresolved;
  return loops;
}

std::vector<Vec2> simplify_polyline(const std::vector<Vec2>& p, double tolerance) {
  const size_t n = p.size();
  if (n <= 2) return p;
  std::vector<char> keep(n, 0);
  keep[0] = keep[n - 1] = 1;
  std::vector<std::pair<size_t, size_t>> todo{{0, n - 1}};
  while (!todo.empty()) {
    const auto [a, b] = todo.back();
    todo.pop_back();
    double worst = -1.0;
    size_t at = a;
    for (size_t i = a + 1; i < b; ++i) {
      const double d = segment_distance(p[a], p[b], p[i]);
      if (d > worst) {
        worst = d;
        at = i;
      }
    }
    if (worst > tolerance) {
      keep[at] = 1;
      todo.emplace_back(a, at);
      todo.emplace_back(at, b);
    }
  }
  std::vector<Vec2> out;
  for (size_t i = 0; i < n; ++i)
    if (keep[i]) out.push_back(p[i]);
  return out;
}

Loop clip_to_rect(const Loop& poly, double w, double h) {
  Loop cur = poly;
  for (int side = 0; side < 4 && !cur.empty(); ++side) {
    const int axis = side % 2;  // 0: x, 1: y
    const bool upper = side >= 2;
    const double bound = upper ? (axis == 0 ? w : h) : 0.0;
    auto inside = [&](const Vec2& p) { return upper ? p[axis] <= bound : p[axis] >= bound; };
    Loop next;
    for (size_t i = 0; i < cur.size(); ++i) {
      const Vec2& a = cur[i];
      const Vec2& b = cur[(i + 1) % cur.size()];
      const bool ia = inside(a), ib = inside(b);
      if (ia) next.push_back(a);
      if (ia != ib) {
        const double t = (bound - a[axis]) / (b[axis] - a[axis]);
        Vec2 x = a + t * (b - a);
        x[axis] = bound;
        next.push_back(x);
      }
    }
    cur = std::move(next);
  }
  Loop clean;
  for (const Vec2& p : cur) {
    const Vec2 q(std::clamp(p.x(), 0.0, w), std::clamp(p.y(), 0.0, h));
    if (clean.empty() || q != clean.back()) clean.push_back(q);
  }
  while (clean.size() > 1 && clean.front() == clean.back()) clean.pop_back();
  if (clean.size() < 3) return {};
  double area = 0.0;
  for (size_t i = 0; i < clean.size(); ++i) area += cross2(clean[i], clean[(i + 1) % clean.size()]);
  if (area == 0.0) return {};
  return clean;
}

std::vector<std::pair<int, int>> segment_candidate_pairs(const std::vector<Vec2>& a,
                                                         const std::vector<Vec2>& b,
                                                         size_t max_pairs, bool* overflow) {
  const int n = static_cast<int>(std::min(a.size(), b.size()));
  std::vector<std::pair<int, int>> out;
  if (overflow) *overflow = false;
  auto too_many = [&](size_t count) {
    if (count <= max_pairs) return false;
    if (overflow) *overflow = true;
    out.clear();
    return true;
  };
  if (n < 2) return out;
  Eigen::AlignedBox2d box;
  for (int k = 0; k < n; ++k) {
    box.extend(a[k]);
    box.extend(b[k]);
  }
  const Vec2 ext = box.sizes();
  const double big = std::max(ext.x(), ext.y());
  if (n <= 16 || !(big > 0.0) || !std::isfinite(big)) {
    if (too_many(static_cast<size_t>(n) * static_cast<size_t>(n - 1) / 2)) return out;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) out.emplace_back(i, j);
    return out;
  }
  // About 2n cells over the box (at most ~6n + 1 even for a flat box).
  const double cell = std::max(std::sqrt(ext.x() * ext.y() / (2.0 * n)), big / (2.0 * n));
  const int nx = static_cast<int>(std::min(ext.x() / cell, 4.0 * n)) + 1;
  const int ny = static_cast<int>(std::min(ext.y() / cell, 4.0 * n)) + 1;
  const Vec2 lo = box.min();
  auto cell_of = [&](double v, double origin, int count) {
    const double t = (v - origin) / cell;
    if (!(t > 0.0)) return 0;
    return t >= count ? count - 1 : static_cast<int>(t);
  };
  const double pad = 1e-9 * big;
  std::vector<std::vector<int>> cells(static_cast<size_t>(nx) * ny);
  std::vector<size_t> ids;
  for (int k = 0; k < n; ++k) {
    const Vec2 d = b[k] - a[k];
    const int steps = std::max(1, static_cast<int>(std::min(std::ceil(d.norm() / cell), 8.0 * n)));
    ids.clear();
    for (int s = 0; s < steps; ++s) {
      const Vec2 p = a[k] + d * (static_cast<double>(s) / steps);
      const Vec2 q = s + 1 == steps ? b[k] : Vec2(a[k] + d * (static_cast<double>(s + 1) / steps));
      const Vec2 lo_s = p.cwiseMin(q).array() - pad, hi_s = p.cwiseMax(q).array() + pad;
      for (int j = cell_of(lo_s.y(), lo.y(), ny); j <= cell_of(hi_s.y(), lo.y(), ny); ++j)
        for (int i = cell_of(lo_s.x(), lo.x(), nx); i <= cell_of(hi_s.x(), lo.x(), nx); ++i)
          ids.push_back(static_cast<size_t>(j) * nx + i);
    }
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    for (size_t id : ids) cells[id].push_back(k);
  }
  size_t count = 0;
  for (const std::vector<int>& c : cells) count += c.size() * (c.size() - 1) / 2;
  if (too_many(count)) return out;
  out.reserve(count);
  for (const std::vector<int>& c : cells)
    for (size_t i = 0; i < c.size(); ++i)
      for (size_t j = i + 1; j < c.size(); ++j) out.emplace_back(c[i], c[j]);  // c is ascending
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

bool first_self_intersection(const Loop& poly, size_t* first, size_t* second) {
  const size_t n = poly.size();
  std::vector<Vec2> a(n), b(n);
  for (size_t i = 0; i < n; ++i) {
    a[i] = poly[i];
    b[i] = poly[(i + 1) % n];
  }
  for (const auto& [ii, jj] : segment_candidate_pairs(a, b)) {
    const size_t i = static_cast<size_t>(ii), j = static_cast<size_t>(jj);
    if (j == i + 1 || (i == 0 && j == n - 1)) continue;  // neighbours share a vertex
    if (segments_intersect(a[i], b[i], a[j], b[j])) {
      *first = i;
      *second = j;
      return true;
    }
  }
  return false;
}

WindingIndex::WindingIndex(const std::vector<Loop>& loops) {
  for (const Loop& l : loops)
    for (const Vec2& p : l) box_.extend(p);
  if (box_.isEmpty()) return;
  const Vec2 ext = box_.sizes();
  rotated_ = ext.x() > ext.y();
  for (const Loop& l : loops)
    for (size_t i = 0; i < l.size(); ++i) {
      const Vec2 a = to_local(l[i]), b = to_local(l[(i + 1) % l.size()]);
      if (a.y() == b.y()) continue;  // a horizontal edge never counts
      a_.push_back(a);
      b_.push_back(b);
    }
  if (a_.empty()) return;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo, span = 0.0;
  for (size_t e = 0; e < a_.size(); ++e) {
    lo = std::min({lo, a_[e].y(), b_[e].y()});
    hi = std::max({hi, a_[e].y(), b_[e].y()});
  }
  lo_ = lo;
  hi_ = hi;
  if (!(hi > lo)) return;
  // Total extent of the edges in units of the box: sum span * strips entries
  // are stored, and a query visits about span + #edges / strips of them.
  for (size_t e = 0; e < a_.size(); ++e) span += std::abs(b_[e].y() - a_[e].y()) / (hi - lo);
  const double edges = static_cast<double>(a_.size());
  strips_ = static_cast<int>(std::clamp(2.0 * edges / std::max(1.0, span), 1.0, 65536.0));
  step_ = (hi - lo) / strips_;
  strip_edges_.resize(static_cast<size_t>(strips_));
  for (size_t e = 0; e < a_.size(); ++e) {
    const int s0 = strip_of(std::min(a_[e].y(), b_[e].y()));
    const int s1 = strip_of(std::max(a_[e].y(), b_[e].y()));
    for (int s = s0; s <= s1; ++s)
      strip_edges_[static_cast<size_t>(s)].push_back(static_cast<int>(e));
  }
}

Vec2 WindingIndex::to_local(const Vec2& p) const {
  return rotated_ ? Vec2(-p.y(), p.x()) : p;  // a quarter turn keeps winding numbers
}

int WindingIndex::strip_of(double y) const {
  const double t = (y - lo_) / step_;
  if (!(t > 0.0)) return 0;
  return t >= strips_ ? strips_ - 1 : static_cast<int>(t);
}

int WindingIndex::winding(const Vec2& p) const {
  if (strips_ == 0) return 0;
  const Vec2 q = to_local(p);
  if (!(q.y() >= lo_ && q.y() <= hi_)) return 0;
  int w = 0;
  // The rule of winding_number(): an edge counts if its half-open y-range holds
  // q.y, so it spans q's strip.
  for (int e : strip_edges_[static_cast<size_t>(strip_of(q.y()))]) {
    const Vec2& a = a_[static_cast<size_t>(e)];
    const Vec2& b = b_[static_cast<size_t>(e)];
    if (a.y() <= q.y()) {
      if (b.y() > q.y() && orient(a, b, q) > 0) ++w;
    } else if (b.y() <= q.y() && orient(a, b, q) < 0) {
      --w;
    }
  }
  return w;
}

}  // namespace framefield
