#pragma once
/// \file triangulate.h
/// Triangulating an image domain: CGAL constrained Delaunay triangulation refined
/// to a size bound and a minimum angle, with constraint outlines as constrained
/// edges and pins as vertices.

#include <vector>

#include "framefield/core/tri_mesh.h"

namespace framefield {

struct TriangulateOptions {
  int target_triangles = 0;    ///< 0: default_triangle_count(width, height)
  double min_angle_deg = 20.0; ///< minimum angle of the refinement (at most ~20.7)
};

/// Default number of triangles for an image of the given size.
int default_triangle_count(double width, double height);

/// Triangulates [0, width] x [0, height] (pixel units, z = 0, normal +z).
/// \param outlines closed polygons inserted as constrained edges (already clipped).
/// \param points extra vertices (pins) inserted exactly.
/// \throw InvalidInput for a non-positive size or an option out of range.
TriMesh triangulate_image(double width, double height,
                          const std::vector<std::vector<Vec2>>& outlines,
                          const std::vector<Vec2>& points, const TriangulateOptions& options = {});

}  // namespace framefield
