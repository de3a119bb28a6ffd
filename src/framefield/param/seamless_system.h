#pragma once
/// \file seamless_system.h
/// The unknowns and the least-squares system of a seamless map on a cut mesh
/// (docs/parametrization.md §4-§5).
///
/// Unknowns come in blocks of two (u, v): one block y_v per vertex (the UV of one of its
/// copies, the root) and one block tau_b per cut-graph branch (its integer translation).
/// The UV of every copy c of v is an exact expression uv(c) = R^r y_v + sum_b M_b tau_b
/// with integer 2x2 matrices, found by walking the seam pairings around v; the pairings
/// that close a loop give linear constraints on the integer unknowns only.
/// Continuous unknowns: y of regular vertices. Integer unknowns: y of singular vertices and
/// every tau. One block per component is pinned to 0 where the energy does not fix it.
///
/// Boundary alignment (docs/parametrization.md §5a): on an open mesh every boundary edge
/// lies on an integer iso-line. The coordinate across the edge (v where the edge runs
/// nearer the combed u axis of its face, else u) is equal at its two endpoints, a linear
/// constraint; the vertex unknowns it involves become integer. Consecutive boundary edges
/// with the same coordinate thus form one chain on one integer line, and a boundary vertex
/// where the coordinate changes (a corner of the boundary in the field's sense) has both
/// coordinates integer: it lands on an integer point.

#include <vector>

#include "framefield/core/tri_mesh.h"
#include "framefield/param/cut_graph.h"

namespace framefield {

/// One term of a copy's UV: M * (the block's two unknowns).
struct CopyTerm {
  int block;          ///< vertex v (< #V) or #V + branch
  Eigen::Matrix2i M;  ///< integer (a signed permutation for the vertex's own block)
};

struct SeamlessLayout {
  int num_blocks = 0;  ///< #V + #branches
  /// Per copy (CombedCut::copy_vertex order): uv(c) = sum of its terms.
  std::vector<std::vector<CopyTerm>> copy_expr;
  /// Per scalar unknown (2 * block + component): its column among the continuous unknowns,
  /// or -1.
  VecXi continuous_index;
  /// Per scalar unknown: its column among the integer unknowns, or -1.
  VecXi integer_index;
  int num_continuous = 0, num_integer = 0;
  /// Linear constraints D xi = 0 on the integer unknowns (integer coefficients),
  /// num_constraints x num_integer.
  MatXd constraints;
  /// Boundary edges held on an integer iso-line (0 without boundary alignment).
  int boundary_edges = 0;
  /// Angle between those edges and the cross axis they follow (radians, max and mean): how
  /// well the field is aligned to the boundary.
  double boundary_misalignment_max = 0.0, boundary_misalignment_mean = 0.0;
};

/// R^k as an integer matrix, R the rotation by +90 degrees ([[0, -1], [1, 0]]).
Eigen::Matrix2i quarter_turn(int k);

/// Builds the unknowns of the seamless map of `cut`; with `align_boundary`, every boundary
/// edge on an integer iso-line (see above; no effect on a closed mesh).
/// \throw SolverError if the seam pairings around a regular vertex do not close (an
///   internal check).
SeamlessLayout build_seamless_layout(const TriMesh& mesh, const CombedCut& cut,
                                     bool align_boundary = false);

/// The weighted least-squares system sum_f A_f w_f |h J_f - [d_f, N_f x d_f]^T|_F^2 in the
/// unknowns of `layout` (pinned unknowns are 0): residual = Ac * xc + Ai * xi - b, four rows
/// per face, each scaled by sqrt(A_f w_f).
struct SeamlessSystem {
  SpMat Ac;  ///< 4 #F x num_continuous
  SpMat Ai;  ///< 4 #F x num_integer
  VecXd b;   ///< 4 #F
};

/// \param theta #F combed cross angles (CombedCut::theta); \param weights #F, > 0.
SeamlessSystem assemble_seamless_system(const TriMesh& mesh, const CombedCut& cut,
                                        const SeamlessLayout& layout, double h,
                                        const VecXd& weights);

}  // namespace framefield
