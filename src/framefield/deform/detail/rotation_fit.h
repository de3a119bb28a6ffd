#pragma once
/// \file rotation_fit.h
/// Internal: the best rotations of the local step and of the final rigid placement.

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

}  // namespace detail
}  // namespace framefield
