#pragma once
/// \file frame.h
/// Frames and their canonical decomposition (paper Lemma 3.1).
///
/// A frame is a 2x2 matrix whose columns are the two frame vectors (v, w) in some
/// orthonormal basis, with det > 0. It splits uniquely into an SPD tensor W and a
/// cross (an angle theta modulo pi/2): frame = W * R(theta) * R(k pi/2) for some
/// integer k. The split does not depend on the order or the signs of v and w.

#include "framefield/core/types.h"

namespace framefield {

constexpr double kPi = 3.14159265358979323846;

/// The cross and tensor parts of a frame.
struct CrossTensor {
  double theta = 0.0;           ///< cross angle in [0, pi/2)
  Mat2 W = Mat2::Identity();    ///< symmetric positive definite tensor
};

/// Rotation by angle `a` (counter-clockwise in the basis).
Mat2 rotation(double a);

/// Wraps an angle to [0, period).
double wrap_positive(double a, double period);

/// Wraps an angle to [-period / 2, period / 2).
double wrap_centered(double a, double period);

/// Rotation part of the polar decomposition of `A`, which must have det > 0.
Mat2 nearest_rotation(const Mat2& A);

/// Splits a frame (columns v, w) into cross angle and SPD tensor (Lemma 3.1).
/// If det[v w] < 0 the second vector is negated first, so (v, w) and (w, v) give
/// the same result.
/// \throw InvalidInput if the frame is not finite or its vectors are parallel.
CrossTensor decompose_frame(const Mat2& frame);

/// The canonical frame W * R(theta).
Mat2 compose_frame(double theta, const Mat2& W);

/// Symmetric tensor [[a, b], [b, c]] from coordinates (a, sqrt(2) b, c), and back.
/// In these coordinates conjugation by a rotation is an orthogonal 3x3 map.
Vec3 tensor_to_coords(const Mat2& W);
Mat2 coords_to_tensor(const Vec3& x);

/// The orthogonal 3x3 map of tensor coordinates induced by W -> R(a) W R(a)^T.
Mat3 tensor_transport(double a);

/// Principal square root of a symmetric positive semi-definite 2x2 matrix.
Mat2 spd_sqrt(const Mat2& S);

/// True if the symmetric matrix is positive definite (both eigenvalues > tol).
bool is_spd(const Mat2& S, double tol = 0.0);

}  // namespace framefield
