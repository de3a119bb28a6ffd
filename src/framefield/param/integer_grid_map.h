#pragma once
/// \file integer_grid_map.h
/// Integer-grid parametrisation of a triangle mesh (a seamless map whose seams are
/// grid symmetries), MIQ-like (Bommes, Zimmer, Kobbelt 2009, "Mixed-Integer
/// Quadrangulation"), as used by the paper's §7. Derivation: docs/parametrization.md.
///
/// The map is given per face corner. Across every interior edge the two faces' UVs of the
/// two shared endpoints are related by a grid symmetry uv_g = R^k uv_f + t (R the rotation
/// by +90 degrees, [[0, -1], [1, 0]]; k in {0, 1, 2, 3}; t integer), exactly in floating
/// point: corner UVs are snapped to multiples of 2^-20, so R^k uv_f + t is computed without
/// rounding and compares equal. On edges off the cut graph k = 0, t = 0 and the two faces'
/// corner UVs are identical. Singular vertices (cross-field index != 0) lie on integer
/// points in every face around them.

#include <string>
#include <vector>

#include "framefield/core/tri_mesh.h"
#include "framefield/core/types.h"

namespace framefield {

/// Result of integer_grid_map(). Units: one grid cell (the target edge length h) is 1.
struct IntegerGridMap {
  /// #F*3 x 2: row 3 f + k is the UV of corner k of face f (vertex F(f, k)).
  MatXd corner_uv;
  /// #F x 3: across edge i of face f (from F(f, i) to F(f, (i + 1) % 3)) into
  /// g = TT(f, i): uv_g(p) = R^k uv_f(p) + t for both endpoints p, with
  /// k = transition_rotation(f, i) in {0, 1, 2, 3}; 0 on boundary edges.
  MatXi transition_rotation;
  /// #F x 6: the integer translation t of that transition, (t_u, t_v) in columns 2 i and
  /// 2 i + 1; 0 on boundary edges and on edges off the cut graph.
  MatXi transition_translation;
  /// #E: 1 if the edge lies on the cut graph (a seam; UVs may differ across it), else 0.
  VecXi cut_edge;
  /// #V: cross-field index of every vertex (a multiple of 1/4; 0 on boundary vertices).
  VecXd vertex_index;
  /// Ids of the interior vertices with index != 0, ascending. Each lies on an integer UV
  /// point in every face around it.
  std::vector<int> singular_vertices;
  /// Faces whose UV triangle has signed area <= 0 (flipped or degenerate), ascending.
  /// Empty on success; only non-empty when IntegerGridOptions::allow_flips is set. (The
  /// faces around an interior vertex whose UV corner angles do not sum to 2 pi (1 - index),
  /// where the map winds the wrong way with no negative triangle, are repaired like flipped
  /// ones while stiffening rounds are left, but do not fail the map.)
  std::vector<int> flipped_faces;

  /// Diagnostics.
  int num_integer_variables = 0;     ///< integer unknowns (translations, singular points)
  int num_continuous_variables = 0;  ///< free real unknowns of the factored system
  int stiffening_rounds = 0;         ///< reweighted re-solves done after the first solve
  /// Pairs of adjacent singular vertices (+1/4, -1/4) made regular before the solve
  /// (IntegerGridOptions::cancel_adjacent_singularities).
  int cancelled_singularity_pairs = 0;
  /// Conditions of the last rounding that keep two fixed (singular) vertices of one face off
  /// one integer point.
  int separated_pairs = 0;
  /// Movable vertices of the regions the repair of flipped triangles relaxed (all rounds).
  int untangled_vertices = 0;
  /// Boundary edges held on an integer iso-line (IntegerGridOptions::align_boundary).
  int aligned_boundary_edges = 0;
  /// Largest and mean angle (degrees) between those edges and the cross axis they follow.
  double boundary_misalignment_max_deg = 0.0, boundary_misalignment_mean_deg = 0.0;
  double energy = 0.0;   ///< area-weighted mean of |h J_f - target cross|_F^2 (0 = isometric)
  double max_distortion = 0.0;  ///< largest per-face |h J_f - target cross|_F
  /// "ok", or "flipped" (flipped_faces not empty; only with allow_flips).
  std::string status;
  /// Wall times of the stages in seconds.
  struct Timings {
    double cut = 0.0;       ///< combing, period jumps, singularities, cut graph
    double factor = 0.0;    ///< assembly and sparse factorisations (all rounds)
    double rounding = 0.0;  ///< reduced system and greedy rounding (all rounds)
    double untangle = 0.0;  ///< the repair of flipped triangles (all rounds)
    double total = 0.0;
  } timings;
};

/// Options of integer_grid_map().
struct IntegerGridOptions {
  /// Maximum number of stiffening rounds (a numeric refactorisation and re-solve each) after
  /// the first solve; a round is done only while some face is flipped after the repair
  /// (untangle). Each raises the weight of the faces whose distortion exceeds
  /// stiffening_threshold and of the fans of the flipped faces; every second round also
  /// rounds the integers again on the stiffened system. 0 disables stiffening. Range [0, 100].
  int stiffening_rounds = 6;
  /// Distortion |h J_f - target|_F above which a face is stiffened. Range (0, 1e6].
  double stiffening_threshold = 1.5;
  /// Initial weight of the faces around a singular vertex (1 for the others): their targets
  /// disagree, and without it the least-squares map tends to fold one of them (measured on
  /// bumpy_cube: 15 flipped faces before stiffening with 1, 4 with 4). Range [1, 1e6].
  double singular_fan_weight = 4.0;
  /// Make adjacent singular vertices of index +1/4 and -1/4 regular when the matching across
  /// their shared edge is ambiguous (cut_graph.h): both would be rounded to integer points,
  /// most often the same one, collapsing the triangles between them.
  bool cancel_adjacent_singularities = true;
  /// With cancel_adjacent_singularities: also cancel singular vertices of opposite sign
  /// joined by a path of edges at most this many cells (h) long, by moving 1/4 of index
  /// along it (cut_graph.h). Closer than about a cell, the two cannot sit on distinct
  /// integer points without folding the triangles between them, and the greedy rounding
  /// most often puts them on one. 0 disables it. Range [0, 100].
  double cancel_distance = 1.0;
  /// With cancel_adjacent_singularities: two singular vertices of index -1/4 joined by a
  /// path at most this many cells long become one of index -1/2 (cut_graph.h). Kept on
  /// distinct integer points, such a pair most often makes the map wind the wrong way
  /// around one of them. 0 disables it. Range [0, 100].
  double merge_distance = 0.5;
  /// The repair path: after each solve that leaves flipped UV triangles, relax the
  /// continuous unknowns around them with the integers fixed, by a fold-free untangling
  /// (uv_untangle.h), before stiffening further. Only for local folds: a map with more than
  /// max(64, #F / 50) flipped triangles is left to stiffening.
  bool untangle = true;
  /// Return a map with flipped triangles (status "flipped") instead of throwing.
  bool allow_flips = false;
  /// Open meshes: every boundary edge on an integer iso-line (the coordinate across it chosen
  /// by the field's direction there), corners of the boundary on integer points, so the
  /// quads close on the boundary (seamless_system.h). No effect on closed meshes.
  bool align_boundary = true;
  /// Optional progress report (stage "parametrize").
  ProgressCallback progress = nullptr;
  void* progress_user = nullptr;

  /// Checks the ranges documented above (integer_grid_map calls it at entry, the command
  /// lines after parsing their flags). \throw InvalidOption naming the first field out of range.
  void validate() const;
};

/// Integer-grid map of `mesh` aligned to a cross field with cells of edge length h.
///
/// The cross of face f is cross_dir.row(f) and its rotations by 90 degrees about N(f). The
/// map minimises sum_f A_f w_f |h J_f - [d_f, N_f x d_f]^T|^2 over seamless maps
/// (J_f the 2x2 Jacobian of the map in the basis of face f, d_f the combed cross direction
/// in that basis), with one
/// integer translation per branch of the cut graph and the singular vertices on integer
/// points, rounded greedily on a reduced dense system (the sparse system is factored once
/// per round); w_f = 1, raised by stiffening where the distortion is high.
///
/// \param mesh any TriMesh (open, closed, any genus; several components are allowed).
/// \param cross_dir #F x 3 unit vectors tangent to their faces: ||d| - 1| <= 1e-6 and
///   |d . N_f| <= 1e-6. Any of the four directions of a face's cross will do.
/// \param h target edge length of a grid cell, in mesh units, > 0 and finite.
/// \throw InvalidInput naming the argument and the first bad face (sizes, NaN, non-unit or
///   non-tangent directions, h, options out of range, a map too large for exact snapping).
/// \throw SolverError if the system cannot be solved, the singularity indices do not sum to
///   the Euler characteristic of a closed component, or (unless allow_flips) UV triangles
///   remain flipped after stiffening and repair; the message names the flipped faces.
IntegerGridMap integer_grid_map(const TriMesh& mesh, const MatXd& cross_dir, double h,
                                const IntegerGridOptions& options = {});

/// Edge length h that gives about `quads` grid cells over the surface: sqrt(area / quads).
/// \throw InvalidInput if quads is not finite or < 1.
double edge_length_for_quad_count(const TriMesh& mesh, double quads);

/// R^k uv with R the rotation by +90 degrees (exact: a signed permutation).
inline Vec2 rotate_quarter(const Vec2& uv, int k) {
  switch (((k % 4) + 4) % 4) {
    case 1: return Vec2(-uv.y(), uv.x());
    case 2: return Vec2(-uv.x(), -uv.y());
    case 3: return Vec2(uv.y(), -uv.x());
    default: return uv;
  }
}

}  // namespace framefield
