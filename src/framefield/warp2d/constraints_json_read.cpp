// Reading the 2D constraints file (JSON, version 1): every field checked, with messages
// "<source>: <path>: <problem>" (constraints.h); a malformed document is located by
// core/json_error.h.

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "framefield/core/error.h"
#include "framefield/core/file_io.h"
#include "framefield/core/json_error.h"
#include "framefield/warp2d/constraints.h"
#include "framefield/warp2d/detail/constraint_items.h"
#include "framefield/warp2d/region_geometry.h"

namespace framefield {
namespace {

using Json = nlohmann::json;
using detail::arc_lengths;
using detail::fmt;
using detail::fmt_bound;
using detail::index_path;
using detail::outlines_of;
using detail::region_contains;
using detail::Singular;
using detail::singular_values;
using detail::stretch_at_point;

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

}  // namespace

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
    throw InvalidInput(source + ": " + describe_json_error(json_text));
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

}  // namespace framefield
