#include "framefield/warp2d/constraints.h"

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
#include "framefield/warp2d/region_geometry.h"

namespace framefield {
namespace {

using Json = nlohmann::json;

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

// A bound of the file format: a power of ten as "1e6", "1e-6", else as fmt().
std::string fmt_bound(double v) {
  const double e = std::round(std::log10(std::abs(v)));
  if (v != 0.0 && std::abs(e) >= 3 && std::abs(v) == std::pow(10.0, e))
    return std::string(v < 0 ? "-" : "") + "1e" + std::to_string(static_cast<int>(e));
  return fmt(v);
}

std::string index_path(const std::string& path, size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

// A disk or a stroke's half width beyond this covers the whole image from any
// point of it, so larger values are polygonised at this size (the outline is
// clipped to the image anyway), and no coordinate grows towards infinity.
double region_reach(double w, double h) {
  return 2.0 * std::hypot(w, h) + 1.0;
}

// The polygons whose winding number defines membership, before clipping.
std::vector<Loop> region_curves(const ConstraintRegion& where, double w, double h) {
  const double reach = region_reach(w, h);
  switch (where.kind) {
    case ConstraintRegion::Kind::disk:
      return {disk_polygon(where.points.at(0), std::min(where.radius, reach))};
    case ConstraintRegion::Kind::polygon:
      return {where.points};
    case ConstraintRegion::Kind::stroke:
      return {stroke_curve(simplify_polyline(where.points, kStrokeSimplification),
                           std::min(0.5 * where.width, reach))};
  }
  return {};
}

// Singular values of a 2 x 2 matrix, computed on the matrix scaled to entries
// <= 1 so that nothing overflows for entries up to the double range.
struct Singular {
  double max = 0.0, min = 0.0;
  double det_sign = 0.0;  // sign of the determinant
};

Singular singular_values(const Mat2& M) {
  Singular out;
  const double m = M.cwiseAbs().maxCoeff();
  if (!(m > 0.0) || !std::isfinite(m)) return out;
  const Mat2 N = M / m;
  const double a = N(0, 0), b = N(0, 1), c = N(1, 0), d = N(1, 1);
  const double big = 0.5 * (std::hypot(a + d, c - b) + std::hypot(a - d, b + c));
  const double det = a * d - b * c;
  out.det_sign = (det > 0) - (det < 0);
  out.max = big * m;
  out.min = big > 0.0 ? std::abs(det) / big * m : 0.0;
  return out;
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
      out.angle = std::atan2(d.y(), d.x());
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

// The clipped outlines of an item. For a stroke whose outline cannot be made
// (too many points or crossings, or pieces that do not chain), nothing, and
// `problem` says why.
std::vector<Loop> outlines_of(const ConstraintItem& item, double w, double h,
                              std::string* problem) {
  problem->clear();
  // Thinner than the triangulation resolves (it merges points closer than this):
  // no outline, and no face.
  const double thin = 1e-6 * std::max(w, h);
  if ((item.where.kind == ConstraintRegion::Kind::disk && item.where.radius < thin) ||
      (item.where.kind == ConstraintRegion::Kind::stroke && item.where.width < thin))
    return {};
  std::vector<Loop> loops = region_curves(item.where, w, h);
  if (item.where.kind == ConstraintRegion::Kind::stroke) {
    if (loops.at(0).size() > kMaxOutlinePoints) {
      *problem = "its outline needs " + std::to_string(loops[0].size()) + " points (at most " +
                 std::to_string(kMaxOutlinePoints) + "): use fewer sharp turns or a narrower width";
      return {};
    }
    BoundaryStatus status = BoundaryStatus::ok;
    loops = region_boundary(loops[0], kMaxOutlinePairs, kMaxOutlineCrossings, &status);
    if (status == BoundaryStatus::too_complex)
      *problem = "its outline crosses itself more than " + std::to_string(kMaxOutlineCrossings) +
                 " times (the stroke doubles back within its own width too often): use fewer "
                 "points, wider turns or a narrower width";
    else if (status == BoundaryStatus::unresolved)
      *problem =
          "its outline cannot be traced (its sides overlap in a degenerate way where the "
          "stroke turns sharply within its own width): use fewer points or a narrower width";
    if (!problem->empty()) return {};
  }
  std::vector<Loop> out;
  for (const Loop& l : loops) {
    Loop c = clip_to_rect(l, w, h);
    if (!c.empty()) out.push_back(std::move(c));
  }
  return out;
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

  // A scale factor: > 0 and within the stretch bounds.
  double factor(const Json& j, const std::string& path) const {
    const double v = positive(j, path);
    if (v < kMinStretch || v > kMaxStretch)
      fail(path, "must be in [" + fmt_bound(kMinStretch) + ", " + fmt_bound(kMaxStretch) +
                     "] (got " + fmt(v) + "): the solve cannot represent it");
    return v;
  }

  // A number with |v| <= limit.
  double bounded(const Json& j, const std::string& path, double limit) const {
    const double v = number(j, path);
    if (std::abs(v) > limit)
      fail(path,
           "must be in [" + fmt_bound(-limit) + ", " + fmt_bound(limit) + "] (got " + fmt(v) + ")");
    return v;
  }

  // An array of at most `limit` entries.
  const Json& array_of_at_most(const Json& j, const std::string& path, size_t limit,
                               const char* what) const {
    array(j, path);
    if (j.size() > limit)
      fail(path, "has " + std::to_string(j.size()) + " " + what + " (at most " +
                     std::to_string(limit) + ")");
    return j;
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
  }
  size_t i = 0, j = 0;
  if (first_self_intersection(poly, &i, &j))
    rd.fail(path, "is self-intersecting: edge " + std::to_string(i) + " " + fmt(poly[i]) + "-" +
                      fmt(poly[(i + 1) % n]) + " meets edge " + std::to_string(j) + " " +
                      fmt(poly[j]) + "-" + fmt(poly[(j + 1) % n]));
}

// The singular values of a stretch (or frame) within the bounds the solve can
// represent, and its condition number too.
void check_stretch_range(const Reader& rd, const Mat2& M, const std::string& path,
                         const char* what) {
  const Singular sv = singular_values(M);
  if (sv.min < kMinStretch || sv.max > kMaxStretch)
    rd.fail(path, std::string("the ") + what + "'s singular values must be in [" +
                      fmt_bound(kMinStretch) + ", " + fmt_bound(kMaxStretch) + "] (got " +
                      fmt(sv.max) + " and " + fmt(sv.min) + "): the solve cannot represent it");
  if (sv.max > kMaxStretchCondition * sv.min)
    rd.fail(path, std::string("the ") + what + " is too anisotropic: it stretches one direction " +
                      fmt(sv.max / sv.min) + " times more than another (at most " +
                      fmt_bound(kMaxStretchCondition) + ")");
}

// A 2 x 2 matrix of the file with a positive determinant (computed without
// overflow) and singular values in range.
void check_matrix(const Reader& rd, const Mat2& M, const std::string& path, const char* what) {
  const Singular sv = singular_values(M);
  if (!(sv.det_sign > 0.0)) {
    const double det = M.determinant();
    rd.fail(path,
            "determinant must be > 0 (got " + fmt(std::isfinite(det) ? det : sv.det_sign) + ")");
  }
  check_stretch_range(rd, M, path, what);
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
    rd.array_of_at_most(j["polygon"], field("polygon"), kMaxItemPoints, "vertices");
    item.where.points = rd.points(j["polygon"], field("polygon"));
    check_polygon(rd, item.where.points, field("polygon"));
  } else {
    item.where.kind = ConstraintRegion::Kind::stroke;
    rd.array_of_at_most(j["stroke"], field("stroke"), kMaxItemPoints, "points");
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
    check_matrix(rd, item.stretch, field("stretch"), "stretch");
  } else if (has("frame")) {
    item.form = ConstraintItem::Form::frame;
    // [[vx, vy], [wx, wy]] lists the vectors: they are the columns.
    item.frame = rd.mat2_rows(j["frame"], field("frame")).transpose();
    check_matrix(rd, item.frame, field("frame"), "frame");
    item.stretch = item.frame.inverse();
  } else {
    item.form = ConstraintItem::Form::scale;
    const std::string sp = field("scale");
    rd.vec2(j["scale"], sp);
    item.scale.x() = rd.factor(j["scale"][0], index_path(sp, 0));
    item.scale.y() = rd.factor(j["scale"][1], index_path(sp, 1));
    if (has("angle_deg"))
      item.angle_deg = rd.bounded(j["angle_deg"], field("angle_deg"), kMaxAngleDeg);
    if (has("shear")) item.shear = rd.bounded(j["shear"], field("shear"), kMaxStretch);
    if (has("scale_end")) {
      if (item.where.kind != ConstraintRegion::Kind::stroke)
        rd.fail(field("scale_end"), "only allowed with \"stroke\"");
      const std::string ep = field("scale_end");
      rd.vec2(j["scale_end"], ep);
      item.has_scale_end = true;
      item.scale_end.x() = rd.factor(j["scale_end"][0], index_path(ep, 0));
      item.scale_end.y() = rd.factor(j["scale_end"][1], index_path(ep, 1));
    }
    // The composed stretch (sampled along a stroke with scale_end): the shear can
    // make it more extreme than the scale factors.
    // At the start the shear (if any) or the scale is to blame, further along
    // the stroke the scale_end.
    for (int k = 0; k <= (item.has_scale_end ? 8 : 0); ++k)
      check_stretch_range(rd, item_stretch(item, k / 8.0),
                          k > 0               ? field("scale_end")
                          : item.shear != 0.0 ? field("shear")
                                              : sp,
                          "stretch");
    item.stretch = item_stretch(item, 0.0);
  }
  if (item.form != ConstraintItem::Form::scale)
    for (const char* k : {"angle_deg", "shear", "scale_end"})
      if (has(k)) rd.fail(field(k), "only allowed with \"scale\"");

  if (has("pins")) {
    rd.array_of_at_most(j["pins"], field("pins"), kMaxPins, "pins");
    item.pins = rd.points(j["pins"], field("pins"));
  }
  return item;
}

// The name of an item's "where" field, e.g. "constraints[3].stroke".
std::string where_path(const ConstraintSet& set, size_t k) {
  const char* names[] = {".point", ".polygon", ".stroke"};
  return index_path("constraints", k) + names[static_cast<int>(set.items[k].where.kind)];
}

// The outlines go into the triangulation as constrained edges, their crossings
// as vertices: their size and their crossings are bounded (see constraints.h).
void check_outlines(const Reader& rd, const ConstraintSet& set) {
  std::vector<Vec2> ea, eb;
  std::vector<int> owner;
  size_t total = 0;
  for (size_t k = 0; k < set.items.size(); ++k) {
    std::string problem;
    const std::vector<Loop> loops = outlines_of(set.items[k], rd.width(), rd.height(), &problem);
    if (!problem.empty()) rd.fail(where_path(set, k), problem);
    for (const Loop& l : loops) {
      total += l.size();
      if (total > kMaxOutlinePoints)
        rd.fail(where_path(set, k), "brings the number of outline points to " +
                                        std::to_string(total) + " (at most " +
                                        std::to_string(kMaxOutlinePoints) + " in all)");
      for (size_t i = 0; i < l.size(); ++i) {
        ea.push_back(l[i]);
        eb.push_back(l[(i + 1) % l.size()]);
        owner.push_back(static_cast<int>(k));
      }
    }
  }
  bool overflow = false;
  const auto pairs = segment_candidate_pairs(ea, eb, kMaxOutlinePairs, &overflow);
  if (overflow)
    rd.fail("constraints", "the item outlines lie too densely on top of each other (more than " +
                               std::to_string(kMaxOutlinePairs) + " pairs of nearby edges)");
  size_t crossings = 0;
  for (const auto& [i, j] : pairs) {
    if (owner[i] == owner[j]) continue;
    if (ea[i] == ea[j] || ea[i] == eb[j] || eb[i] == ea[j] || eb[i] == eb[j]) continue;
    if (!segments_intersect(ea[i], eb[i], ea[j], eb[j])) continue;
    if (++crossings > kMaxOutlineCrossings)
      rd.fail(where_path(set, static_cast<size_t>(std::max(owner[i], owner[j]))),
              "its outline brings the crossings between item outlines to more than " +
                  std::to_string(kMaxOutlineCrossings));
  }
}

void check_pins(const Reader& rd, const ConstraintSet& set,
                const std::vector<std::string>& labels) {
  for (size_t k = 0; k < set.items.size(); ++k) {
    const ConstraintItem& item = set.items[k];
    std::vector<size_t> inside;
    for (size_t i = 0; i < set.pins.size(); ++i)
      if (region_contains(item.where, set.pins[i])) inside.push_back(i);
    if (inside.size() < 2) continue;
    // A stretch within 1% of a rotation in every direction changes no distance by
    // more than 1%.
    if (item.where.kind != ConstraintRegion::Kind::stroke) {
      const Singular sv = singular_values(item.stretch);
      if (sv.min >= 0.99 && sv.max <= 1.01) continue;
    }
    const std::vector<double> arc = item.where.kind == ConstraintRegion::Kind::stroke
                                        ? arc_lengths(item.where.points)
                                        : std::vector<double>{};
    std::vector<Mat2> at(inside.size());
    for (size_t a = 0; a < inside.size(); ++a)
      at[a] = stretch_at_point(item, arc, set.pins[inside[a]]);
    for (size_t a = 0; a < inside.size(); ++a)
      for (size_t b = a + 1; b < inside.size(); ++b) {
        const Vec2& p = set.pins[inside[a]];
        const Vec2& q = set.pins[inside[b]];
        const Mat2 S = 0.5 * (at[a] + at[b]);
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
    else if (b.is_string() && b.get<std::string>() == "fixed")
      set.border = ConstraintSet::Border::fixed;
    else
      rd.fail("border", "must be \"fixed\", \"identity\" or \"free\" (got " + b.dump() + ")");
  }
  if (!root.contains("constraints")) rd.fail("constraints", "missing (an array of items)");
  const Json& items = rd.array_of_at_most(root["constraints"], "constraints", kMaxItems, "items");
  for (size_t i = 0; i < items.size(); ++i)
    set.items.push_back(parse_item(rd, items[i], index_path("constraints", i)));
  check_outlines(rd, set);

  // All pins, top level first, exact duplicates dropped.
  std::vector<std::string> labels;
  auto add_pin = [&](const Vec2& p, const std::string& label) {
    for (const Vec2& q : set.pins)
      if (q == p) return;
    if (set.pins.size() == kMaxPins)
      rd.fail(label, "is one pin too many (at most " + std::to_string(kMaxPins) +
                         " distinct pins in all)");
    set.pins.push_back(p);
    labels.push_back(label);
  };
  if (root.contains("pins")) {
    rd.array_of_at_most(root["pins"], "pins", kMaxPins, "pins");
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
  root["border"] = set.border == ConstraintSet::Border::fixed      ? "fixed"
                   : set.border == ConstraintSet::Border::identity ? "identity"
                                                                   : "free";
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
  std::string problem;
  std::vector<Loop> out = outlines_of(item, image_width, image_height, &problem);
  if (!problem.empty()) throw InvalidInput("item_outlines: the stroke: " + problem);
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
  FaceStretch out;
  if (set.border != ConstraintSet::Border::free) {
    const double tol = 1e-9 * std::max(image_width, image_height);
    std::vector<char> on_border(static_cast<size_t>(mesh.num_vertices()), 0);
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      const double x = mesh.V(v, 0), y = mesh.V(v, 1);
      on_border[static_cast<size_t>(v)] = std::abs(x) <= tol || std::abs(y) <= tol ||
                                          std::abs(x - image_width) <= tol ||
                                          std::abs(y - image_height) <= tol;
      if (on_border[static_cast<size_t>(v)] && set.border == ConstraintSet::Border::fixed)
        out.border_vertices.push_back(v);
    }
    for (int f = 0; f < nf; ++f)
      for (int i = 0; i < 3; ++i)
        if (on_border[static_cast<size_t>(mesh.F(f, i))]) owner[f] = -1;
  }
  for (size_t k = 0; k < set.items.size(); ++k) {
    const ConstraintItem& item = set.items[k];
    // The outlines the mesh was built on: no face straddles them.
    const WindingIndex curves(item_outlines(item, image_width, image_height));
    const Eigen::AlignedBox2d& box = curves.box();
    const bool stroke = item.where.kind == ConstraintRegion::Kind::stroke;
    const std::vector<double> arc = stroke ? arc_lengths(item.where.points) : std::vector<double>{};
    const Mat2 constant = item_stretch(item, 0.0);
    for (int f = 0; f < nf; ++f) {
      const Vec2& c = centroid[f];
      if (!box.contains(c)) continue;
      if (curves.winding(c) == 0) continue;
      owner[f] = static_cast<int>(k);
      S[f] = stroke ? stretch_at_point(item, arc, c) : constant;
    }
  }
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

namespace framefield {

Mat2 stretch_at(const ConstraintItem& item, const Vec2& p) {
  return stretch_at_point(item, arc_lengths(item.where.points), p);
}

bool item_contains(const ConstraintItem& item, const Vec2& p) {
  return region_contains(item.where, p);
}

}  // namespace framefield
