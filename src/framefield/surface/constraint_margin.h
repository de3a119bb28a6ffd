#pragma once
/// \file constraint_margin.h
/// Which constrained faces keep their nearest cross when the cross field of the
/// parametrised mesh is smoothed (surface_remesh.h, RemeshOptions::cross_margin).
///
/// The paper (§7) keeps every constrained face's nearest cross and smooths the others. The
/// kept crosses then meet the smoothed ones at the border of the constrained set, where
/// the field must turn within the first free cell. Freeing a margin of a few grid cells
/// along that border lets the smoothing spread the turn; measured on bumpy_cube with the
/// reference constraints in the README (framequad).

#include <vector>

#include "framefield/core/tri_mesh.h"

namespace framefield {

/// The faces of `constrained` (ids, any order) whose distance to every face not in
/// `constrained` exceeds `margin`, ascending. The distance is the shortest path over the
/// face graph (interior edges) between face centroids, in `mesh` units. With margin 0, or
/// when every face is constrained, the constrained faces themselves (sorted, duplicates
/// removed). Faces of a component without any unconstrained face are always kept.
/// \throw InvalidInput if margin is negative or not finite, or a face id is out of range
///   (naming the first).
std::vector<int> faces_beyond_margin(const TriMesh& mesh, const std::vector<int>& constrained,
                                     double margin);

}  // namespace framefield
