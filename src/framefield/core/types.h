#pragma once
/// \file types.h
/// Eigen aliases shared by every module. Per-element arrays document their shape
/// at the point of use, e.g. `V` is #V x 3, `F` is #F x 3.

#include <Eigen/Dense>
#include <Eigen/SparseCore>

namespace framefield {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat2 = Eigen::Matrix2d;
using Mat3 = Eigen::Matrix3d;
using MatXd = Eigen::MatrixXd;
using MatXi = Eigen::MatrixXi;
using VecXd = Eigen::VectorXd;
using VecXi = Eigen::VectorXi;
using SpMat = Eigen::SparseMatrix<double>;
using Triplet = Eigen::Triplet<double>;

/// Optional progress report: a stage name and a fraction in [0, 1].
/// Library code never prints; callers that want progress pass one of these.
using ProgressCallback = void (*)(const char* stage, double fraction, void* user);

}  // namespace framefield
