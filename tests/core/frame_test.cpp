#include "framefield/core/frame.h"

#include <gtest/gtest.h>

#include <random>

#include "framefield/core/error.h"

using namespace framefield;

namespace {
Mat2 random_frame(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (;;) {
    Mat2 A;
    A << u(rng), u(rng), u(rng), u(rng);
    if (A.determinant() > 0.1) return A;
  }
}
}  // namespace

TEST(Frame, DecompositionReconstructsTheFrameUpToQuarterTurns) {
  std::mt19937 rng(1);
  for (int i = 0; i < 200; ++i) {
    const Mat2 A = random_frame(rng);
    const CrossTensor ct = decompose_frame(A);
    EXPECT_TRUE(is_spd(ct.W));
    EXPECT_NEAR((ct.W - ct.W.transpose()).norm(), 0.0, 1e-12);
    EXPECT_GE(ct.theta, 0.0);
    EXPECT_LT(ct.theta, 0.5 * kPi);
    const Mat2 B = compose_frame(ct.theta, ct.W);
    // A = B R(k pi / 2) for some k.
    bool found = false;
    for (int k = 0; k < 4; ++k)
      if ((B * rotation(k * 0.5 * kPi) - A).norm() < 1e-10) found = true;
    EXPECT_TRUE(found);
  }
}

TEST(Frame, DecompositionIgnoresOrderAndSign) {
  std::mt19937 rng(2);
  for (int i = 0; i < 100; ++i) {
    const Mat2 A = random_frame(rng);
    const CrossTensor ref = decompose_frame(A);
    Mat2 swapped, negated, both;
    swapped << A.col(1), A.col(0);
    negated << -A.col(0), A.col(1);
    both << -A.col(1), -A.col(0);
    for (const Mat2& B : {swapped, negated, both, Mat2(-A)}) {
      const CrossTensor ct = decompose_frame(B);
      EXPECT_NEAR((ct.W - ref.W).norm(), 0.0, 1e-10);
      EXPECT_NEAR(wrap_centered(ct.theta - ref.theta, 0.5 * kPi), 0.0, 1e-10);
    }
  }
}

TEST(Frame, OrthonormalFrameIsAPureCross) {
  const CrossTensor ct = decompose_frame(rotation(0.3));
  EXPECT_NEAR((ct.W - Mat2::Identity()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(ct.theta, 0.3, 1e-12);
}

TEST(Frame, TensorTransportIsOrthogonalAndMatchesConjugation) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int i = 0; i < 50; ++i) {
    const double a = u(rng);
    const Mat3 T = tensor_transport(a);
    EXPECT_NEAR((T * T.transpose() - Mat3::Identity()).norm(), 0.0, 1e-12);
    Mat2 W;
    W << 2.0, 0.3, 0.3, 0.7;
    const Mat2 R = rotation(a);
    EXPECT_NEAR((coords_to_tensor(T * tensor_to_coords(W)) - R * W * R.transpose()).norm(), 0.0,
                1e-12);
  }
}

TEST(Frame, SpdSqrt) {
  Mat2 S;
  S << 4.0, 1.0, 1.0, 3.0;
  const Mat2 r = spd_sqrt(S);
  EXPECT_NEAR((r * r - S).norm(), 0.0, 1e-12);
  EXPECT_TRUE(is_spd(r));
}

TEST(Frame, RejectsDegenerateFrames) {
  Mat2 parallel;
  parallel << 1, 2, 1, 2;
  EXPECT_THROW(decompose_frame(parallel), InvalidInput);
  EXPECT_THROW(decompose_frame(Mat2::Zero()), InvalidInput);
  Mat2 nan = Mat2::Identity();
  nan(0, 1) = std::nan("");
  EXPECT_THROW(decompose_frame(nan), InvalidInput);
}
