#include "framefield/param/integer_rounding.h"

#include <gtest/gtest.h>

#include <cmath>

#include "framefield/core/error.h"

using namespace framefield;

TEST(IntegerRounding, DecoupledUnknownsRoundToTheNearestInteger) {
  const MatXd S = Eigen::Vector3d(1.0, 2.0, 4.0).asDiagonal();
  const VecXd g = S * Eigen::Vector3d(2.4, -1.6, 0.51);
  const VecXd x = round_integers_greedily(S, g, "test");
  EXPECT_EQ(x, Eigen::Vector3d(2.0, -2.0, 1.0));
}

TEST(IntegerRounding, CoupledUnknownsFollowTheFirstRounded) {
  // Strongly coupled (x0 - x1 costs 100 times more than x0 + x1). The relaxed optimum is
  // (0.4, -0.45): x0 is nearer to an integer, is rounded first (to 0), and x1 follows it to
  // -1 (-0.84 once x0 = 0), where rounding each on its own would give (0, 0).
  MatXd S(2, 2);
  S << 101, -99, -99, 101;  // 100 (x0 - x1)^2 + (x0 + x1)^2, halved
  const VecXd target = Eigen::Vector2d(0.4, -0.45);
  const VecXd x = round_integers_greedily(S, S * target, "test");
  EXPECT_EQ(x, Eigen::Vector2d(0.0, -1.0));
}

TEST(IntegerRounding, ConstraintsHoldAndDependentUnknownsStayInteger) {
  // x2 = x0 + x1 exactly; the relaxed optimum is (0.3, 0.4, 1.4).
  const MatXd S = MatXd::Identity(3, 3);
  const VecXd g = Eigen::Vector3d(0.3, 0.4, 1.4);
  MatXd D(1, 3);
  D << 1, 1, -1;
  const MatXd P = integer_constraint_basis(D, 3);
  ASSERT_EQ(P.cols(), 2);
  const VecXd x = integer_values(P, round_integers_greedily(P.transpose() * S * P,
                                                            P.transpose() * g, "test"), "test");
  EXPECT_EQ(x(2), x(0) + x(1));
  for (int i = 0; i < 3; ++i) EXPECT_EQ(x(i), std::round(x(i)));
  // Redundant (repeated) constraints are fine.
  MatXd D2(2, 3);
  D2 << 1, 1, -1, 2, 2, -2;
  EXPECT_EQ(integer_constraint_basis(D2, 3), P);
}

TEST(IntegerRounding, NonIntegerDependentUnknownIsASolverError) {
  MatXd D(1, 2);
  D << 2, -3;  // 2 x0 = 3 x1: no unit pivot; the larger one is taken, x1 = 2/3 x0
  const MatXd P = integer_constraint_basis(D, 2);
  EXPECT_THROW(integer_values(P, VecXd::Ones(1), "test"), SolverError);
  EXPECT_EQ(integer_values(P, VecXd::Constant(1, 3.0), "test"), Eigen::Vector2d(3.0, 2.0));
}

TEST(IntegerRounding, IndefiniteSystemIsASolverError) {
  MatXd S(2, 2);
  S << 1, 0, 0, -1;
  EXPECT_THROW(round_integers_greedily(S, VecXd::Zero(2), "test"), SolverError);
}
