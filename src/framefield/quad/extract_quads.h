#pragma once
/// \file extract_quads.h
/// Quad extraction from a seamless integer-grid map (QEx-like, Ebke et al. 2013; paper §7,
/// issue 8 §4-§5). Derivation and rules: docs/quad_extraction.md.
///
/// The quads are the cells of the integer grid of the map: their vertices are the integer
/// UV points, their edges the unit steps along the iso-lines u = i and v = j, traced across
/// triangles and cuts. On an open surface the grid is clipped at the boundary, which the
/// output follows: boundary faces are quads where the boundary lies on iso-lines, other
/// polygons elsewhere.

#include "framefield/core/tri_mesh.h"
#include "framefield/quad/quad_mesh.h"

namespace framefield {

struct QuadExtractionOptions {
  /// Largest mismatch (grid units) between the two sides of an interior edge after the
  /// transition derived for it, and between a cone vertex and its cone point. In (0, 0.25).
  double seam_tolerance = 1e-6;
  /// A boundary vertex where the boundary turns (in UV) by more than this many degrees is
  /// kept as a vertex of the output, so that boundary faces keep the corners of the input.
  /// In [0, 180].
  double boundary_corner_degrees = 30.0;
  /// Refuse maps with more grid points than this (a wrong scale, or a hostile input).
  long long max_grid_points = 50000000;  ///< >= 1

  /// Checks the ranges above (extract_quads calls it at entry).
  /// \throw InvalidOption naming the first field out of range.
  void validate() const;
};

struct QuadExtractionStats {
  int quads = 0;
  int non_quads = 0;                ///< polygons that are not quads (QuadMesh::polygons)
  int vertices = 0;                 ///< vertices of the output
  int irregular_vertices = 0;       ///< interior output vertices of valence != 4
  int flipped_uv_triangles = 0;     ///< input triangles with negative UV area: skipped
  int degenerate_uv_triangles = 0;  ///< input triangles with zero UV area (after snapping): skipped
  int cone_vertices = 0;            ///< interior vertices around which the transitions rotate
  /// Grid edge ends whose trace failed or did not come back (next to skipped triangles);
  /// 0 on a valid map.
  int broken_edge_traces = 0;
};

struct QuadExtraction {
  QuadMesh mesh;
  QuadExtractionStats stats;
};

/// Extracts the quad mesh of an integer-grid map.
///
/// \param mesh the triangle mesh the map lives on (positions of the output are on it).
/// \param corner_uv #F*3 x 2 per-corner UVs, row 3f+k = corner k of face f, in grid units.
///   Across every interior edge the UVs of the two faces at the shared endpoints must
///   satisfy uv_0 = R^k uv_1 + t (R the rotation by 90 degrees, t integer) within
///   options.seam_tolerance; (k, t) are derived per edge by rounding. Vertices around which
///   the transitions compose to a rotation (cones) must lie on integer points.
/// Triangles that are flipped or degenerate in UV are skipped and counted; the faces next
/// to them come out as polygons (or go missing) rather than failing the whole extraction.
/// \throw InvalidInput on a corner_uv of the wrong shape, with a non-finite entry or one
///   beyond 2^24, a mesh without faces, an option out of range, a map that is not seamless
///   (naming the edge and its faces, or the vertex), a cone off the grid, or more grid
///   points than options.max_grid_points.
QuadExtraction extract_quads(const TriMesh& mesh, const MatXd& corner_uv,
                             const QuadExtractionOptions& options = {});

}  // namespace framefield
