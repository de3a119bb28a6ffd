#include "framefield/param/integer_rounding.h"

#include <gtest/gtest.h>

#include <cmath>

#include "framefield/core/error.h"

using namespace framefield;

TEST(IntegerRounding, DecoupledUnknownsRoundToTheNearestInteger) {
  const MatXd S = Eigen::Vector3d(1.0, 2.0, 4.0).asDiagonal();
  const VecXd g = S * Eigen::Vector3d(2.4, -1.6, 0.51);
  const VecXd x = round_integers_greedily(S, g, MatXd(), "test");
  EXPECT_EQ(x, Eigen::Vector3d(2.0, -2.0, 1.0));
}

TEST(IntegerRounding, CoupledUnknownsFollowTheFirstRounded) {
  // Strongly coupled (x0 - x1 costs 100 times more than x0 + x1). The relaxed optimum is
  // (0.4, -0.45): x0 is nearer to an integer, is rounded first (to 0), and x1 follows it to
  // -1 (-0.84 once x0 = 0), where rounding each on its own would give (0, 0).
  MatXd S(2, 2);
  S << 101, -99, -99, 101;  // 100 (x0 - x1)^2 + (x0 + x1)^2, halved
  const VecXd target = Eigen::Vector2d(0.4, -0.45);
  const VecXd x = round_integers_greedily(S, S * target, MatXd(), "test");
  EXPECT_EQ(x, Eigen::Vector2d(0.0, -1.0));
}

TEST(IntegerRounding, ConstraintsHoldAndDependentUnknownsStayInteger) {
  // x2 = x0 + x1 exactly; the relaxed optimum is (0.3, 0.4, 1.4).
  const MatXd S = MatXd::Identity(3, 3);
  const VecXd g = Eigen::Vector3d(0.3, 0.4, 1.4);
  MatXd D(1, 3);
  D << 1, 1, -1;
  const VecXd x = round_integers_greedily(S, g, D, "test");
  EXPECT_EQ(x(2), x(0) + x(1));
  for (int i = 0; i < 3; ++i) EXPECT_EQ(x(i), std::round(x(i)));
  // Redundant (repeated) constraints are fine.
  MatXd D2(2, 3);
  D2 << 1, 1, -1, 2, 2, -2;
  EXPECT_EQ(round_integers_greedily(S, g, D2, "test"), x);
}

TEST(IntegerRounding, IndefiniteSystemIsASolverError) {
  MatXd S(2, 2);
  S << 1, 0, 0, -1;
  EXPECT_THROW(round_integers_greedily(S, VecXd::Zero(2), MatXd(), "test"), SolverError);
}
