#pragma once
/// \file mesh_warp.h
/// The 2D frame-field warp (paper §3, §5, §6) applied to a user's own planar mesh
/// instead of an image: the same constraints file, the same stages (interpolate ->
/// deform) and the same per-item reports, but on the user's vertices and faces.
///
/// Coordinates are the mesh's own units and axes: x right, y UP (as in the mesh
/// file), unlike images (pixels, y down). The domain is the mesh's bounding box in
/// x and y: every defining point of the constraints file must lie in it. Angles
/// still go from +x towards +y, which is counter-clockwise here.
///
/// The mesh is kept: the same vertices (same order) and faces come out, moved.
/// Polygons are triangulated for the solve only (the readers' triangulation,
/// core/polygon_triangulation.h). Region outlines are not cut into the mesh: a file
/// face belongs to the item whose region covers the largest part of its area (9
/// equal-area samples per triangle; where items overlap, the later one owns a
/// sample), if that part is at least half the face; its stretch is the item's at
/// the face's centroid. Pins snap to the nearest vertex; the distance is reported.
/// Border modes act on the mesh's boundary (every loop, holes included): `fixed`
/// pins every boundary vertex, `fixed` and `identity` ask S = I on the faces that
/// touch the boundary unless an item owns them.

#include <string>
#include <vector>

#include "framefield/warp2d/frame_warp.h"

namespace framefield {

/// A planar polygon mesh as read from a file, with what is carried through.
struct PlanarMesh {
  MatXd V;                                ///< #V x 3 positions (mesh units, all z equal)
  std::vector<std::vector<int>> faces;    ///< file faces, corner vertex ids in order
  MatXd TC;                               ///< #TC x 2 texture coordinates, may be empty
  std::vector<std::vector<int>> face_tc;  ///< per face: tc id per corner, or empty
  MatXd N;                                ///< #N x 3 normals (OBJ vn, PLY/OFF per vertex), may be empty
  std::vector<std::vector<int>> face_n;   ///< per face: normal id per corner, or empty
  MatXd VC;  ///< #V x 3 or #V x 4 vertex colours (RGB[A] in [0, 1], MeshData::VC), may be empty
  std::string source;                     ///< file name used in messages
};

/// The constraints' domain: the mesh's bounding box in x and y.
struct MeshDomain {
  double x0 = 0.0, y0 = 0.0;         ///< lower corner (mesh units)
  double width = 0.0, height = 0.0;  ///< extent in x and y (> 0)
};

/// True for the extensions read_planar_mesh accepts (.obj, .off, .ply, any case).
bool is_mesh_path(const std::string& path);

/// Reads OBJ/OFF/PLY (core/mesh_io.h) and checks that the mesh is planar: every z
/// equal within 1e-9 of the x-y bounding-box diagonal.
/// \throw IoError (unreadable, malformed, a polygon that cannot be triangulated);
///   InvalidInput for a non-planar mesh (the message points to `framequad`), a
///   degenerate bounding box (all vertices on a line), or what make_tri_mesh refuses
///   (zero-area face, non-manifold, inconsistent orientation), naming the file.
PlanarMesh read_planar_mesh(const std::string& path);

/// The bounding box of a planar mesh. \throw InvalidInput if it has no area.
MeshDomain mesh_domain(const PlanarMesh& mesh);

/// Parses a constraints document whose coordinates are in the mesh's units: every
/// point is shifted by -(x0, y0) and the document parsed with parse_constraints for
/// a domain.width x domain.height rectangle, so the set is in domain coordinates
/// (relative to the lower corner), as solve_mesh_warp expects.
/// \throw InvalidInput as parse_constraints (a point outside the bounding box names
///   the box in mesh units); IoError if the file cannot be read (read_ variant).
ConstraintSet parse_mesh_constraints(const std::string& json_text, const std::string& source,
                                     const MeshDomain& domain);
ConstraintSet read_mesh_constraints(const std::string& path, const MeshDomain& domain);

/// A solved mesh warp.
struct MeshWarpSolution {
  MeshDomain domain;
  /// The solve on the triangulated mesh, in domain coordinates (vertex ids = the
  /// user's; `warp.width`/`height` = the domain's size).
  WarpSolution warp;
  PlanarMesh deformed;           ///< the user's mesh, moved (mesh units, z kept)
  std::vector<int> face_item;    ///< per file face: owning item, -1 none, -2 the kept border
  std::vector<double> coverage;  ///< per file face: fraction of its area the owner covers
  /// Per pin of the set: the user's vertex it snapped to (MeshSolve::refined: the user's
  /// vertex the pin's vertex of the refinement is, or -1 if it is a new one).
  std::vector<int> pin_vertex;
  std::vector<double> pin_snap;  ///< per pin: distance to its vertex (mesh units; refined: 0 inside)
  /// MeshSolve::refined: per user vertex, its vertex in warp.mesh; empty otherwise.
  std::vector<int> refined_vertex;
  int flipped_faces = 0;         ///< file faces with an inverted triangle after the warp
  int boundary_loops = 0;
};

/// Where the warp is solved.
enum class MeshSolve {
  /// On the user's faces (polygons triangulated): regions by covered area, pins snapped to
  /// the nearest vertex. options.triangulate is not used.
  on_mesh,
  /// On a refined copy (framewarp --refine): refine_planar_mesh (triangulate.h) of the
  /// triangulated faces with the item outlines and the pins inside the mesh inserted, at
  /// options.triangulate's size (0: clamp(4 x triangles, 2000, 12000)) and minimum angle;
  /// the refined faces are owned as an image's (centroid in the outline) and the border
  /// modes act on its boundary (the same curve). The user's vertices are vertices of the
  /// refinement, so they move exactly with it; `face_item`/`coverage` are by the area of
  /// the refined triangles in each file face. For coarse meshes where a region covers few
  /// faces.
  refined,
};

/// Solves the warp of `mesh` (read_planar_mesh) for `constraints`
/// (parse_mesh_constraints on mesh_domain(mesh)). `warp.mesh` is the mesh solved on: the
/// triangulated file faces, or (refined) the refinement.
/// \throw InvalidInput (the mesh, as read_planar_mesh; refined: as refine_planar_mesh,
///   naming the file and --refine); SolverError as solve_warp.
MeshWarpSolution solve_mesh_warp(const PlanarMesh& mesh, const ConstraintSet& constraints,
                                 const WarpOptions& options = {},
                                 MeshSolve mode = MeshSolve::on_mesh);

/// Writes a polygon mesh by the extension of `path`, faces as polygons, with what the
/// mesh carries:
/// * .obj: `v x y z [r g b]` (colours as they are, alpha dropped), `vt` and `vn` with
///   their per-corner ids (`v/t/n`, `v//n`);
/// * .off: `[N][C]OFF`: per-vertex normals when every corner of a vertex has the same one,
///   colours r g b [a] as integers 0..255 when they are all multiples of 1/255, else as
///   numbers in [0, 1];
/// * .ply (ASCII): `nx ny nz` as for OFF, `red green blue [alpha]` as `uchar` when the
///   colours are multiples of 1/255, else as `float`.
/// \throw IoError, InvalidInput for an unknown extension or arrays of the wrong size.
void write_planar_mesh(const std::string& path, const PlanarMesh& mesh);

/// Writes the --stats JSON of a mesh warp: what write_warp_stats writes (without the
/// image canvas and resampling figures) plus `faces`, `boundary_loops`,
/// `flipped_faces`, per pin `pins` {vertex, snap_distance, error}. \throw IoError
void write_mesh_warp_stats(const std::string& path, const MeshWarpSolution& s, double io_seconds);

}  // namespace framefield
