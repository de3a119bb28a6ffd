#include "framefield/image/constraints.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <utility>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "framefield/core/error.h"
#include "framefield/core/file_io.h"
#include "framefield/core/frame.h"

namespace framefield {
namespace {

using Json = nlohmann::json;
using Loop = std::vector<Vec2>;

constexpr double kOutlineDeviation = 0.5;  // px, max distance of a polygonised arc to its circle
constexpr int kMinArcSegments = 8;         // per full circle
constexpr int kMaxArcSegments = 512;

// ---------------------------------------------------------------------------
// Formatting

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

std::string fmt(const Vec2& p) {
  return "(" + fmt(p.x()) + ", " + fmt(p.y()) + ")";
}

std::string index_path(const std::string& path, size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

// ---------------------------------------------------------------------------
// Planar geometry

double cross2(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

double orient(const Vec2& a, const Vec2& b, const Vec2& c) {
  return cross2(b - a, c - a);
}

bool on_segment_collinear(const Vec2& a, const Vec2& b, const Vec2& p) {
  return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= p.y() && p.y() <= std::max(a.y(), b.y());
}

int sign(double v) {
  return (v > 0) - (v < 0);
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
double segment_distance(const Vec2& a, const Vec2& b, const Vec2& p, double* param = nullptr) {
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

// Number of segments of a full circle of radius r for the outline deviation.
int circle_segments(double r) {
  if (!(r > kOutlineDeviation)) return kMinArcSegments;
  const double half_angle = std::acos(1.0 - kOutlineDeviation / r);
  const int n = static_cast<int>(std::ceil(kPi / half_angle));
  return std::clamp(n, kMinArcSegments, kMaxArcSegments);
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

double angle_of(const Vec2& v) {
  return std::atan2(v.y(), v.x());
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

// The boundary of the region {winding(curve) != 0}: the curve is split at its self-
// intersections and the pieces with the region on one side only are chained into
// loops. Returns the curve itself if chaining fails (degenerate overlaps); it is
// then still a valid set of constrained edges, just with extra inner ones.
std::vector<Loop> region_boundary(const Loop& curve) {
  const size_t n = curve.size();
  struct Cut {
    double t;
    Vec2 p;
  };
  std::vector<std::vector<Cut>> cuts(n);
  auto seg_a = [&](size_t i) -> const Vec2& { return curve[i]; };
  auto seg_b = [&](size_t i) -> const Vec2& { return curve[(i + 1) % n]; };
  std::vector<Eigen::AlignedBox2d> boxes(n);
  for (size_t i = 0; i < n; ++i) {
    boxes[i].extend(seg_a(i));
    boxes[i].extend(seg_b(i));
  }
  auto param_on = [&](size_t i, const Vec2& q) {
    const Vec2 d = seg_b(i) - seg_a(i);
    return (q - seg_a(i)).dot(d) / d.squaredNorm();
  };
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j) {
      if (j == i + 1 || (i == 0 && j == n - 1)) continue;  // neighbours share a vertex
      if (!boxes[i].intersects(boxes[j])) continue;
      const Vec2 &a = seg_a(i), &b = seg_b(i), &c = seg_a(j), &d = seg_b(j);
      if (!segments_intersect(a, b, c, d)) continue;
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
  // Pieces.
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
      const bool left = winding_number(curve, mid + eps * nrm) != 0;
      const bool right = winding_number(curve, mid - eps * nrm) != 0;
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
    if (!closed) return {curve};
    if (loop.size() >= 3) loops.push_back(std::move(loop));
  }
  if (loops.empty()) return {curve};
  return loops;
}

// Sutherland-Hodgman clipping of a closed polygon to [0, w] x [0, h]. The result
// describes the intersection region; it may contain edges along the rectangle.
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

// The polygons whose winding number defines membership, before clipping.
std::vector<Loop> region_curves(const ConstraintRegion& where) {
  switch (where.kind) {
    case ConstraintRegion::Kind::disk:
      return {disk_polygon(where.points.at(0), where.radius)};
    case ConstraintRegion::Kind::polygon:
      return {where.points};
    case ConstraintRegion::Kind::stroke:
      return {stroke_curve(where.points, 0.5 * where.width)};
  }
  return {};
}

// Arc-length data of a stroke for the local stretch.
struct StrokeFrame {
  double angle = 0.0;  // tangent angle of the nearest segment
  double t = 0.0;      // arc-length fraction of the projection
};

StrokeFrame stroke_frame_at(const std::vector<Vec2>& pts, const std::vector<double>& arc,
                            const Vec2& p) {
  double best = std::numeric_limits<double>::infinity();
  StrokeFrame out;
  for (size_t i = 0; i + 1 < pts.size(); ++i) {
    double u = 0.0;
    const double dist = segment_distance(pts[i], pts[i + 1], p, &u);
    if (dist < best) {
      best = dist;
      const Vec2 d = pts[i + 1] - pts[i];
      out.angle = angle_of(d);
      out.t = (arc[i] + u * d.norm()) / arc.back();
    }
  }
  return out;
}

std::vector<double> arc_lengths(const std::vector<Vec2>& pts) {
  std::vector<double> arc(pts.size(), 0.0);
  for (size_t i = 1; i < pts.size(); ++i) arc[i] = arc[i - 1] + (pts[i] - pts[i - 1]).norm();
  return arc;
}

Mat2 rotate_stretch(const Mat2& S, double angle) {
  const Mat2 R = rotation(angle);
  return R * S * R.transpose();
}

// The stretch at point p in image coordinates (strokes: rotated by the tangent).
Mat2 stretch_at_point(const ConstraintItem& item, const std::vector<double>& arc, const Vec2& p) {
  if (item.where.kind != ConstraintRegion::Kind::stroke) return item_stretch(item, 0.0);
  const StrokeFrame sf = stroke_frame_at(item.where.points, arc, p);
  return rotate_stretch(item_stretch(item, sf.t), sf.angle);
}

bool region_contains(const ConstraintRegion& where, const Vec2& p) {
  switch (where.kind) {
    case ConstraintRegion::Kind::disk:
      return (p - where.points[0]).norm() <= where.radius;
    case ConstraintRegion::Kind::polygon:
      return inside_polygon_or_on(where.points, p);
    case ConstraintRegion::Kind::stroke:
      for (size_t i = 0; i + 1 < where.points.size(); ++i)
        if (segment_distance(where.points[i], where.points[i + 1], p) <= 0.5 * where.width)
          return true;
      return false;
  }
  return false;
}

// ---------------------------------------------------------------------------
// JSON reading with messages "<source>: <path>: <problem>"

class Reader {
 public:
  Reader(std::string source, double w, double h) : source_(std::move(source)), w_(w), h_(h) {}

  [[noreturn]] void fail(const std::string& path, const std::string& problem) const {
    throw InvalidInput(source_ + ": " + path + ": " + problem);
  }

  static std::string type_name(const Json& j) {
    if (j.is_boolean()) return "a boolean";
    if (j.is_number()) return "a number";
    if (j.is_string()) return "a string";
    if (j.is_array()) return "an array";
    if (j.is_object()) return "an object";
    if (j.is_null()) return "null";
    return "a value";
  }

  void check_keys(const Json& obj, const std::string& path,
                  std::initializer_list<const char*> allowed) const {
    for (auto it = obj.begin(); it != obj.end(); ++it) {
      bool ok = false;
      for (const char* a : allowed) ok = ok || it.key() == a;
      if (!ok) {
        std::string list;
        for (const char* a : allowed)
          list += std::string(list.empty() ? "" : ", ") + "\"" + a + "\"";
        fail(path.empty() ? it.key() : path + "." + it.key(),
             "unknown key (allowed here: " + list + ")");
      }
    }
  }

  double number(const Json& j, const std::string& path) const {
    if (!j.is_number()) fail(path, "must be a number (got " + type_name(j) + ")");
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(path, "must be finite (got " + fmt(v) + ")");
    return v;
  }

  double positive(const Json& j, const std::string& path) const {
    const double v = number(j, path);
    if (!(v > 0.0)) fail(path, "must be > 0 (got " + fmt(v) + ")");
    return v;
  }

  const Json& array(const Json& j, const std::string& path) const {
    if (!j.is_array()) fail(path, "must be an array (got " + type_name(j) + ")");
    return j;
  }

  Vec2 vec2(const Json& j, const std::string& path) const {
    array(j, path);
    if (j.size() != 2)
      fail(path, "must be an array of 2 numbers (got " + std::to_string(j.size()) + " entries)");
    return Vec2(number(j[0], index_path(path, 0)), number(j[1], index_path(path, 1)));
  }

  Vec2 point_in_image(const Json& j, const std::string& path) const {
    const Vec2 p = vec2(j, path);
    if (p.x() < 0.0 || p.x() > w_ || p.y() < 0.0 || p.y() > h_)
      fail(path, fmt(p) + " is outside the image [0, " + fmt(w_) + "] x [0, " + fmt(h_) + "]");
    return p;
  }

  std::vector<Vec2> points(const Json& j, const std::string& path) const {
    array(j, path);
    std::vector<Vec2> out;
    for (size_t i = 0; i < j.size(); ++i) out.push_back(point_in_image(j[i], index_path(path, i)));
    return out;
  }

  // Row-major 2x2 matrix [[a, b], [c, d]].
  Mat2 mat2_rows(const Json& j, const std::string& path) const {
    array(j, path);
    if (j.size() != 2)
      fail(path,
           "must be a 2x2 array [[a, b], [c, d]] (got " + std::to_string(j.size()) + " rows)");
    Mat2 M;
    for (int r = 0; r < 2; ++r) M.row(r) = vec2(j[r], index_path(path, r)).transpose();
    return M;
  }

  double width() const { return w_; }
  double height() const { return h_; }
  const std::string& source() const { return source_; }

 private:
  std::string source_;
  double w_, h_;
};

void check_polygon(const Reader& rd, std::vector<Vec2>& poly, const std::string& path) {
  if (poly.size() >= 2 && poly.front() == poly.back()) poly.pop_back();  // explicitly closed
  if (poly.size() < 3)
    rd.fail(path, "a polygon needs at least 3 vertices (got " + std::to_string(poly.size()) + ")");
  const size_t n = poly.size();
  for (size_t i = 0; i < n; ++i)
    if (poly[i] == poly[(i + 1) % n])
      rd.fail(index_path(path, (i + 1) % n),
              "repeats vertex " + std::to_string(i) + " " + fmt(poly[i]));
  for (size_t i = 0; i < n; ++i) {
    const Vec2 &a = poly[i], &b = poly[(i + 1) % n];
    // The next edge must not fold back onto this one.
    const Vec2& c = poly[(i + 2) % n];
    if (orient(a, b, c) == 0.0 && (b - a).dot(c - b) < 0.0)
      rd.fail(path, "is self-intersecting: edges " + std::to_string(i) + " and " +
                        std::to_string((i + 1) % n) + " overlap at vertex " +
                        std::to_string((i + 1) % n) + " " + fmt(b));
    for (size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // neighbours
      if (segments_intersect(a, b, poly[j], poly[(j + 1) % n]))
        rd.fail(path, "is self-intersecting: edge " + std::to_string(i) + " " + fmt(a) + "-" +
                          fmt(b) + " meets edge " + std::to_string(j) + " " + fmt(poly[j]) + "-" +
                          fmt(poly[(j + 1) % n]));
    }
  }
}

ConstraintItem parse_item(const Reader& rd, const Json& j, const std::string& path) {
  if (!j.is_object()) rd.fail(path, "must be an object (got " + Reader::type_name(j) + ")");
  rd.check_keys(j, path,
                {"point", "radius", "polygon", "stroke", "width", "stretch", "scale", "angle_deg",
                 "shear", "frame", "scale_end", "pins"});
  ConstraintItem item;
  auto has = [&](const char* k) { return j.contains(k); };
  auto field = [&](const char* k) { return path + "." + k; };

  // Where.
  const int n_where = has("point") + has("polygon") + has("stroke");
  if (n_where == 0) rd.fail(path, "needs one of \"point\", \"polygon\", \"stroke\" (got none)");
  if (n_where > 1)
    rd.fail(path, "needs exactly one of \"point\", \"polygon\", \"stroke\" (got " +
                      std::to_string(n_where) + ")");
  if (has("point")) {
    item.where.kind = ConstraintRegion::Kind::disk;
    item.where.points = {rd.point_in_image(j["point"], field("point"))};
    if (!has("radius")) rd.fail(field("radius"), "missing (a \"point\" needs a \"radius\")");
    item.where.radius = rd.positive(j["radius"], field("radius"));
  } else if (has("polygon")) {
    item.where.kind = ConstraintRegion::Kind::polygon;
    item.where.points = rd.points(j["polygon"], field("polygon"));
    check_polygon(rd, item.where.points, field("polygon"));
  } else {
    item.where.kind = ConstraintRegion::Kind::stroke;
    item.where.points = rd.points(j["stroke"], field("stroke"));
    const auto& s = item.where.points;
    if (s.size() < 2)
      rd.fail(field("stroke"),
              "a stroke needs at least 2 points (got " + std::to_string(s.size()) + ")");
    for (size_t i = 1; i < s.size(); ++i)
      if (s[i] == s[i - 1])
        rd.fail(index_path(field("stroke"), i), "repeats the previous point " + fmt(s[i]));
    if (!has("width")) rd.fail(field("width"), "missing (a \"stroke\" needs a \"width\")");
    item.where.width = rd.positive(j["width"], field("width"));
  }
  if (has("radius") && item.where.kind != ConstraintRegion::Kind::disk)
    rd.fail(field("radius"), "only allowed with \"point\"");
  if (has("width") && item.where.kind != ConstraintRegion::Kind::stroke)
    rd.fail(field("width"), "only allowed with \"stroke\"");

  // What.
  const int n_what = has("stretch") + has("scale") + has("frame");
  if (n_what == 0) rd.fail(path, "needs one of \"stretch\", \"scale\", \"frame\" (got none)");
  if (n_what > 1) {
    std::string got;
    for (const char* k : {"stretch", "scale", "frame"})
      if (has(k)) got += std::string(got.empty() ? "" : " and ") + "\"" + k + "\"";
    rd.fail(path, "needs exactly one of \"stretch\", \"scale\", \"frame\" (got " + got + ")");
  }
  if (has("stretch")) {
    item.form = ConstraintItem::Form::stretch;
    item.stretch = rd.mat2_rows(j["stretch"], field("stretch"));
    const double det = item.stretch.determinant();
    if (!(det > 0.0)) rd.fail(field("stretch"), "determinant must be > 0 (got " + fmt(det) + ")");
  } else if (has("frame")) {
    item.form = ConstraintItem::Form::frame;
    // [[vx, vy], [wx, wy]] lists the vectors: they are the columns.
    item.frame = rd.mat2_rows(j["frame"], field("frame")).transpose();
    const double det = item.frame.determinant();
    if (!(det > 0.0)) rd.fail(field("frame"), "determinant must be > 0 (got " + fmt(det) + ")");
    item.stretch = item.frame.inverse();
  } else {
    item.form = ConstraintItem::Form::scale;
    const std::string sp = field("scale");
    const Vec2 s = rd.vec2(j["scale"], sp);
    for (int i = 0; i < 2; ++i)
      if (!(s[i] > 0.0)) rd.fail(index_path(sp, i), "must be > 0 (got " + fmt(s[i]) + ")");
    item.scale = s;
    if (has("angle_deg")) item.angle_deg = rd.number(j["angle_deg"], field("angle_deg"));
    if (has("shear")) item.shear = rd.number(j["shear"], field("shear"));
    if (has("scale_end")) {
      if (item.where.kind != ConstraintRegion::Kind::stroke)
        rd.fail(field("scale_end"), "only allowed with \"stroke\"");
      const std::string ep = field("scale_end");
      const Vec2 e = rd.vec2(j["scale_end"], ep);
      for (int i = 0; i < 2; ++i)
        if (!(e[i] > 0.0)) rd.fail(index_path(ep, i), "must be > 0 (got " + fmt(e[i]) + ")");
      item.has_scale_end = true;
      item.scale_end = e;
    }
    item.stretch = item_stretch(item, 0.0);
  }
  if (item.form != ConstraintItem::Form::scale)
    for (const char* k : {"angle_deg", "shear", "scale_end"})
      if (has(k)) rd.fail(field(k), "only allowed with \"scale\"");

  if (has("pins")) item.pins = rd.points(j["pins"], field("pins"));
  return item;
}

void check_pins(const Reader& rd, const ConstraintSet& set,
                const std::vector<std::string>& labels) {
  for (size_t k = 0; k < set.items.size(); ++k) {
    const ConstraintItem& item = set.items[k];
    std::vector<size_t> inside;
    for (size_t i = 0; i < set.pins.size(); ++i)
      if (region_contains(item.where, set.pins[i])) inside.push_back(i);
    if (inside.size() < 2) continue;
    const std::vector<double> arc = item.where.kind == ConstraintRegion::Kind::stroke
                                        ? arc_lengths(item.where.points)
                                        : std::vector<double>{};
    for (size_t a = 0; a < inside.size(); ++a)
      for (size_t b = a + 1; b < inside.size(); ++b) {
        const Vec2& p = set.pins[inside[a]];
        const Vec2& q = set.pins[inside[b]];
        const Mat2 S = 0.5 * (stretch_at_point(item, arc, p) + stretch_at_point(item, arc, q));
        const Vec2 d = q - p;
        const double ratio = (S * d).norm() / d.norm();
        if (std::abs(ratio - 1.0) > 0.01)
          rd.fail(labels[inside[b]], fmt(q) + " contradicts " + labels[inside[a]] + " " + fmt(p) +
                                         ": both lie in constraints[" + std::to_string(k) +
                                         "], whose stretch changes their distance by a factor " +
                                         fmt(ratio) +
                                         " (more than 1%), so they cannot both stay in place");
      }
  }
}

// ---------------------------------------------------------------------------
// JSON writing

Json vec_json(const Vec2& v) {
  return Json::array({v.x(), v.y()});
}

Json points_json(const std::vector<Vec2>& pts) {
  Json a = Json::array();
  for (const Vec2& p : pts) a.push_back(vec_json(p));
  return a;
}

Json rows_json(const Mat2& M) {
  return Json::array({Json::array({M(0, 0), M(0, 1)}), Json::array({M(1, 0), M(1, 1)})});
}

// Finds where and why a JSON text fails to parse: "malformed JSON at line L,
// column C (in <path>): <reason>". A SAX pass keeps the path of the value being
// read, so that a number overflow (1e999) names its field.
class JsonErrorLocator : public nlohmann::json_sax<Json> {
 public:
  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override { return open(false); }
  bool key(string_t& k) override {
    frames_.back().key = k;
    return true;
  }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(true); }
  bool end_array() override { return close(); }
  bool parse_error(std::size_t position, const std::string& last_token,
                   const nlohmann::detail::exception& ex) override {
    position_ = position;
    overflow_ = ex.id == 406;  // a number literal out of the double range
    token_ = last_token;
    reason_ = ex.what();
    const size_t colon = reason_.find(": ");
    const size_t bracket = reason_.find("] ");
    if (reason_.rfind("[json.exception.parse_error", 0) == 0 && colon != std::string::npos)
      reason_ = reason_.substr(colon + 2);
    else if (bracket != std::string::npos)
      reason_ = reason_.substr(bracket + 2);
    path_ = path();
    return false;
  }

  size_t position() const { return position_; }
  const std::string& reason() const { return reason_; }
  const std::string& error_path() const { return path_; }
  bool overflow() const { return overflow_; }
  const std::string& token() const { return token_; }

 private:
  struct Frame {
    bool array = false;
    size_t index = 0;
    std::string key;
  };
  bool value() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
    return true;
  }
  bool open(bool array) {
    frames_.push_back({array, 0, ""});
    return true;
  }
  bool close() {
    frames_.pop_back();
    return value();
  }
  std::string path() const {
    std::string p;
    for (const Frame& f : frames_) {
      if (f.array)
        p += "[" + std::to_string(f.index) + "]";
      else if (!f.key.empty())
        p += (p.empty() ? "" : ".") + f.key;
    }
    return p;
  }

  std::vector<Frame> frames_;
  size_t position_ = 0;
  std::string reason_ = "cannot parse";
  std::string path_;
  bool overflow_ = false;
  std::string token_;
};

std::string locate_json_error(const std::string& text) {
  JsonErrorLocator locator;
  Json::sax_parse(text, &locator);
  // `position` counts the characters read; the offending one is the last of them.
  const size_t end = std::min(locator.position() > 0 ? locator.position() - 1 : 0, text.size());
  size_t line = 1, column = 1;
  for (size_t i = 0; i < end; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  const std::string at = "line " + std::to_string(line) + ", column " + std::to_string(column);
  if (locator.overflow())
    return (locator.error_path().empty() ? "number" : locator.error_path()) +
           ": must be finite (got " + locator.token() + " at " + at + ", out of range)";
  std::string where = "malformed JSON at " + at;
  if (!locator.error_path().empty()) where += " (in " + locator.error_path() + ")";
  return where + ": " + locator.reason();
}

}  // namespace

Mat2 stretch_from_scale(const Vec2& scale, double angle_deg, double shear) {
  Mat2 U;
  U << scale.x(), shear, 0.0, scale.y();
  return rotate_stretch(U, angle_deg * kPi / 180.0);
}

Mat2 item_stretch(const ConstraintItem& item, double t) {
  switch (item.form) {
    case ConstraintItem::Form::stretch:
      return item.stretch;
    case ConstraintItem::Form::frame:
      return item.frame.inverse();
    case ConstraintItem::Form::scale: {
      Vec2 s = item.scale;
      if (item.has_scale_end && item.where.kind == ConstraintRegion::Kind::stroke) {
        const double u = std::clamp(t, 0.0, 1.0);
        s = (1.0 - u) * item.scale + u * item.scale_end;
      }
      return stretch_from_scale(s, item.angle_deg, item.shear);
    }
  }
  return item.stretch;
}

ConstraintSet parse_constraints(const std::string& json_text, const std::string& source,
                                double image_width, double image_height) {
  if (!(std::isfinite(image_width) && std::isfinite(image_height) && image_width > 0 &&
        image_height > 0))
    throw InvalidInput(source + ": image size must be positive and finite (got " +
                       fmt(image_width) + " x " + fmt(image_height) + ")");
  Json root;
  try {
    root = Json::parse(json_text);
  } catch (const Json::exception&) {
    throw InvalidInput(source + ": " + locate_json_error(json_text));
  }
  Reader rd(source, image_width, image_height);
  if (!root.is_object())
    throw InvalidInput(source + ": the document must be a JSON object (got " +
                       Reader::type_name(root) + ")");
  rd.check_keys(root, "", {"version", "constraints", "pins", "border"});
  if (!root.contains("version")) rd.fail("version", "missing (must be 1)");
  {
    const Json& v = root["version"];
    if (!v.is_number() || v.get<double>() != 1.0)
      rd.fail("version",
              "must be 1 (got " + (v.is_number() ? fmt(v.get<double>()) : v.dump()) + ")");
  }
  ConstraintSet set;
  set.source = source;
  if (root.contains("border")) {
    const Json& b = root["border"];
    if (b.is_string() && b.get<std::string>() == "identity")
      set.border = ConstraintSet::Border::identity;
    else if (b.is_string() && b.get<std::string>() == "free")
      set.border = ConstraintSet::Border::free;
    else
      rd.fail("border", "must be \"identity\" or \"free\" (got " + b.dump() + ")");
  }
  if (!root.contains("constraints")) rd.fail("constraints", "missing (an array of items)");
  const Json& items = rd.array(root["constraints"], "constraints");
  for (size_t i = 0; i < items.size(); ++i)
    set.items.push_back(parse_item(rd, items[i], index_path("constraints", i)));

  // All pins, top level first, exact duplicates dropped.
  std::vector<std::string> labels;
  auto add_pin = [&](const Vec2& p, const std::string& label) {
    for (const Vec2& q : set.pins)
      if (q == p) return;
    set.pins.push_back(p);
    labels.push_back(label);
  };
  if (root.contains("pins")) {
    const std::vector<Vec2> top = rd.points(root["pins"], "pins");
    for (size_t i = 0; i < top.size(); ++i) add_pin(top[i], index_path("pins", i));
  }
  for (size_t k = 0; k < set.items.size(); ++k)
    for (size_t i = 0; i < set.items[k].pins.size(); ++i)
      add_pin(set.items[k].pins[i],
              index_path("constraints", k) + ".pins[" + std::to_string(i) + "]");
  check_pins(rd, set, labels);
  return set;
}

ConstraintSet read_constraints(const std::string& path, double image_width, double image_height) {
  return parse_constraints(read_file(path, "the constraints file"), path, image_width,
                           image_height);
}

std::string constraints_to_json(const ConstraintSet& set) {
  nlohmann::ordered_json root;
  root["version"] = 1;
  root["border"] = set.border == ConstraintSet::Border::identity ? "identity" : "free";
  // Top-level pins: the shortest prefix of set.pins after which the items' pins
  // (in item order, without those already listed) give back the rest in order,
  // so that parsing the output reproduces set.pins exactly.
  std::vector<Vec2> item_pins;
  for (const ConstraintItem& item : set.items)
    for (const Vec2& q : item.pins)
      if (std::find(item_pins.begin(), item_pins.end(), q) == item_pins.end())
        item_pins.push_back(q);
  std::vector<Vec2> top = set.pins;
  for (size_t k = 0; k <= set.pins.size(); ++k) {
    const std::vector<Vec2> prefix(set.pins.begin(), set.pins.begin() + k);
    std::vector<Vec2> rest;
    for (const Vec2& q : item_pins)
      if (std::find(prefix.begin(), prefix.end(), q) == prefix.end()) rest.push_back(q);
    if (std::equal(rest.begin(), rest.end(), set.pins.begin() + k, set.pins.end())) {
      top = prefix;
      break;
    }
  }
  if (!top.empty()) root["pins"] = points_json(top);
  root["constraints"] = nlohmann::ordered_json::array();
  for (const ConstraintItem& item : set.items) {
    nlohmann::ordered_json j;
    switch (item.where.kind) {
      case ConstraintRegion::Kind::disk:
        j["point"] = vec_json(item.where.points.at(0));
        j["radius"] = item.where.radius;
        break;
      case ConstraintRegion::Kind::polygon:
        j["polygon"] = points_json(item.where.points);
        break;
      case ConstraintRegion::Kind::stroke:
        j["stroke"] = points_json(item.where.points);
        j["width"] = item.where.width;
        break;
    }
    switch (item.form) {
      case ConstraintItem::Form::stretch:
        j["stretch"] = rows_json(item.stretch);
        break;
      case ConstraintItem::Form::frame:
        j["frame"] = rows_json(item.frame.transpose());
        break;
      case ConstraintItem::Form::scale:
        j["scale"] = vec_json(item.scale);
        if (item.angle_deg != 0.0) j["angle_deg"] = item.angle_deg;
        if (item.shear != 0.0) j["shear"] = item.shear;
        if (item.has_scale_end) j["scale_end"] = vec_json(item.scale_end);
        break;
    }
    if (!item.pins.empty()) j["pins"] = points_json(item.pins);
    root["constraints"].push_back(std::move(j));
  }
  return root.dump(2) + "\n";
}

std::vector<std::vector<Vec2>> item_outlines(const ConstraintItem& item, double image_width,
                                             double image_height) {
  std::vector<Loop> loops = region_curves(item.where);
  if (item.where.kind == ConstraintRegion::Kind::stroke) loops = region_boundary(loops.at(0));
  std::vector<Loop> out;
  for (const Loop& l : loops) {
    Loop c = clip_to_rect(l, image_width, image_height);
    if (!c.empty()) out.push_back(std::move(c));
  }
  return out;
}

std::vector<std::vector<Vec2>> constraint_outlines(const ConstraintSet& set, double image_width,
                                                   double image_height) {
  std::vector<Loop> out;
  for (const ConstraintItem& item : set.items)
    for (Loop& l : item_outlines(item, image_width, image_height)) out.push_back(std::move(l));
  return out;
}

FaceStretch assign_constraints(const TriMesh& mesh, const ConstraintSet& set, double image_width,
                               double image_height) {
  if (!(std::isfinite(image_width) && std::isfinite(image_height) && image_width > 0 &&
        image_height > 0))
    throw InvalidInput("assign_constraints: image size must be positive and finite (got " +
                       fmt(image_width) + " x " + fmt(image_height) + ")");
  if (mesh.num_vertices() == 0 || mesh.V.cols() < 2)
    throw InvalidInput("assign_constraints: the mesh has no vertices");
  const int nf = mesh.num_faces();
  std::vector<Vec2> centroid(nf);
  for (int f = 0; f < nf; ++f) {
    Vec2 c = Vec2::Zero();
    for (int i = 0; i < 3; ++i) c += mesh.V.row(mesh.F(f, i)).head<2>().transpose();
    centroid[f] = c / 3.0;
  }
  std::vector<int> owner(nf, -2);  // -2: unconstrained, -1: border, k: item
  std::vector<Mat2> S(nf, Mat2::Identity());
  if (set.border == ConstraintSet::Border::identity) {
    const double tol = 1e-9 * std::max(image_width, image_height);
    for (int f = 0; f < nf; ++f)
      for (int i = 0; i < 3; ++i) {
        const double x = mesh.V(mesh.F(f, i), 0), y = mesh.V(mesh.F(f, i), 1);
        if (std::abs(x) <= tol || std::abs(y) <= tol || std::abs(x - image_width) <= tol ||
            std::abs(y - image_height) <= tol)
          owner[f] = -1;
      }
  }
  for (size_t k = 0; k < set.items.size(); ++k) {
    const ConstraintItem& item = set.items[k];
    const std::vector<Loop> curves = region_curves(item.where);
    Eigen::AlignedBox2d box;
    for (const Loop& l : curves)
      for (const Vec2& p : l) box.extend(p);
    const bool stroke = item.where.kind == ConstraintRegion::Kind::stroke;
    const std::vector<double> arc = stroke ? arc_lengths(item.where.points) : std::vector<double>{};
    const Mat2 constant = item_stretch(item, 0.0);
    for (int f = 0; f < nf; ++f) {
      const Vec2& c = centroid[f];
      if (!box.contains(c)) continue;
      int w = 0;
      for (const Loop& l : curves) w += winding_number(l, c);
      if (w == 0) continue;
      owner[f] = static_cast<int>(k);
      S[f] = stroke ? stretch_at_point(item, arc, c) : constant;
    }
  }
  FaceStretch out;
  for (int f = 0; f < nf; ++f) {
    if (owner[f] == -2) continue;
    out.faces.push_back(f);
    out.stretch.push_back(S[f]);
    out.item.push_back(owner[f]);
  }
  for (size_t i = 0; i < set.pins.size(); ++i) {
    const Vec2& p = set.pins[i];
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      const double d = (mesh.V.row(v).head<2>().transpose() - p).squaredNorm();
      if (d < best_d) {
        best_d = d;
        best = v;
      }
    }
    if (!(std::sqrt(best_d) <= 0.5))
      throw InvalidInput("assign_constraints: " + set.source + ": pins[" + std::to_string(i) +
                         "] " + fmt(p) + " has no mesh vertex within 0.5 px (nearest at " +
                         fmt(std::sqrt(best_d)) + " px); triangulate with the pins as points");
    out.pin_vertex.push_back(best);
  }
  return out;
}

}  // namespace framefield
