#pragma once
/// \file tri_mesh.h
/// Triangle mesh with edge/face adjacency, per-face orthonormal bases and the
/// transport angle across every interior edge (DESIGN §3, docs/conventions.md).

#include <functional>
#include <string>

#include "framefield/core/types.h"

namespace framefield {

/// A validated, edge-manifold, consistently oriented triangle mesh.
///
/// Edge `i` of face `f` runs from `F(f, i)` to `F(f, (i + 1) % 3)`.
/// Per-face basis: `B1` = normalised first edge, `B2` = `N x B1`.
/// Transport: for interior edge `e` with faces `f0 = EF(e, 0)` and `f1 = EF(e, 1)`,
/// a tangent vector at angle `a` in the basis of `f1` is, unfolded onto `f0`, at
/// angle `a + transport(e)` in the basis of `f0`. This is the only sign convention
/// used in the library.
struct TriMesh {
  MatXd V;  ///< #V x 3 vertex positions
  MatXi F;  ///< #F x 3 vertex ids, counter-clockwise seen from outside

  MatXi EV;  ///< #E x 2 vertex ids; oriented as edge of face EF(e, 0)
  MatXi EF;  ///< #E x 2 face ids; EF(e, 1) = -1 on the boundary
  MatXi FE;  ///< #F x 3 edge id of edge i of face f
  MatXi TT;  ///< #F x 3 face across edge i of face f, -1 on the boundary

  MatXd N;           ///< #F x 3 unit normals
  VecXd area;        ///< #F triangle areas
  MatXd B1;          ///< #F x 3 first basis vector of each face
  MatXd B2;          ///< #F x 3 second basis vector (N x B1)
  VecXd transport;   ///< #E transport angle, in (-pi, pi]; 0 on boundary edges
  VecXi boundary_vertex;  ///< #V 1 if the vertex lies on a boundary edge, else 0

  int num_vertices() const { return static_cast<int>(V.rows()); }
  int num_faces() const { return static_cast<int>(F.rows()); }
  int num_edges() const { return static_cast<int>(EV.rows()); }
  bool is_boundary_edge(int e) const { return EF(e, 1) < 0; }

  /// Total surface area.
  double total_area() const { return area.sum(); }
  /// Length of the bounding-box diagonal.
  double bbox_diagonal() const;

  /// Coordinates of a 3D vector in the basis of face `f` (its tangent part).
  Vec2 to_local(int f, const Vec3& v) const;
  /// The 3D tangent vector with coordinates `c` in the basis of face `f`.
  Vec3 to_world(int f, const Vec2& c) const;
  /// Rest edge matrix of face `f` in its own basis: columns p1 - p0 and p2 - p0.
  Mat2 local_edges(int f) const;
  /// Index (0, 1 or 2) of edge `e` within face `f`; -1 if `e` is not an edge of `f`.
  int edge_index_in_face(int f, int e) const;
};

/// How make_tri_mesh names faces and vertices in its messages, for callers whose own
/// numbering differs (a file whose polygons were split, with line numbers): each function
/// gets an index and returns its name, e.g. "face 12 (line 40)". An empty function gives
/// "face 12" or "vertex 7".
struct ElementNames {
  std::function<std::string(int)> face;
  std::function<std::string(int)> vertex;
};

/// Builds a TriMesh from vertex positions and faces and validates it.
///
/// \param V #V x 3 positions (a #V x 2 matrix is accepted and given z = 0).
/// \param F #F x 3 vertex indices.
/// \param name the name of the input used in error messages (a file name, say).
/// \param names how faces and vertices are named in error messages.
/// \throw InvalidInput on wrong shapes, non-finite coordinates, indices out of
///   range, a face that repeats a vertex, a zero-area face, an edge shared by more
///   than two faces, inconsistent orientation, or a non-manifold vertex. The
///   message names the first offending face or vertex.
TriMesh make_tri_mesh(const MatXd& V, const MatXi& F, const std::string& name = "mesh",
                      const ElementNames& names = {});

/// Recomputes normals, areas, bases and transport after `V` changed (same F).
/// \throw InvalidInput if a face became degenerate.
void update_geometry(TriMesh& mesh, const std::string& name = "mesh");

/// Rotates the basis (B1, B2) of every face in its own plane by `angles(f)`
/// (counter-clockwise about N) and recomputes `transport`. Afterwards B1 is no
/// longer the first edge; everything else (N, areas, connectivity) is unchanged.
/// Quantities stored in face bases (cross angles, tensors) must be re-expressed
/// by the caller. Used to test that results do not depend on the choice of bases.
/// \param angles #F rotation angles in radians.
/// \throw InvalidInput if `angles` does not have #F entries or one is not finite.
void rotate_face_bases(TriMesh& mesh, const VecXd& angles);

/// Number of connected components (through shared edges).
int count_components(const TriMesh& mesh);

/// Euler characteristic V - E + F.
int euler_characteristic(const TriMesh& mesh);

/// Number of boundary loops.
int count_boundary_loops(const TriMesh& mesh);

}  // namespace framefield
