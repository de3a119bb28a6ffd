#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "framefield/core/error.h"
#include <Eigen/SVD>

#include "framefield/deform/barrier.h"
#include "framefield/deform/detail/rotation_fit.h"
#include "framefield/deform/injectivity.h"
#include "framefield/deform/lbfgs.h"

namespace framefield {
namespace {

Mat2 random_matrix(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  Mat2 M;
  M << u(rng), u(rng), u(rng), u(rng);
  return M;
}

TEST(NearestRotation, IsTheKabschRotationOfAnySign) {
  // As from an SVD with the smallest singular value's sign turned where det H < 0,
  // for general, reflecting and nearly planar H (a surface patch: one tiny singular
  // value) with strong anisotropy.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 300; ++i) {
    Mat3 H;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) H(r, c) = u(rng);
    if (i % 3 == 1) H.col(2) *= 1e-7;  // nearly planar points
    if (i % 5 == 2) H.col(0) *= 25.0;  // anisotropic
    Eigen::JacobiSVD<Mat3> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Mat3 D = Mat3::Identity();
    D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
    const Mat3 expected = svd.matrixU() * D * svd.matrixV().transpose();
    const Mat3 R = detail::nearest_rotation(H);
    EXPECT_LT((R - expected).norm(), 1e-7) << "case " << i;
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    EXPECT_LT((R.transpose() * R - Mat3::Identity()).norm(), 1e-12);
  }
  EXPECT_LT((detail::nearest_rotation(Mat3::Zero()) - Mat3::Identity()).norm(), 1e-15);
}

TEST(SignedSvd, ReconstructsAndKeepsTheSign) {
  std::mt19937 rng(3);
  for (int i = 0; i < 200; ++i) {
    const Mat2 M = random_matrix(rng);
    const SignedSvd2 d = signed_svd(M);
    EXPECT_LT((d.U * Vec2(d.s1, d.s2).asDiagonal() * d.V.transpose() - M).norm(), 1e-12);
    EXPECT_NEAR(d.U.determinant(), 1.0, 1e-12);
    EXPECT_NEAR(d.V.determinant(), 1.0, 1e-12);
    EXPECT_GE(d.s1, std::abs(d.s2) - 1e-15);
    EXPECT_EQ(d.s2 < 0.0, M.determinant() < 0.0);
  }
}

TEST(InjectivityBarrier, ZeroAboveTheThresholdUnboundedAtCollapse) {
  EXPECT_EQ(injectivity_barrier(Mat2::Identity(), 0.25, nullptr), 0.0);
  Mat2 g;
  EXPECT_EQ(injectivity_barrier(0.3 * Mat2::Identity(), 0.25, &g), 0.0);
  EXPECT_EQ(g.norm(), 0.0);
  double last = 0.0;
  for (double s : {0.2, 0.1, 1e-2, 1e-4, 1e-8}) {
    const double b = injectivity_barrier(Vec2(1.0, s).asDiagonal(), 0.25, nullptr);
    EXPECT_GT(b, last);
    last = b;
  }
  EXPECT_GT(last, 1e13);
  EXPECT_EQ(injectivity_barrier(Vec2(1.0, -0.5).asDiagonal(), 0.25, nullptr),
            std::numeric_limits<double>::infinity());
  EXPECT_EQ(injectivity_barrier(Mat2::Zero(), 0.25, nullptr),
            std::numeric_limits<double>::infinity());
}

TEST(InjectivityBarrier, GradientMatchesFiniteDifferences) {
  std::mt19937 rng(5);
  int checked = 0;
  for (int i = 0; i < 400 && checked < 40; ++i) {
    const Mat2 M = 0.3 * random_matrix(rng);
    Mat2 g;
    const double b = injectivity_barrier(M, 0.25, &g);
    if (!std::isfinite(b) || b == 0.0) continue;
    ++checked;
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 2; ++c) {
        const double h = 1e-7 * std::max(1.0, std::abs(M(r, c)));
        Mat2 P = M, Q = M;
        P(r, c) += h;
        Q(r, c) -= h;
        const double fd =
            (injectivity_barrier(P, 0.25, nullptr) - injectivity_barrier(Q, 0.25, nullptr)) /
            (2 * h);
        EXPECT_NEAR(g(r, c), fd, 1e-5 * std::max(1.0, std::abs(fd))) << M;
      }
  }
  EXPECT_GE(checked, 20);
}

TEST(MaxStep, IsTheFirstDegeneracy) {
  // Vertex 2 of a unit right triangle moves straight down: the area vanishes at a = 0.5.
  MatXd P(3, 3), D = MatXd::Zero(3, 3);
  P << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  MatXi F(1, 3);
  F << 0, 1, 2;
  D(2, 1) = -2.0;
  EXPECT_NEAR(max_step_keeping_orientation_2d(P, D, F), 0.5, 1e-14);
  MatXd N(1, 3);
  N << 0, 0, 1;
  EXPECT_NEAR(max_step_keeping_orientation(P, D, F, N), 0.5, 1e-14);
  // A rotation about the normal never degenerates it.
  MatXd R = MatXd::Zero(3, 3);
  R.row(1) << 0, 1, 0;
  R.row(2) << -1, 0, 0;
  EXPECT_TRUE(std::isinf(max_step_keeping_orientation_2d(P, 0.1 * R, F)));
  // An inverted start gives 0.
  MatXd Q = P;
  Q.row(2) << 0, -1, 0;
  EXPECT_EQ(max_step_keeping_orientation_2d(Q, D, F), 0.0);
}

TEST(LbfgsHistory, SolvesAQuadraticInAsManyStepsAsDimensions) {
  // E = 1/2 x^T A x - b^T x with exact line searches: BFGS ends in n steps.
  const int n = 5;
  MatXd A = MatXd::Random(n, n);
  A = A * A.transpose() + MatXd::Identity(n, n);
  const VecXd b = VecXd::LinSpaced(n, 1.0, 2.0);
  LbfgsHistory h(n);
  VecXd x = VecXd::Zero(n);
  const auto identity = [](const VecXd& g) { return g; };
  for (int k = 0; k < n; ++k) {
    const VecXd g = A * x - b;
    const VecXd d = h.direction(g, identity);
    const double a = -g.dot(d) / d.dot(A * d);
    const VecXd s = a * d;
    x += s;
    h.push(s, A * s);
  }
  EXPECT_LT((A * x - b).norm(), 1e-9);
  EXPECT_FALSE(h.push(VecXd::Ones(n), -VecXd::Ones(n)));  // s.y < 0 is skipped
  EXPECT_THROW(LbfgsHistory(0), InvalidInput);
}

}  // namespace
}  // namespace framefield
