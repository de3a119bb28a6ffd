#pragma once
/// \file grid_graph.h
/// The vertices of the quad graph of a GridMap and the edge ends leaving each, in
/// counter-clockwise order (docs/quad_extraction.md, "Grid points" and "Rings").
/// Internal to the quad module.
///
/// Ownership: a point belongs to the lowest-dimensional mesh element holding it (vertex,
/// else edge, else face), so a point on a cut is found once, in one chart: the chart of
/// EF(e,0) for an edge, of the first fan corner for a vertex.
/// Graph vertices are the integer UV points, plus on the boundary the points where an
/// iso-line enters the surface (crossings) and the corners of the boundary.

#include <vector>

#include "framefield/quad/grid_map.h"
#include "framefield/quad/grid_trace.h"
#include "framefield/quad/quad_mesh.h"

namespace framefield {
namespace quad_detail {

/// An edge end at a graph vertex.
struct Slot {
  enum Kind : int { kGrid, kForward, kBackward };
  int face = -1;    ///< kGrid: face the edge leaves into
  int corner = -1;  ///< kGrid at a mesh vertex: corner of that vertex in `face`
  int dir = -1;     ///< kGrid: direction (0..3) in the chart of `face`
  int dir0 = -1;    ///< kGrid: direction in the vertex's own chart
  /// kForward/kBackward: along the boundary with / against the mesh orientation.
  Kind kind = kGrid;
  int dest_vertex = -1;  ///< the other end, -1 if none
  int dest_slot = -1;
};

struct GraphVertex {
  enum Type : int { kInFace = 0, kOnEdge = 1, kAtVertex = 2, kCrossing = 3 };
  Type type = kInFace;
  int element = -1;  ///< face, edge or vertex
  IPoint p;          ///< the point (not kCrossing), in the element's chart
  bool integer = true;
  int axis = -1;  ///< kCrossing: the iso-line is coordinate `axis` = value (edge chart)
  int64_t value = 0;
  i128 num = 0, den = 1;    ///< kCrossing: the other coordinate, num / den
  std::vector<Slot> slots;  ///< counter-clockwise
};

/// What identifies a graph vertex: (type, element, x, y) with (x, y) the point in the
/// element's chart (kInFace, kOnEdge), (axis, value) of the iso-line (kCrossing), or
/// (0, 0) (kAtVertex).
struct GraphKey {
  int64_t type, element, x, y;
};

struct GridGraph {
  std::vector<GraphVertex> vertices;
  std::vector<int> vertex_node;  ///< #V graph vertex at each mesh vertex, -1 if none
  /// Graph vertices inside edge e: edge_nodes[edge_begin[e] .. edge_begin[e+1]), by key.
  std::vector<int> edge_begin, edge_nodes;
  /// Graph vertices inside face f: ids face_begin[f] .. face_begin[f+1] - 1, by key.
  std::vector<int> face_begin;
  /// #E: graph vertices inside each boundary edge, in order from EV(e,0) to EV(e,1).
  std::vector<std::vector<int>> boundary_points;

  /// The graph vertex with this key, -1 if none.
  int find(const GraphKey& key) const;
};

/// Finds every graph vertex with its slots. A boundary vertex whose UV corner angle differs
/// from 180 degrees by more than `corner_degrees` is a graph vertex too (it keeps the
/// corners of the boundary).
/// \throw InvalidInput if there are more than `max_points`.
GridGraph build_grid_graph(const TriMesh& mesh, const GridMap& map, long long max_points,
                           double corner_degrees);

/// The point a grid slot's trace must reach, in the chart of slot.face.
IPoint slot_target(const TriMesh& mesh, const GridMap& map, const GraphVertex& g, const Slot& s);

/// The graph vertex and slot where a trace landed (the slot pointing back along it), or
/// false if there is none.
bool resolve_landing(const TriMesh& mesh, const GridMap& map, const GridGraph& graph,
                     const Landing& landing, int& vertex, int& slot);

/// Where a graph vertex lies on the mesh, and its UV in that face's chart (grid units).
SurfacePoint locate(const TriMesh& mesh, const GridMap& map, const GraphVertex& g, Vec2& uv);

}  // namespace quad_detail
}  // namespace framefield
