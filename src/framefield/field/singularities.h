#pragma once
/// \file singularities.h
/// Singularities of a per-face cross field, interior and on the boundary
/// (Poincaré–Hopf: the indices sum to the Euler characteristic on every mesh).

#include "framefield/core/tri_mesh.h"

namespace framefield {

struct Singularities {
  VecXd index;             ///< #V index of every vertex (multiples of 1/4; 0 on boundary vertices)
  int positive = 0;        ///< number of interior vertices with index > 0
  int negative = 0;        ///< number of interior vertices with index < 0
  double index_sum = 0.0;  ///< sum over interior vertices
  /// #V boundary index of every boundary vertex (multiples of 1/4; 0 on interior vertices).
  VecXd boundary_index;
  int boundary_positive = 0;        ///< boundary vertices with boundary index > 0
  int boundary_negative = 0;        ///< boundary vertices with boundary index < 0
  double boundary_index_sum = 0.0;  ///< sum over boundary vertices
  /// index_sum + boundary_index_sum: the Euler characteristic on every mesh.
  double total_index_sum = 0.0;
  /// Largest distance of a computed index to the multiple of 1/4 it was snapped to
  /// (rounding noise, ~1e-12; a large value would mean an inconsistent transport).
  double max_rounding = 0.0;
};

/// Index of the cross field `theta` (#F angles in face bases) at every vertex.
///
/// Interior vertex: (angle defect + sum of the field's turning across the ring) / 2 pi.
/// Convention (docs/conventions.md, "Transport and angles"): the faces around v are
/// visited counter-clockwise seen from outside; crossing from f to the next face g,
/// t = transport from f to g (TriMesh::transport with its sign) and the residual
/// turning is wrap(theta_g - theta_f - t) in [-pi/4, pi/4). The index is
/// (2 pi - sum of corner angles + sum of residual turnings) / 2 pi.
///
/// Boundary vertex (docs/curvature_field.md, "Boundary index"): the same walk from the
/// face of the boundary edge leaving v to the face of the boundary edge entering v, the
/// field completed by the two boundary edges' directions at its ends:
/// (pi - sum of corner angles + wrap(theta_first - a_out_edge) + residual turnings +
/// wrap(a_in_edge - theta_last)) / 2 pi. For a field aligned with the boundary the end
/// terms vanish: a straight boundary vertex has index 0, a 90-degree convex corner 1/4,
/// a 270-degree concave one -1/4. The end terms cancel between the two ends of each
/// boundary edge, so index_sum + boundary_index_sum is the Euler characteristic for any
/// field.
/// \param theta #F cross angles (any representative modulo pi/2).
/// \throw InvalidInput if theta does not have #F entries or one is not finite.
Singularities cross_field_singularities(const TriMesh& mesh, const VecXd& theta);

}  // namespace framefield
