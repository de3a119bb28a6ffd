#pragma once
/// \file polygon_triangulation.h
/// Splitting one polygon (a mesh file's face with more than three corners) into
/// triangles, in near-linear time on the polygons that real files hold. Used by the
/// mesh readers (mesh_io.h); it names no file, so the caller builds the message.
///
/// The polygon is projected to its best-fit plane (Newell normal) and must be simple
/// there, or weakly simple: corners may touch other corners or edges (a face with a
/// hole joined to its outline by a bridge), but no two edges may cross. A convex
/// polygon becomes a fan from corner 0; any other is ear-clipped, with a uniform grid
/// so that each ear test looks only at the corners near the ear. The crossing check
/// uses the same kind of grid. Both are O(n) for polygons whose edges are short
/// compared with the polygon. Shapes that defeat the grid (thousands of long edges
/// through one spot) are refused once a fixed amount of work is spent (about a second),
/// and the corner count is capped, so every polygon ends in bounded time.

#include <array>
#include <vector>

#include "framefield/core/types.h"

namespace framefield {

/// Faces with more corners than this are refused (PolygonTriangulation::Status::
/// too_many_corners).
constexpr int kMaxPolygonCorners = 100000;

/// The result of triangulate_polygon().
struct PolygonTriangulation {
  enum class Status {
    ok,                ///< `triangles` covers the polygon
    too_many_corners,    ///< more than kMaxPolygonCorners corners
    degenerate,        ///< zero area in the best-fit plane (all corners collinear, or a sliver)
    self_intersecting,  ///< edges `edge_a` and `edge_b` cross in the best-fit plane
    no_ear,             ///< ear clipping found no ear (overlapping or folded polygon)
    too_intricate,      ///< the work limit was reached (many long edges crowd together)
  };
  Status status = Status::ok;
  /// #P - 2 triangles as local corner ids (0 .. #P-1), counter-clockwise about the Newell
  /// normal; empty unless status is ok.
  std::vector<std::array<int, 3>> triangles;
  /// self_intersecting: two crossing edges; edge i joins corner i and corner (i + 1) % #P.
  int edge_a = -1, edge_b = -1;
  /// no_ear: how many triangles had been cut off when no ear was left.
  int triangles_done = 0;
};

/// Triangulates the polygon with corners P (in order, #P >= 3, finite).
/// Never throws for bad geometry: the status says what is wrong.
PolygonTriangulation triangulate_polygon(const std::vector<Vec3>& P);

}  // namespace framefield
