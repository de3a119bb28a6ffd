#pragma once
/// \file singularities.h
/// Singularities of a per-face cross field.

#include "framefield/core/tri_mesh.h"

namespace framefield {

struct Singularities {
  VecXd index;             ///< #V index of every vertex (multiples of 1/4; 0 on boundary vertices)
  int positive = 0;        ///< number of interior vertices with index > 0
  int negative = 0;        ///< number of interior vertices with index < 0
  double index_sum = 0.0;  ///< sum over interior vertices
  /// Largest distance of a computed index to the multiple of 1/4 it was snapped to
  /// (rounding noise, ~1e-12; a large value would mean an inconsistent transport).
  double max_rounding = 0.0;
};

/// Index of the cross field `theta` (#F angles in face bases) at every interior
/// vertex: (angle defect + sum of the field's turning across the ring) / 2 pi.
/// On a closed mesh the indices sum to the Euler characteristic.
///
/// Convention (docs/conventions.md, "Transport and angles"): the faces around v are
/// visited counter-clockwise seen from outside; crossing from f to the next face g,
/// t = transport from f to g (TriMesh::transport with its sign) and the residual
/// turning is wrap(theta_g - theta_f - t) in [-pi/4, pi/4). The index is
/// (2 pi - sum of corner angles + sum of residual turnings) / 2 pi.
/// \param theta #F cross angles (any representative modulo pi/2).
/// \throw InvalidInput if theta does not have #F entries or one is not finite.
Singularities cross_field_singularities(const TriMesh& mesh, const VecXd& theta);

}  // namespace framefield
