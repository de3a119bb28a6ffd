#pragma once
/// \file quad_mesh.h
/// A quad-dominant polygon mesh extracted from an integer-grid map, where every vertex
/// knows its place on the triangle mesh it came from (paper §7), and checks of it:
/// validity, irregular vertices, OBJ output.

#include <array>
#include <string>
#include <vector>

#include "framefield/core/types.h"

namespace framefield {

/// Where a quad vertex lies on the triangle mesh it was extracted from.
struct SurfacePoint {
  int face = -1;                    ///< triangle index
  Vec3 bary = Vec3(1.0, 0.0, 0.0);  ///< barycentric coordinates of corners 0, 1, 2 (sum 1)
};

struct QuadMesh {
  MatXd V;  ///< #QV x 3 positions on the input mesh
  /// Quads, counter-clockwise seen from outside (the orientation of the input mesh).
  std::vector<std::array<int, 4>> quads;
  /// Faces that are not quads (any other number of corners, or a quad repeating a vertex),
  /// same orientation. On a good map only boundary faces away from iso-lines land here.
  std::vector<std::vector<int>> polygons;
  std::vector<SurfacePoint> location;  ///< #QV place of every vertex on the input mesh
  MatXd uv;  ///< #QV x 2 UV of every vertex in the chart of location[i].face (grid units)

  int num_vertices() const { return static_cast<int>(V.rows()); }
  int num_faces() const { return static_cast<int>(quads.size() + polygons.size()); }
};

/// Positions of the quad vertices on another mesh with the same connectivity (paper §7:
/// quads extracted on the deformed mesh are mapped back to the original surface through
/// the barycentric coordinates of the same face).
/// \param V #V x 3 (or #V x 2) positions of the other mesh. \param F #F x 3 its faces.
/// \return #QV x 3 positions.
/// \throw InvalidInput if a location names a face outside F, F names a vertex outside V,
///   or V is not #V x 2 or #V x 3.
MatXd map_to_mesh(const QuadMesh& quads, const MatXd& V, const MatXi& F);

/// What check_quad_mesh() found.
struct QuadMeshCheck {
  int quads = 0;
  int non_quads = 0;       ///< polygons
  int interior_edges = 0;  ///< edges shared by two faces in opposite directions
  int boundary_edges = 0;  ///< edges of one face
  int non_manifold_edges =
      0;                     ///< a directed edge used twice: inconsistent orientation or > 2 faces
  int degenerate_faces = 0;  ///< faces repeating a vertex, or with a bad index
  int unreferenced_vertices = 0;  ///< vertices no face uses
  std::string first_problem;      ///< empty if valid()
  /// Pure quads, edge-manifold, consistently oriented, every vertex used.
  bool valid() const {
    return non_quads == 0 && non_manifold_edges == 0 && degenerate_faces == 0 &&
           unreferenced_vertices == 0;
  }
};

/// Checks a quad mesh: every face a quad, every edge shared by two faces in opposite
/// directions (or one face on the boundary), no face repeating a vertex, no unused vertex.
QuadMeshCheck check_quad_mesh(const QuadMesh& quads);

/// Interior vertices (not on a boundary edge) whose valence is not 4.
int count_irregular_vertices(const QuadMesh& quads);

/// Writes the quads, then the polygons, as OBJ (`v` and `f` lines, 17 significant digits),
/// through a temporary file and a rename (core/file_io.h), so it is never half-written.
/// \throw IoError if it cannot be written; InvalidInput if a face names a vertex out of
///   range or a position is not finite.
void write_quad_obj(const std::string& path, const QuadMesh& quads);

}  // namespace framefield
