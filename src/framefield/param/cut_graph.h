#pragma once
/// \file cut_graph.h
/// The topological part of the integer-grid parametrisation (docs/parametrization.md §1-§3):
/// a cross field combed on a spanning tree of the faces, its period jumps (the rotation by
/// k * 90 degrees of the UV chart across each edge), the singular vertices, and the cut graph
/// through the singularities and the handles that makes the surface a topological disk per
/// component, with the vertex copies ("sectors") it creates and its branches.

#include <vector>

#include "framefield/core/tri_mesh.h"

namespace framefield {

struct CombedCut {
  /// #F combed cross angle in the face basis: the u axis of the chart of face f.
  VecXd theta;
  /// #E rotation of the chart across edge e, in {0, 1, 2, 3}: uv in EF(e, 1) of a point =
  /// R^k uv in EF(e, 0) + t (R the rotation by +90 degrees). 0 on boundary edges, and
  /// on every edge off the cut graph.
  VecXi edge_rotation;
  /// #V cross-field index (a multiple of 1/4; 0 on boundary vertices).
  VecXd index;
  /// #V 1 if the vertex is singular (interior, index != 0), else 0.
  VecXi singular;
  /// #E 1 if the (interior) edge lies on the cut graph.
  VecXi cut_edge;
  /// #F face component id (0-based, through shared edges).
  VecXi component;
  int num_components = 0;

  /// Vertex copies: corners joined across edges off the cut share a copy.
  VecXi corner_copy;  ///< #F*3 copy id of corner k of face f (row 3 f + k)
  VecXi copy_vertex;  ///< #copies vertex id of each copy

  /// Branches: maximal chains of cut edges through regular vertices where exactly two cut
  /// edges meet. Every cut edge e belongs to branch edge_branch(e) (-1 off the cut); the
  /// translation of its transition EF(e, 0) -> EF(e, 1) is t_e = L_e tau_b with tau_b the
  /// branch's translation and L_e = I if edge_branch_reversed(e) == 0, else -R^{k_e}.
  VecXi edge_branch;
  VecXi edge_branch_reversed;
  int num_branches = 0;

  /// Pairs of singular vertices of opposite sign cancelled: adjacent +1/4 and -1/4 by the
  /// other matching across their shared edge, and near ones along a path (comb_and_cut's
  /// cancel_pairs and cancel_length).
  int cancelled_pairs = 0;
};

/// Combs the cross field `theta` (#F angles in face bases, any representative modulo
/// pi/2), finds the singularities and cuts the mesh. With `cancel_pairs`, adjacent
/// singular vertices of index +1/4 and -1/4 whose shared edge has an ambiguous matching
/// (the residual turning across it within 67.5 degrees either way) are made regular by
/// taking the other matching there: rounded to integer points, such a pair would land on one
/// point and collapse the triangles between them. With `cancel_pairs` and
/// `cancel_length` > 0, then, singular vertices of opposite sign joined by a path of
/// interior edges at most `cancel_length` long (mesh units) are cancelled too, nearest
/// first: the matching of every edge of the path takes one more quarter turn, which moves
/// 1/4 of index from one end to the other (docs/parametrization.md §2).
/// \throw InvalidInput if theta has the wrong size or a non-finite entry, or cancel_length is
///   negative or not finite.
/// \throw SolverError if the indices of a closed component do not sum to its Euler
///   characteristic, or the combing is inconsistent with the cut (an internal check).
CombedCut comb_and_cut(const TriMesh& mesh, const VecXd& theta, bool cancel_pairs = false,
                       double cancel_length = 0.0, double merge_length = 0.0);

}  // namespace framefield
