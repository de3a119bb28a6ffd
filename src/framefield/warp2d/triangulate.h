#pragma once
/// \file triangulate.h
/// Triangulating an image domain: CGAL constrained Delaunay triangulation refined
/// to a size bound and a minimum angle (Delaunay refinement, CGAL Mesh_2), with
/// constraint outlines as constrained edges and pins as vertices.

#include <vector>

#include "framefield/core/tri_mesh.h"

namespace framefield {

/// Options of triangulate_image().
struct TriangulateOptions {
  /// Wanted number of triangles, in [0, 5e6]; 0 means default_triangle_count(width, height).
  /// The result is within about 25% of it unless the outlines alone force more
  /// triangles (many short outline edges) or the image is too small for it.
  int target_triangles = 0;
  /// Minimum angle of the refinement, in degrees, in [0, 20.7]. It holds for every
  /// triangle except near input angles (between outline edges, or between an
  /// outline and the image border) that are smaller than it. It is mapped to the
  /// CGAL shape bound B = sin^2(min_angle) (20.7 deg <-> B = 0.125).
  double min_angle_deg = 20.0;

  /// Checks every value against the range documented above (the library calls it at
  /// entry, the command lines after parsing their flags).
  /// \throw InvalidOption naming the first field out of range.
  void validate() const;
};

/// Default number of triangles for an image of the given size (pixels):
/// clamp(width * height / 100, 2000, 12000). The cap bounds the solve on large
/// photos; constraint regions are cut exactly by their outlines whatever the count
/// (on a 4096^2 image with 10 constraints the worst stretch error is 3.3% at 12k,
/// 15k and 20k triangles alike).
int default_triangle_count(double width, double height);

/// Triangulates [0, width] x [0, height] (pixel units, z = 0). Faces are
/// counter-clockwise in (x, y) taken as plain math coordinates, so the normal is +z.
/// Every point of `outlines` and `points` becomes a mesh vertex at exactly its
/// input position, and every outline edge is a union of mesh edges (where outlines
/// cross, the crossing becomes a vertex), with one exception that avoids slivers:
/// points closer than 1e-6 * max(width, height) to an earlier point are merged into
/// it, and an edge passing that close to a point is routed through it. The image
/// rectangle is the boundary; all faces are inside it.
/// \param width, height image size in pixels, > 0.
/// \param outlines closed polygons (the last point connects back to the first; a
///   two-point outline is a single segment), inside the rectangle (already clipped;
///   points up to 1e-9 * max(width, height) outside are snapped onto it).
/// \param points extra vertices (pins), inside the rectangle.
/// \throw InvalidInput for a non-positive or non-finite size, an option out of
///   range, a non-finite or outside point (naming `outlines[i][j]` or `points[i]`).
TriMesh triangulate_image(double width, double height,
                          const std::vector<std::vector<Vec2>>& outlines,
                          const std::vector<Vec2>& points, const TriangulateOptions& options = {});

/// A refinement of a planar triangle mesh (refine_planar_mesh).
struct RefinedMesh {
  TriMesh mesh;                   ///< the refined triangulation (the input's units, z = 0)
  std::vector<int> input_vertex;  ///< per input vertex: the same point's vertex in `mesh`
  std::vector<int> face_source;   ///< per face of `mesh`: the input triangle it lies in
};

/// Refines a planar triangle mesh as triangulate_image refines an image (Delaunay
/// refinement to a size bound and options.min_angle_deg, seeded by a lattice), over the
/// mesh's own domain (its holes and concave parts stay out): every input vertex stays a
/// vertex at exactly its position and every input edge a union of edges, so each new
/// triangle lies in one input triangle; the pieces of `outlines` inside the mesh and the
/// `points` inside it are inserted as in triangulate_image. Target size:
/// options.target_triangles, or clamp(4 x #F, 2000, 12000) when 0 (never fewer triangles
/// than the input).
/// \param V #V x 2 (or x 3, z ignored) positions in [0, w] x [0, h], touching x = 0 and
///   y = 0 (the mesh's bounding box from the origin).
/// \param F #F x 3 triangles (a valid mesh: make_tri_mesh).
/// \throw InvalidInput as make_tri_mesh, for a vertex used by no face, for two vertices
///   closer than 1e-6 max(w, h), an option out of range, or a point outside the box;
///   SolverError if an input vertex does not survive the refinement.
RefinedMesh refine_planar_mesh(const MatXd& V, const MatXi& F,
                               const std::vector<std::vector<Vec2>>& outlines,
                               const std::vector<Vec2>& points,
                               const TriangulateOptions& options = {});

}  // namespace framefield
