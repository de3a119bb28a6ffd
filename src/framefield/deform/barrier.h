#pragma once
/// \file barrier.h
/// The injectivity barrier of the fold-free deformation (DESIGN §5): a per-face term
/// that is zero while a face keeps at least a fraction `threshold` of its requested
/// size in every direction and grows without bound as the face collapses, so the
/// descent can never make a triangle degenerate (unlike a bare step limit, which lets
/// one triangle shrink towards zero area and then blocks every later step).
///
/// For a face with signed 2 x 2 Jacobian M relative to its frame (M = J W, so M is a
/// rotation when the face has exactly the size the frame asks for), with signed
/// singular values s_1 >= |s_2| (s_2 < 0 when M reverses orientation):
///
///   b(M) = sum_i phi(s_i),  phi(s) = (t / s - 1)^2 for 0 < s < t, 0 for s >= t,
///
/// t = threshold. phi is C^1 (phi(t) = phi'(t) = 0), phi(s) -> inf as s -> 0+, and
/// b = +inf for det M <= 0. Like the symmetric Dirichlet energy near collapse, but it
/// leaves the paper's energy untouched wherever faces are not close to collapsing.

#include "framefield/core/types.h"

namespace framefield {

/// Signed singular value decomposition M = U diag(s1, s2) V^T of a 2 x 2 matrix,
/// U and V rotations, s1 >= |s2|, s2 < 0 iff det M < 0 (closed form).
struct SignedSvd2 {
  Mat2 U = Mat2::Identity(), V = Mat2::Identity();
  double s1 = 1.0, s2 = 1.0;
};
SignedSvd2 signed_svd(const Mat2& M);

/// Only the signed singular values (s1, s2) of signed_svd(M), without trigonometry.
Vec2 signed_singular_values(const Mat2& M);

/// Value of the barrier b(M) (see the file comment); +inf if det M <= 0.
/// \param threshold t in (0, 1].
/// \param gradient if not null and the value is finite, receives db/dM.
double injectivity_barrier(const Mat2& M, double threshold, Mat2* gradient);

}  // namespace framefield
