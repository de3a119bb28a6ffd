#pragma once
/// \file region_geometry.h
/// Planar geometry of the constraint regions (image/constraints.h): polygonised
/// disks and strokes, the boundary of a stroke's union of capsules, clipping to the
/// image, and the two spatial indexes that keep every test near-linear in the
/// number of outline edges (a uniform grid for segment pairs, strips for winding
/// numbers). Pixel coordinates (x right, y down); "counter-clockwise" means in
/// (x, y) taken as plain math coordinates. Nothing here validates its input: the
/// constraints parser does.

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "framefield/core/types.h"

namespace framefield {

using Loop = std::vector<Vec2>;  ///< a closed polygon: the last point connects to the first

/// Maximum distance (px) of a polygonised arc from its circle.
constexpr double kOutlineDeviation = 0.5;
constexpr int kMinArcSegments = 8;    ///< per full circle
constexpr int kMaxArcSegments = 512;  ///< per full circle

/// cross(a, b) = a.x b.y - a.y b.x.
double cross2(const Vec2& a, const Vec2& b);

/// Twice the signed area of (a, b, c): > 0 when counter-clockwise.
double orient(const Vec2& a, const Vec2& b, const Vec2& c);

/// The closed segments [a, b] and [c, d] share at least one point.
bool segments_intersect(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d);

/// Distance from p to the segment [a, b]; `param` gets the clamped parameter of
/// the projection (0 at a, 1 at b).
double segment_distance(const Vec2& a, const Vec2& b, const Vec2& p, double* param = nullptr);

/// Winding number of a closed polyline around p (0 outside); O(#loop).
int winding_number(const Loop& loop, const Vec2& p);

/// p lies inside the polygon or on its boundary; O(#poly).
bool inside_polygon_or_on(const Loop& poly, const Vec2& p);

/// Number of segments of a full circle of radius r for the outline deviation, in
/// [kMinArcSegments, kMaxArcSegments] for every r (also huge, infinite or NaN).
int circle_segments(double r);

/// A regular polygon inscribed in the circle (centre c, radius r), counter-
/// clockwise, with circle_segments(r) vertices.
Loop disk_polygon(const Vec2& c, double r);

/// The closed curve around a stroke (polyline `points`, >= 2 distinct consecutive
/// points) at distance r: the right offset forwards, the end cap, the left offset
/// backwards, the start cap, with round outer joins. It is the sum of counter-
/// clockwise pieces, so its winding number is > 0 exactly on the union of the
/// capsules (and 0 outside); it crosses itself where the stroke bends sharply.
Loop stroke_curve(const std::vector<Vec2>& points, double r);

/// How region_boundary() ended.
enum class BoundaryStatus {
  ok,
  too_complex,  ///< more candidate pairs or crossings than allowed
  unresolved,   ///< the pieces do not chain into closed loops (degenerate overlaps)
};

/// The boundary of the region {winding(curve) != 0}: the curve is split at its
/// self-intersections and the pieces with the region on one side only are chained
/// into loops. O((n + k) log n) for n edges and k crossings, except for many edges
/// crowding one small spot (see segment_candidate_pairs). It returns nothing, with
/// `*status` saying why, if the curve has more than `max_pairs` candidate pairs or
/// more than `max_crossings` crossings (stopping early), or if chaining fails.
std::vector<Loop> region_boundary(const Loop& curve, size_t max_pairs, size_t max_crossings,
                                  BoundaryStatus* status);

/// Douglas-Peucker simplification of an open polyline: the end points are kept
/// and every dropped point lies within `tolerance` of the result (so the union of
/// a stroke's capsules moves by at most `tolerance`). Consecutive points of the
/// result are distinct if those of the input are.
std::vector<Vec2> simplify_polyline(const std::vector<Vec2>& points, double tolerance);

/// Sutherland-Hodgman clipping of a closed polygon to [0, w] x [0, h]. The result
/// describes the intersection region (it may run along the rectangle); empty if
/// that has no area.
Loop clip_to_rect(const Loop& poly, double w, double h);

/// Pairs (i, j), i < j, of the segments [a[k], b[k]] that may intersect, sorted and
/// without repeats: every segment is entered into the cells of a uniform grid
/// (about two cells per segment over their bounding box) that it passes through,
/// and two segments are a candidate pair if they share a cell. Every pair of
/// segments that share a point is listed. The cost is linear in the number of
/// segments plus the number of pairs listed, which is near-linear unless many
/// segments crowd into one cell (a fan of edges meeting at a point). With more
/// than `max_pairs` pairs (counted with repeats) it stops early, sets `*overflow`
/// (if given) and returns nothing.
std::vector<std::pair<int, int>> segment_candidate_pairs(const std::vector<Vec2>& a,
                                                         const std::vector<Vec2>& b,
                                                         size_t max_pairs = SIZE_MAX,
                                                         bool* overflow = nullptr);

/// The first pair (i, j), i < j, in lexicographic order, of non-adjacent edges of
/// a closed polygon that share a point; false if there is none. Edge i runs from
/// poly[i] to poly[(i + 1) % n]. Near-linear (segment_candidate_pairs).
bool first_self_intersection(const Loop& poly, size_t* i, size_t* j);

/// Winding numbers of many points with respect to a fixed set of closed loops.
/// The edges are sorted into strips across the longer side of their bounding box,
/// so a query only tests the edges that share the point's strip: near-linear in
/// the number of edges for building and about constant per query for outlines
/// that do not double back along the strips.
class WindingIndex {
 public:
  explicit WindingIndex(const std::vector<Loop>& loops);

  /// Sum over the loops of their winding number around p; the same value as
  /// summing winding_number() over the loops.
  int winding(const Vec2& p) const;

  /// Bounding box of every loop point.
  const Eigen::AlignedBox2d& box() const { return box_; }

 private:
  Vec2 to_local(const Vec2& p) const;  // swaps the axes (a rotation) for strips along x
  int strip_of(double y) const;

  Eigen::AlignedBox2d box_;
  bool rotated_ = false;
  std::vector<Vec2> a_, b_;  // edges in local coordinates
  double lo_ = 0.0, hi_ = 0.0, step_ = 1.0;
  int strips_ = 0;
  std::vector<std::vector<int>> strip_edges_;
};

}  // namespace framefield
