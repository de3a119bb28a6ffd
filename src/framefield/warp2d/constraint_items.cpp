// What one constraint item asks for and where (detail/constraint_items.h, constraints.h).

#include "framefield/warp2d/detail/constraint_items.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include "framefield/core/error.h"
#include "framefield/core/frame.h"

namespace framefield {
namespace detail {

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

namespace {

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

Mat2 rotate_stretch(const Mat2& S, double angle) {
  const Mat2 R = rotation(angle);
  return R * S * R.transpose();
}

}  // namespace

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

std::vector<double> arc_lengths(const std::vector<Vec2>& pts) {
  std::vector<double> arc(pts.size(), 0.0);
  for (size_t i = 1; i < pts.size(); ++i) arc[i] = arc[i - 1] + (pts[i] - pts[i - 1]).norm();
  return arc;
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

}  // namespace detail

using detail::fmt;
using detail::outlines_of;
using detail::rotate_stretch;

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

}  // namespace framefield
