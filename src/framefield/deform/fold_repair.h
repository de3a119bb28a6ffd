#pragma once
/// \file fold_repair.h
/// Surfaces: a local fold-free repair of a deformation that flips triangles or folds
/// edges (the paper's local/global iteration on a curvature field does so on a few
/// faces). The positions away from the folds are kept; the vertices within a few rings
/// of every flipped face and folded edge are solved again fold-free (DeformOptions::
/// prevent_flips) with the surroundings held where they are, on a sub-mesh that carries
/// exactly the terms of the full energy that move (docs/deformation.md, "Local fold
/// repair"). The region grows while the repair fails or leaves E_d above the folded
/// result's; past a quarter of the faces it stops, and where nothing was repaired by
/// then the caller solves the whole mesh fold-free instead.

#include <vector>

#include "framefield/core/frame_field.h"
#include "framefield/core/tri_mesh.h"
#include "framefield/deform/frame_deformer.h"

namespace framefield {

/// What repair_folds_locally did.
struct LocalRepairReport {
  bool repaired = false;  ///< the result has no flipped triangle and no folded edge
  int rings = 0;          ///< rings of free vertices about the folds in the last attempt
  int attempts = 0;       ///< regions tried (each one larger than the last)
  int region_faces = 0;   ///< faces with a free vertex in the last attempt
  int free_vertices = 0;  ///< vertices solved again in the last attempt
  int iterations = 0;     ///< fold-free iterations over all attempts
};

/// The faces that `V` flips (count_flipped_triangles' test) or that border an edge it
/// folds (count_folded_edges'), sorted. \throw InvalidInput on a wrong size of V.
std::vector<int> folded_faces(const TriMesh& mesh, const MatXd& V);

/// Repairs `folded` (a deformation of `mesh` towards `field` with the same
/// `weighted_faces` and `options`, no pins, e.g. the local/global result) where it flips
/// or folds: returns a result equal to folded.V outside the repaired region (the best
/// fold-free attempt by E_d), with E_d, flipped_triangles and folded_edges counted
/// afresh on the whole mesh, the status of `folded` and `iterations` those of the
/// fold-free solves. If no region up to a
/// quarter of the mesh's faces can be repaired, returns `folded` unchanged with
/// report->repaired false. A planar mesh, or one `folded` does not fold, is returned
/// unchanged (repaired true when nothing folds).
/// \throw InvalidInput as FrameDeformer's constructor, or on a wrong size of folded.V.
DeformResult repair_folds_locally(const TriMesh& mesh, const FrameField& field,
                                  const std::vector<int>& weighted_faces,
                                  const DeformOptions& options, const DeformResult& folded,
                                  LocalRepairReport* report = nullptr);

}  // namespace framefield
