#include "framefield/deform/anderson.h"

#include <gtest/gtest.h>

#include "framefield/core/error.h"

using namespace framefield;

TEST(Anderson, SolvesALinearFixedPointInDimensionPlusOneSteps) {
  // g(x) = M x + b with spectral radius < 1; depth >= dim makes AA exact (GMRES-like).
  Mat3 M;
  M << 0.9, 0.05, 0.0, -0.02, 0.8, 0.1, 0.0, 0.03, 0.95;
  const Vec3 b(1.0, -2.0, 0.5);
  const Vec3 fixed = (Mat3::Identity() - M).inverse() * b;
  AndersonAcceleration aa(3);
  VecXd x = VecXd::Zero(3);
  for (int i = 0; i < 5; ++i) {
    const VecXd g = M * x + b;
    aa.push(x, g);
    x = aa.ready() ? aa.extrapolate() : g;
  }
  EXPECT_LT((x - fixed).norm(), 1e-9 * fixed.norm());
  // Plain iteration is far from it after the same number of steps.
  VecXd y = VecXd::Zero(3);
  for (int i = 0; i < 5; ++i) y = M * y + b;
  EXPECT_GT((y - fixed).norm(), 1e-2 * fixed.norm());
}

TEST(Anderson, RejectsBadInput) {
  EXPECT_THROW(AndersonAcceleration(0), InvalidInput);
  AndersonAcceleration aa(2);
  EXPECT_THROW(aa.push(VecXd::Zero(3), VecXd::Zero(2)), InvalidInput);
  aa.push(VecXd::Zero(3), VecXd::Ones(3));
  EXPECT_THROW(aa.push(VecXd::Zero(4), VecXd::Zero(4)), InvalidInput);
  EXPECT_FALSE(aa.ready());
  aa.clear();
  aa.push(VecXd::Zero(4), VecXd::Ones(4));
  EXPECT_FALSE(aa.ready());
}
