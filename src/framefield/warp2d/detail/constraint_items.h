#pragma once
/// \file constraint_items.h
/// Internal to warp2d: what one constraint item asks for and where, shared by the JSON reader
/// (constraints_json_read.cpp) and the face assignment (constraint_assignment.cpp): number
/// formatting for messages, singular values of a stretch, a stroke's arc lengths and its
/// local stretch, membership of a point in a region, and an item's clipped outlines.

#include <string>
#include <vector>

#include "framefield/core/types.h"
#include "framefield/warp2d/constraints.h"
#include "framefield/warp2d/region_geometry.h"

namespace framefield {
namespace detail {

/// A number with 10 significant digits, for messages.
std::string fmt(double v);
/// "(x, y)", for messages.
std::string fmt(const Vec2& p);
/// A bound of the file format: a power of ten as "1e6", "1e-6", else as fmt().
std::string fmt_bound(double v);
/// "path[i]".
std::string index_path(const std::string& path, size_t i);

/// Singular values of a 2 x 2 matrix, computed on the matrix scaled to entries <= 1 so that
/// nothing overflows for entries up to the double range; all 0 for a zero or non-finite one.
struct Singular {
  double max = 0.0, min = 0.0;
  double det_sign = 0.0;  ///< sign of the determinant
};
Singular singular_values(const Mat2& M);

/// Cumulative arc length at each point of a polyline (0 at the first).
std::vector<double> arc_lengths(const std::vector<Vec2>& pts);

/// The stretch of `item` at point p in image coordinates; strokes: rotated by the tangent of
/// the nearest segment, scale interpolated along `arc` (= arc_lengths of the stroke).
Mat2 stretch_at_point(const ConstraintItem& item, const std::vector<double>& arc, const Vec2& p);

/// Whether p lies in the region (borders included).
bool region_contains(const ConstraintRegion& where, const Vec2& p);

/// The outlines of an item clipped to the w x h image. For a stroke whose outline cannot be
/// made (too many points or crossings, or pieces that do not chain): nothing, and `problem`
/// says why (else it is cleared).
std::vector<Loop> outlines_of(const ConstraintItem& item, double w, double h, std::string* problem);

}  // namespace detail
}  // namespace framefield
