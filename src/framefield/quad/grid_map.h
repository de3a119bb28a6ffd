#pragma once
/// \file grid_map.h
/// An integer-grid map prepared for exact quad extraction (docs/quad_extraction.md,
/// "Transitions" and "Snapping"): per-edge transitions derived by rounding and verified,
/// corner UVs snapped to fixed point so that every transition holds exactly, cone points
/// placed exactly, and the orientation of every UV triangle. Internal to the quad module
/// (used by extract_quads.cpp and its tests).

#include <string>
#include <vector>

#include "framefield/core/tri_mesh.h"
#include "framefield/quad/exact_grid.h"

namespace framefield {
namespace quad_detail {

/// One corner of a vertex's fan: face and local corner index (0..2).
struct FanCorner {
  int face;
  int corner;
};

struct GridMap {
  int64_t scale = 1;       ///< S: fixed-point units per grid unit (a power of two)
  std::vector<IPoint> uv;  ///< #F*3 snapped corner UVs, row 3f+k = corner k of face f
  /// #E, interior edges: chart of EF(e,1) -> chart of EF(e,0) (t in fixed point);
  /// identity on boundary edges.
  std::vector<ChartMap> transition;
  std::vector<int> orientation;  ///< #F: +1 counter-clockwise in UV, 0 degenerate, -1 flipped
  /// Fans: the corners of vertex v are fan[fan_begin[v] .. fan_begin[v+1]), counter-
  /// clockwise seen from outside; on a boundary vertex the first corner's edge
  /// v -> next is the boundary edge leaving v.
  std::vector<int> fan_begin;
  std::vector<FanCorner> fan;
  std::vector<int> cone;  ///< #V rotation k (0..3) of the holonomy around v; 0 on the boundary
  int flipped = 0;        ///< faces with orientation -1
  int degenerate = 0;     ///< faces with orientation 0
  int singular = 0;       ///< interior vertices with a non-zero holonomy rotation

  IPoint corner_uv(int f, int k) const { return uv[3 * f + k]; }
  bool usable(int f) const { return orientation[f] > 0; }
  /// The chart change from face `from` to its neighbour across edge `e`.
  ChartMap across(const TriMesh& mesh, int e, int from) const {
    return mesh.EF(e, 1) == from ? transition[e] : transition[e].inverse();
  }
};

/// Largest |uv| accepted (grid units); beyond it fixed point would lose the grid.
constexpr double kMaxGridCoordinate = 16777216.0;  // 2^24

/// Builds the exact map.
/// \param corner_uv #F*3 x 2 UVs, row 3f+k = corner k of face f (grid units: integer
///   iso-lines are the quad edges).
/// \param tolerance largest mismatch (grid units) accepted between the two sides of an
///   edge after its transition, and between a cone vertex and its exact cone point.
/// \throw InvalidInput naming the argument and the first bad row, edge or vertex: wrong
///   shape, non-finite or too large UVs, an edge whose sides no rotation by k*90 degrees
///   and integer translation maps onto each other within `tolerance`, a vertex whose
///   transitions compose to a pure translation, a cone vertex away from its cone point or
///   whose cone point is not an integer point.
GridMap make_grid_map(const TriMesh& mesh, const MatXd& corner_uv, double tolerance,
                      const std::string& what = "extract_quads");

}  // namespace quad_detail
}  // namespace framefield
