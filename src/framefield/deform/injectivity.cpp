#include "framefield/deform/injectivity.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace framefield {

double first_positive_root(double q, double b, double c) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  const double scale = std::max(std::abs(b), std::abs(c));
  if (std::abs(q) <= 1e-14 * scale) return b < 0.0 ? -c / b : inf;
  const double disc = b * b - 4.0 * q * c;
  if (disc < 0.0) return inf;
  const double t = -0.5 * (b + std::copysign(std::sqrt(disc), b));
  double best = inf;
  if (t != 0.0) {
    const double r1 = t / q, r2 = c / t;
    if (r1 > 0.0) best = std::min(best, r1);
    if (r2 > 0.0) best = std::min(best, r2);
  }
  return best;
}

double signed_area2(const MatXd& P, const MatXi& F, int f) {
  const double ax = P(F(f, 1), 0) - P(F(f, 0), 0), ay = P(F(f, 1), 1) - P(F(f, 0), 1);
  const double bx = P(F(f, 2), 0) - P(F(f, 0), 0), by = P(F(f, 2), 1) - P(F(f, 0), 1);
  return ax * by - ay * bx;
}

namespace {

/// First root of det[p + a u, q + a v] measured along normal n (3D edge vectors).
double face_step(const Vec3& p, const Vec3& q, const Vec3& u, const Vec3& v, const Vec3& n) {
  const double c = n.dot(p.cross(q));
  if (!(c > 0.0)) return 0.0;
  const double b = n.dot(p.cross(v) + u.cross(q));
  const double q2 = n.dot(u.cross(v));
  return first_positive_root(q2, b, c);
}

}  // namespace

double max_step_keeping_orientation(const MatXd& P, const MatXd& D, const MatXi& F,
                                    const MatXd& N) {
  double a = std::numeric_limits<double>::infinity();
  for (int f = 0; f < F.rows(); ++f) {
    const int i0 = F(f, 0), i1 = F(f, 1), i2 = F(f, 2);
    const Vec3 o = P.row(i0).transpose(), d0 = D.row(i0).transpose();
    const Vec3 p = P.row(i1).transpose() - o, q = P.row(i2).transpose() - o;
    const Vec3 u = D.row(i1).transpose() - d0, v = D.row(i2).transpose() - d0;
    a = std::min(a, face_step(p, q, u, v, N.row(f).transpose()));
  }
  return a;
}

double max_step_keeping_orientation_2d(const MatXd& P, const MatXd& D, const MatXi& F) {
  double a = std::numeric_limits<double>::infinity();
  for (int f = 0; f < F.rows(); ++f) {
    const int i0 = F(f, 0), i1 = F(f, 1), i2 = F(f, 2);
    const double px = P(i1, 0) - P(i0, 0), py = P(i1, 1) - P(i0, 1);
    const double qx = P(i2, 0) - P(i0, 0), qy = P(i2, 1) - P(i0, 1);
    const double ux = D(i1, 0) - D(i0, 0), uy = D(i1, 1) - D(i0, 1);
    const double vx = D(i2, 0) - D(i0, 0), vy = D(i2, 1) - D(i0, 1);
    const double c = px * qy - py * qx;
    if (!(c > 0.0)) return 0.0;
    const double b = px * vy - py * vx + ux * qy - uy * qx;
    const double q2 = ux * vy - uy * vx;
    a = std::min(a, first_positive_root(q2, b, c));
  }
  return a;
}

}  // namespace framefield
