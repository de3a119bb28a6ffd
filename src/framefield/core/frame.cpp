#include "framefield/core/frame.h"

#include <cmath>
#include <sstream>

#include "framefield/core/error.h"

namespace framefield {

Mat2 rotation(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat2 R;
  R << c, -s, s, c;
  return R;
}

double wrap_positive(double a, double period) {
  double r = std::fmod(a, period);
  if (r < 0) r += period;
  if (r >= period) r -= period;
  return r;
}

double wrap_centered(double a, double period) {
  return wrap_positive(a + 0.5 * period, period) - 0.5 * period;
}

Mat2 nearest_rotation(const Mat2& A) {
  // For det(A) > 0 the polar rotation angle is atan2(A10 - A01, A00 + A11).
  return rotation(std::atan2(A(1, 0) - A(0, 1), A(0, 0) + A(1, 1)));
}

CrossTensor decompose_frame(const Mat2& frame) {
  if (!frame.allFinite()) throw InvalidInput("decompose_frame: frame has a non-finite entry");
  Mat2 A = frame;
  const double scale = A.col(0).norm() * A.col(1).norm();
  double det = A.determinant();
  if (!(scale > 0.0) || std::abs(det) <= 1e-12 * scale) {
    std::ostringstream s;
    s << "decompose_frame: frame vectors (" << A(0, 0) << ", " << A(1, 0) << ") and (" << A(0, 1)
      << ", " << A(1, 1) << ") are zero or parallel";
    throw InvalidInput(s.str());
  }
  if (det < 0) A.col(1) = -A.col(1);
  CrossTensor ct;
  const double phi = std::atan2(A(1, 0) - A(0, 1), A(0, 0) + A(1, 1));
  Mat2 W = A * rotation(phi).transpose();
  ct.W = 0.5 * (W + W.transpose());
  ct.theta = wrap_positive(phi, 0.5 * kPi);
  return ct;
}

Mat2 compose_frame(double theta, const Mat2& W) { return W * rotation(theta); }

Vec3 tensor_to_coords(const Mat2& W) {
  return Vec3(W(0, 0), std::sqrt(2.0) * 0.5 * (W(0, 1) + W(1, 0)), W(1, 1));
}

Mat2 coords_to_tensor(const Vec3& x) {
  const double b = x(1) / std::sqrt(2.0);
  Mat2 W;
  W << x(0), b, b, x(2);
  return W;
}

Mat3 tensor_transport(double a) {
  const double c = std::cos(a), s = std::sin(a), r2 = std::sqrt(2.0);
  Mat3 T;
  T << c * c, -r2 * c * s, s * s,  //
      r2 * c * s, c * c - s * s, -r2 * c * s,  //
      s * s, r2 * c * s, c * c;
  return T;
}

Mat2 spd_sqrt(const Mat2& S) {
  // sqrt(S) = (S + sqrt(det) I) / sqrt(tr + 2 sqrt(det)) for 2x2 SPD S.
  const double d = std::sqrt(std::max(0.0, S.determinant()));
  const double t = std::sqrt(std::max(0.0, S.trace() + 2.0 * d));
  if (t == 0.0) return Mat2::Zero();
  return (S + d * Mat2::Identity()) / t;
}

bool is_spd(const Mat2& S, double tol) {
  const double tr = S(0, 0) + S(1, 1);
  const double det = S(0, 0) * S(1, 1) - S(0, 1) * S(1, 0);
  const double disc = std::sqrt(std::max(0.0, 0.25 * tr * tr - det));
  return 0.5 * tr - disc > tol;
}

}  // namespace framefield
