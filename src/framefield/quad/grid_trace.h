#pragma once
/// \file grid_trace.h
/// Tracing one grid edge (a unit step along an iso-line) across triangles, vertices and
/// cut edges of an exact GridMap (docs/quad_extraction.md, "Tracing"). Internal to the
/// quad module.
///
/// Every decision is an exact integer comparison: the traced line is axis-parallel in the
/// chart of the current face, so orientation tests reduce to comparing coordinates, and a
/// crossing with an edge is compared with the target as a fraction of 128-bit integers.

#include "framefield/quad/grid_map.h"

namespace framefield {
namespace quad_detail {

/// Where a trace ended.
struct Landing {
  enum Kind {
    kFail,            ///< ran into an unusable (flipped or degenerate) face or lost its way
    kFace,            ///< the target, inside face `element`; `point` in its chart
    kEdge,            ///< the target, inside edge `element`; `point` in the chart of EF(e,0)
    kVertex,          ///< the target, at mesh vertex `element`
    kBoundaryEdge,    ///< stopped on boundary edge `element` before the target
    kBoundaryVertex,  ///< stopped at boundary vertex `element` before the target
  };
  Kind kind = kFail;
  int element = -1;
  int face = -1;    ///< face the trace arrived through
  int corner = -1;  ///< kVertex, kBoundaryVertex: local corner of the vertex in `face`
  int dir = 0;      ///< direction of travel (0..3) in the chart of `face`
  IPoint point;  ///< kFace, kEdge: the target; kBoundaryEdge: a point of the line (chart of `face`)
};

/// Traces from a point of face `face` (inside it or on its boundary, such that direction
/// `dir` enters the face or runs along one of its edges) along `dir` to `target`, given in
/// the chart of `face`. Gives up after `max_steps` faces.
Landing trace_grid_edge(const TriMesh& mesh, const GridMap& map, int face, int dir, IPoint target,
                        int max_steps);

/// True if grid direction `dir` (chart of `face`) lies in the half-open corner sector of
/// `face` at its corner `corner`: from the edge corner -> next (included) counter-clockwise
/// to the edge corner -> previous (excluded). `face` must be usable.
bool in_sector(const GridMap& map, int face, int corner, int dir);

/// True if `dir` points exactly along the edge corner -> previous of `face`.
bool along_prev_edge(const GridMap& map, int face, int corner, int dir);

/// True if `dir` points exactly along the edge corner -> next of `face`.
bool along_next_edge(const GridMap& map, int face, int corner, int dir);

}  // namespace quad_detail
}  // namespace framefield
