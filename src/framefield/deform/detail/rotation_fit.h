#pragma once
/// \file rotation_fit.h
/// Internal: the best rotations of the local step and of the final rigid placement.

#include "framefield/core/tri_mesh.h"
#include "framefield/core/types.h"

namespace framefield {
namespace detail {

/// The rotation R in SO(2) that maximises tr(R^T M) (any M, det < 0 included).
Mat2 best_rotation(const Mat2& M);

/// The 3 x 2 matrix Q with orthonormal columns that maximises tr(Q^T M): M (M^T M)^-1/2
/// in closed form, by SVD where M is nearly rank deficient.
Eigen::Matrix<double, 3, 2> polar_factor(const Eigen::Matrix<double, 3, 2>& M);

/// Moves P (#V x 3) by the best rigid motion (weights `weight` per vertex, no scaling;
/// planar: in (x, y) only, z set to 0) onto P0. Nothing happens if the weights sum to 0.
void place_rigidly(MatXd& P, const MatXd& P0, const VecXd& weight, bool planar);

/// Surfaces: face f's edge neighbourhood (its three vertices and the opposite
/// vertices of its adjacent faces) with their rest positions about their centroid.
struct FaceNeighbourhood {
  int count = 0;
  int ids[6] = {};
  Vec3 rest[6];
  Vec3 normal = Vec3::UnitZ();  ///< the face's rest normal
};
FaceNeighbourhood face_neighbourhood(const TriMesh& rest, int f);

/// The rest normal of `nb` carried by the best rotation of its points onto V (see
/// carried_rest_normal; the same arithmetic, bit for bit).
Vec3 carried_normal(const FaceNeighbourhood& nb, const MatXd& V);

/// Surfaces: face f's rest normal carried by the best rotation (Kabsch, det = +1,
/// unweighted, about the centroids) of its edge neighbourhood (its three vertices and
/// the opposite vertices of its adjacent faces) from `rest` onto the positions V
/// (#V x 3, or #V x 2 with z = 0). A unit vector. A face whose deformed normal makes
/// an angle >= 90 degrees with it is flipped (count_flipped_triangles); the fold-free
/// solver keeps every face's orientation in the plane normal to it.
Vec3 carried_rest_normal(const TriMesh& rest, const MatXd& V, int f);

/// The rotation R (det = +1) that maximises tr(R^T H) (Kabsch).
Mat3 nearest_rotation(const Mat3& H);

}  // namespace detail
}  // namespace framefield
