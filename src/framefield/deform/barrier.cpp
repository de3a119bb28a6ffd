#include "framefield/deform/barrier.h"

#include <cmath>
#include <limits>

namespace framefield {

SignedSvd2 signed_svd(const Mat2& M) {
  // M = [[E + F, H + G]... ] in the rotation/reflection split: M = A + B with
  // A = [[E, -H], [H, E]] a scaled rotation and B = [[F, G], [G, -F]] a scaled reflection.
  const double E = 0.5 * (M(0, 0) + M(1, 1)), F = 0.5 * (M(0, 0) - M(1, 1));
  const double G = 0.5 * (M(1, 0) + M(0, 1)), H = 0.5 * (M(1, 0) - M(0, 1));
  const double q = std::hypot(E, H), r = std::hypot(F, G);
  const double a1 = std::atan2(G, F), a2 = std::atan2(H, E);
  const double theta = 0.5 * (a2 - a1), phi = 0.5 * (a2 + a1);
  SignedSvd2 out;
  out.s1 = q + r;
  out.s2 = q - r;
  const double cu = std::cos(phi), su = std::sin(phi), cv = std::cos(theta), sv = std::sin(theta);
  out.U << cu, -su, su, cu;
  // M = U diag V^T with V = R(-theta): V^T = R(theta).
  out.V << cv, sv, -sv, cv;
  return out;
}

Vec2 signed_singular_values(const Mat2& M) {
  const double E = 0.5 * (M(0, 0) + M(1, 1)), F = 0.5 * (M(0, 0) - M(1, 1));
  const double G = 0.5 * (M(1, 0) + M(0, 1)), H = 0.5 * (M(1, 0) - M(0, 1));
  const double q = std::sqrt(E * E + H * H), r = std::sqrt(F * F + G * G);
  return Vec2(q + r, q - r);
}

namespace {

/// phi and phi' of the file comment.
void barrier_1d(double s, double t, double& value, double& derivative) {
  if (s >= t) {
    value = derivative = 0.0;
    return;
  }
  const double u = t / s - 1.0;
  value = u * u;
  derivative = -2.0 * u * t / (s * s);
}

}  // namespace

double injectivity_barrier(const Mat2& M, double threshold, Mat2* gradient) {
  if (!(M.determinant() > 0.0)) return std::numeric_limits<double>::infinity();
  const Vec2 s = signed_singular_values(M);
  if (!(s(1) > 0.0)) return std::numeric_limits<double>::infinity();
  if (s(1) >= threshold) {  // s1 >= s2: both terms vanish
    if (gradient) gradient->setZero();
    return 0.0;
  }
  const SignedSvd2 d = signed_svd(M);
  double v1, g1, v2, g2;
  barrier_1d(d.s1, threshold, v1, g1);
  barrier_1d(d.s2, threshold, v2, g2);
  if (gradient) *gradient = d.U * Vec2(g1, g2).asDiagonal() * d.V.transpose();
  return v1 + v2;
}

}  // namespace framefield
