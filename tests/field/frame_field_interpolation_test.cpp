#include "framefield/field/frame_field_interpolation.h"

#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "field_test_util.h"
#include "framefield/core/error.h"
#include "framefield/core/laplacian.h"
#include "framefield/core/primitives.h"

using namespace framefield;
using namespace framefield::test;

namespace {

// Expects `fn` to throw InvalidInput whose message contains every string in `parts`.
template <class Fn>
void expect_invalid(Fn fn, const std::vector<std::string>& parts) {
  expect_error<InvalidInput>(fn, parts);
}

// Distance of two cross angles modulo pi/2.
double cross_distance(double a, double b) {
  return std::abs(wrap_centered(a - b, 0.5 * kPi));
}

// The world tensor B W B^T of a 3D mesh face (3x3, rank 2).
Mat3 world_tensor(const TriMesh& m, int f, const Mat2& W) {
  Eigen::Matrix<double, 3, 2> B;
  B.col(0) = m.B1.row(f).transpose();
  B.col(1) = m.B2.row(f).transpose();
  return B * W * B.transpose();
}

Mat2 tensor_row(const MatXd& W, int f) {
  Mat2 T;
  T << W(f, 0), W(f, 1), W(f, 1), W(f, 2);
  return T;
}

// Re-expresses frames given in the bases of `from` in the bases of `to` (same geometry).
FrameConstraints rebase(const TriMesh& from, const TriMesh& to, const FrameConstraints& c) {
  FrameConstraints r = c;
  for (size_t i = 0; i < c.faces.size(); ++i) {
    const int f = c.faces[i];
    for (int k = 0; k < 2; ++k)
      r.frames[i].col(k) = to.to_local(f, from.to_world(f, c.frames[i].col(k)));
  }
  return r;
}

// Direct minimiser of sum_e w_e ||x_f0 - block(k_e) x_f1||^2 with the faces of `faces`
// fixed at the rows of X (#C x D): the full D n x D n system with D x D blocks, for the
// cross field (D = 2, block = R(4k)) and for the paper's L^B (D = 3, block = T(k)).
// Assumes every component holds a constraint. Returns #F x D.
template <int D, class BlockFn>
MatXd direct_block_solve(const TriMesh& m, FaceWeights weights, const std::vector<int>& faces,
                         const MatXd& X, BlockFn block) {
  const int nf = m.num_faces();
  const VecXd w = face_edge_weights(m, weights);
  MatXd result = MatXd::Zero(nf, D);
  std::vector<int> index(nf, 0);
  for (size_t i = 0; i < faces.size(); ++i) {
    index[faces[i]] = -1;
    result.row(faces[i]) = X.row(static_cast<Eigen::Index>(i));
  }
  int n = 0;
  for (int f = 0; f < nf; ++f)
    if (index[f] == 0) index[f] = n++;
  std::vector<Triplet> t;
  VecXd rhs = VecXd::Zero(D * n);
  auto add_block = [&](int r, int c, const Eigen::Matrix<double, D, D>& B) {
    for (int i = 0; i < D; ++i)
      for (int j = 0; j < D; ++j) t.emplace_back(D * r + i, D * c + j, B(i, j));
  };
  using MatD = Eigen::Matrix<double, D, D>;
  for (int e = 0; e < m.num_edges(); ++e) {
    const int f0 = m.EF(e, 0), f1 = m.EF(e, 1);
    if (f1 < 0) continue;
    const MatD R = block(m.transport(e));
    const int i0 = index[f0], i1 = index[f1];
    // Gradient of w ||x0 - R x1||^2: blocks [w I, -w R; -w R^T, w R^T R = w I].
    if (i0 >= 0) add_block(i0, i0, w(e) * MatD::Identity());
    if (i1 >= 0) add_block(i1, i1, w(e) * MatD::Identity());
    if (i0 >= 0 && i1 >= 0) {
      add_block(i0, i1, -w(e) * R);
      add_block(i1, i0, -w(e) * R.transpose());
    } else if (i0 >= 0) {
      rhs.segment<D>(D * i0) += w(e) * R * result.row(f1).transpose();
    } else if (i1 >= 0) {
      rhs.segment<D>(D * i1) += w(e) * R.transpose() * result.row(f0).transpose();
    }
  }
  SpMat A(D * n, D * n);
  A.setFromTriplets(t.begin(), t.end());
  EXPECT_LT((SpMat(A.transpose()) - A).norm(), 1e-12 * A.norm());
  Eigen::SimplicialLDLT<SpMat> ldlt(A);
  EXPECT_EQ(ldlt.info(), Eigen::Success);
  const VecXd x = ldlt.solve(rhs);
  for (int f = 0; f < nf; ++f)
    if (index[f] >= 0) result.row(f) = x.segment<D>(D * index[f]).transpose();
  return result;
}

// Test meshes with curvature (nonzero transport) and random face bases.
std::vector<TriMesh> curved_test_meshes() {
  std::vector<TriMesh> meshes = {make_torus(24, 11), make_icosphere(2),
                                 read_mesh(mesh_path("decimated_knight.off"))};
  for (size_t i = 0; i < meshes.size(); ++i)
    rotate_face_bases(meshes[i],
                      random_angles(meshes[i].num_faces(), static_cast<unsigned>(31 + i)));
  return meshes;
}

}  // namespace

TEST(RotateFaceBases, KeepsBasesOrthonormalAndTransportConsistent) {
  TriMesh m = make_torus(10, 7);
  rotate_face_bases(m, random_angles(m.num_faces(), 3));
  for (int f = 0; f < m.num_faces(); ++f) {
    const Vec3 b1 = m.B1.row(f), b2 = m.B2.row(f), n = m.N.row(f);
    EXPECT_NEAR(b1.norm(), 1.0, 1e-12);
    EXPECT_NEAR(b1.dot(n), 0.0, 1e-12);
    EXPECT_GT(b1.cross(b2).dot(n), 0.999);
  }
  for (int e = 0; e < m.num_edges(); ++e) {
    const Vec3 d = (m.V.row(m.EV(e, 1)) - m.V.row(m.EV(e, 0))).transpose();
    const Vec2 in1 = m.to_local(m.EF(e, 1), d).normalized();
    const Vec2 in0 = m.to_local(m.EF(e, 0), d).normalized();
    EXPECT_NEAR((rotation(m.transport(e)) * in1 - in0).norm(), 0.0, 1e-12);
  }
}

TEST(RotateFaceBases, RejectsBadAngles) {
  TriMesh m = make_grid(2, 2);
  expect_invalid([&] { rotate_face_bases(m, VecXd::Zero(3)); }, {"rotate_face_bases", "angles"});
  VecXd a = VecXd::Zero(m.num_faces());
  a(5) = std::nan("");
  expect_invalid([&] { rotate_face_bases(m, a); }, {"rotate_face_bases", "angles(5)"});
}

TEST(HarmonicTensorField, EqualsThreeScalarHarmonicSolvesOnRotatedGrid) {
  TriMesh m = make_grid(14, 11, 1.0, 0.8);
  rotate_face_bases(m, random_angles(m.num_faces(), 7));
  const int nf = m.num_faces();
  std::mt19937 rng(11);
  std::vector<int> faces = {0, 37, 101, 150, 222, nf - 1};
  std::vector<Mat2> G;  // global tensors
  MatXd W(faces.size(), 3);
  for (size_t i = 0; i < faces.size(); ++i) {
    G.push_back(random_spd(rng));
    const Mat2 B = planar_basis(m, faces[i]);
    const Mat2 L = B.transpose() * G.back() * B;
    W.row(i) << L(0, 0), L(0, 1), L(1, 1);
  }
  const MatXd R = harmonic_tensor_field(m, faces, W);

  // Independent reference: a, b, c of the global tensor, each harmonic with the same weights.
  const SpMat L = face_laplacian(m, FaceWeights::geometric);
  std::vector<int> slot(nf, -1), index(nf, -1);
  for (size_t i = 0; i < faces.size(); ++i) slot[faces[i]] = static_cast<int>(i);
  int n = 0;
  for (int f = 0; f < nf; ++f)
    if (slot[f] < 0) index[f] = n++;
  std::vector<Triplet> t;
  MatXd rhs = MatXd::Zero(n, 3);
  for (int k = 0; k < L.outerSize(); ++k)
    for (SpMat::InnerIterator it(L, k); it; ++it) {
      const int r = static_cast<int>(it.row()), c = static_cast<int>(it.col());
      if (index[r] < 0) continue;
      if (index[c] >= 0) {
        t.emplace_back(index[r], index[c], it.value());
      } else {
        const Mat2& g = G[slot[c]];
        rhs.row(index[r]) -= it.value() * Eigen::RowVector3d(g(0, 0), g(0, 1), g(1, 1));
      }
    }
  SpMat A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  Eigen::SimplicialLDLT<SpMat> ldlt(A);
  ASSERT_EQ(ldlt.info(), Eigen::Success);
  const MatXd X = ldlt.solve(rhs);

  double max_err = 0.0;
  for (int f = 0; f < nf; ++f) {
    const Mat2 B = planar_basis(m, f);
    const Mat2 global = B * tensor_row(R, f) * B.transpose();
    Mat2 expected;
    if (slot[f] >= 0) {
      expected = G[slot[f]];
    } else {
      const Eigen::RowVector3d x = X.row(index[f]);
      expected << x(0), x(1), x(1), x(2);
    }
    max_err = std::max(max_err, (global - expected).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(max_err, 1e-8);
}

TEST(HarmonicTensorField, PreservesSpdForRandomSpdConstraints) {
  // Lemma 5.1, on curved meshes with random bases.
  for (const std::string name : {"torus", "fertility.off"}) {
    TriMesh m = name == "torus" ? make_torus(30, 14) : read_mesh(mesh_path(name));
    rotate_face_bases(m, random_angles(m.num_faces(), 5));
    std::mt19937 rng(17);
    const FrameConstraints c = random_constraints(m, 12, 23);
    MatXd W(c.faces.size(), 3);
    for (size_t i = 0; i < c.faces.size(); ++i) {
      const Mat2 S = random_spd(rng);
      W.row(i) << S(0, 0), S(0, 1), S(1, 1);
    }
    const MatXd R = harmonic_tensor_field(m, c.faces, W);
    ASSERT_EQ(R.rows(), m.num_faces());
    for (size_t i = 0; i < c.faces.size(); ++i)
      EXPECT_LT((R.row(c.faces[i]) - W.row(i)).norm(), 1e-12);
    int not_spd = 0;
    for (int f = 0; f < m.num_faces(); ++f)
      if (!is_spd(tensor_row(R, f))) ++not_spd;
    EXPECT_EQ(not_spd, 0) << name;
  }
}

TEST(SmoothCrossField, OneConstraintOnFlatGridGivesConstantField) {
  TriMesh m = make_grid(12, 12);
  rotate_face_bases(m, random_angles(m.num_faces(), 9));
  const int c = 77;
  const double global = 0.3;
  const VecXd theta = smooth_cross_field(m, {c}, {global - basis_angle(m, c)});
  ASSERT_EQ(theta.size(), m.num_faces());
  double max_err = 0.0;
  for (int f = 0; f < m.num_faces(); ++f) {
    EXPECT_GE(theta(f), 0.0);
    EXPECT_LT(theta(f), 0.5 * kPi);
    max_err = std::max(max_err, cross_distance(theta(f) + basis_angle(m, f), global));
  }
  EXPECT_LT(max_err, 1e-9);
}

TEST(SmoothCrossField, NoConstraintOnFlatGridGivesConstantField) {
  TriMesh m = make_grid(9, 7);
  rotate_face_bases(m, random_angles(m.num_faces(), 4));
  const VecXd theta = smooth_cross_field(m, {}, {});
  const double g0 = theta(0) + basis_angle(m, 0);
  for (int f = 0; f < m.num_faces(); ++f)
    EXPECT_LT(cross_distance(theta(f) + basis_angle(m, f), g0), 1e-7) << f;
}

TEST(SmoothCrossField, NoConstraintGivesANearlySmoothestField) {
  // The smallest eigenvector minimises the relaxed energy; after normalisation its
  // energy must be close to the best of the fields driven by single constraints and
  // far below that of a random field.
  const TriMesh m = make_icosphere(3);
  const VecXd w = face_edge_weights(m, FaceWeights::geometric);
  auto energy = [&](const VecXd& th) {
    double e = 0.0;
    for (int k = 0; k < m.num_edges(); ++k) {
      const int f0 = m.EF(k, 0), f1 = m.EF(k, 1);
      e += w(k) * (1.0 - std::cos(4.0 * (th(f0) - th(f1) - m.transport(k))));
    }
    return e;
  };
  const double free = energy(smooth_cross_field(m, {}, {}));
  double best = 1e300;
  for (int f : {0, 100, 500, 1000})
    best = std::min(best, energy(smooth_cross_field(m, {f}, {0.1})));
  EXPECT_LT(free, 1.05 * best);
  EXPECT_LT(free, 0.05 * energy(random_angles(m.num_faces(), 3)));
}

TEST(InterpolateFrameField, InvariantToRandomBasisRotation) {
  const TriMesh a = read_mesh(mesh_path("bunny_npm.off"));
  TriMesh b = a;
  rotate_face_bases(b, random_angles(b.num_faces(), 21));
  const FrameConstraints ca = random_constraints(a, 6, 8);
  const FrameConstraints cb = rebase(a, b, ca);
  const FrameField fa = interpolate_frame_field(a, ca);
  const FrameField fb = interpolate_frame_field(b, cb);
  double cross_err = 0.0, tensor_err = 0.0;
  for (int f = 0; f < a.num_faces(); ++f) {
    // Cross: world direction of the first arm, compared modulo pi/2 in a's basis.
    const Vec3 arm = b.to_world(f, Vec2(std::cos(fb.theta(f)), std::sin(fb.theta(f))));
    const Vec2 in_a = a.to_local(f, arm);
    cross_err = std::max(cross_err, cross_distance(std::atan2(in_a(1), in_a(0)), fa.theta(f)));
    tensor_err =
        std::max(tensor_err, (world_tensor(a, f, fa.tensor(f)) - world_tensor(b, f, fb.tensor(f)))
                                 .cwiseAbs()
                                 .maxCoeff());
  }
  EXPECT_LT(cross_err, 1e-7);
  EXPECT_LT(tensor_err, 1e-9);
}

TEST(InterpolateFrameField, KeepsConstraintsAndFreeComponentsGetDefaults) {
  // Two disjoint grids; only the first has constraints.
  const TriMesh g = make_grid(5, 5);
  MatXd V(2 * g.num_vertices(), 3);
  V << g.V, g.V.rowwise() + Eigen::RowVector3d(3.0, 0.0, 0.0);
  MatXi F(2 * g.num_faces(), 3);
  F << g.F, g.F.array() + g.num_vertices();
  const TriMesh m = make_tri_mesh(V, F, "two grids");
  FrameConstraints c;
  c.faces = {3, 20};
  c.frames = {(Mat2() << 2.0, 0.5, 0.0, 1.0).finished(), (Mat2() << 1.0, 0.0, 0.3, 0.7).finished()};
  const FrameField field = interpolate_frame_field(m, c);
  for (size_t i = 0; i < c.faces.size(); ++i) {
    const CrossTensor ct = decompose_frame(c.frames[i]);
    EXPECT_LT(cross_distance(field.theta(c.faces[i]), ct.theta), 1e-12);
    EXPECT_LT((field.tensor(c.faces[i]) - ct.W).norm(), 1e-12);
  }
  const int nf = g.num_faces();
  for (int f = nf; f < 2 * nf; ++f) {
    EXPECT_LT((field.tensor(f) - Mat2::Identity()).norm(), 1e-15);
    EXPECT_LT(
        cross_distance(field.theta(f) + basis_angle(m, f), field.theta(nf) + basis_angle(m, nf)),
        1e-7);
  }
  for (int f = 0; f < nf; ++f) EXPECT_TRUE(is_spd(field.tensor(f)));
}

TEST(SmoothCrossField, RejectsBadInput) {
  const TriMesh m = make_grid(3, 3);
  const int nf = m.num_faces();
  expect_invalid([&] { smooth_cross_field(m, {1, 2}, {0.0}); }, {"smooth_cross_field", "theta"});
  expect_invalid(
      [&] {
        smooth_cross_field(m, {1, nf}, {0.0, 0.0});
      },
      {"smooth_cross_field", "faces[1]", std::to_string(nf)});
  expect_invalid([&] { smooth_cross_field(m, {-1}, {0.0}); }, {"faces[0]", "out of range"});
  expect_invalid(
      [&] {
        smooth_cross_field(m, {4, 2, 4}, {0.0, 0.0, 0.0});
      },
      {"faces[2]", "repeats faces[0]"});
  expect_invalid(
      [&] {
        smooth_cross_field(m, {4, 2}, {0.0, std::nan("")});
      },
      {"theta[1]", "face 2", "not finite"});
}

TEST(HarmonicTensorField, RejectsBadInput) {
  const TriMesh m = make_grid(3, 3);
  const int nf = m.num_faces();
  MatXd I(1, 3);
  I << 1, 0, 1;
  MatXd I2(2, 3);
  I2 << 1, 0, 1, 1, 0, 1;
  expect_invalid([&] { harmonic_tensor_field(m, {}, MatXd(0, 3)); },
                 {"harmonic_tensor_field", "no constrained face"});
  expect_invalid([&] { harmonic_tensor_field(m, {1, 2}, I); }, {"harmonic_tensor_field", "W"});
  expect_invalid([&] { harmonic_tensor_field(m, {1}, MatXd::Ones(1, 2)); }, {"1 x 2"});
  expect_invalid([&] { harmonic_tensor_field(m, {0, nf + 3}, I2); }, {"faces[1]", "out of range"});
  expect_invalid([&] { harmonic_tensor_field(m, {5, 5}, I2); }, {"faces[1]", "repeats"});
  MatXd nan = I2;
  nan(1, 2) = std::nan("");
  expect_invalid([&] { harmonic_tensor_field(m, {0, 1}, nan); }, {"W row 1", "not finite"});
  MatXd indefinite = I2;
  indefinite.row(1) << 1.0, 2.0, 1.0;
  expect_invalid(
      [&] {
        harmonic_tensor_field(m, {0, 7}, indefinite);
      },
      {"W row 1", "face 7", "not positive definite"});
  MatXd negative = I2;
  negative.row(0) << -1.0, 0.0, -1.0;
  expect_invalid([&] { harmonic_tensor_field(m, {0, 7}, negative); }, {"W row 0"});
}

TEST(InterpolateFrameField, RejectsBadInput) {
  const TriMesh m = make_grid(3, 3);
  FrameConstraints c;
  expect_invalid([&] { interpolate_frame_field(m, c); },
                 {"interpolate_frame_field", "no constraint"});
  c.faces = {0, 1};
  c.frames = {Mat2::Identity()};
  expect_invalid([&] { interpolate_frame_field(m, c); }, {"constraints.frames"});
  c.frames.push_back(Mat2::Identity());
  c.faces = {0, 99};
  expect_invalid([&] { interpolate_frame_field(m, c); },
                 {"interpolate_frame_field", "constraints.faces[1]", "99"});
  c.faces = {2, 2};
  expect_invalid([&] { interpolate_frame_field(m, c); }, {"constraints.faces[1]", "repeats"});
  c.faces = {2, 3};
  c.frames[1] << 1.0, 2.0, 1.0, 2.0;  // parallel vectors
  expect_invalid([&] { interpolate_frame_field(m, c); },
                 {"interpolate_frame_field", "constraint 1 (face 3)", "parallel"});
  c.frames[1] << 1.0, std::nan(""), 0.0, 1.0;
  expect_invalid([&] { interpolate_frame_field(m, c); }, {"constraint 1", "non-finite"});
}

TEST(HarmonicTensorField, SeparatedSolveEqualsDirectLBSystem) {
  // The trace / complex-anisotropy split is an exact reformulation of the 3n x 3n
  // system of L^B (paper Appendix A) in the coordinates (a, sqrt2 b, c).
  for (const TriMesh& m : curved_test_meshes()) {
    for (FaceWeights weights : {FaceWeights::geometric, FaceWeights::uniform}) {
      const FrameConstraints c = random_constraints(m, 9, 41);
      std::mt19937 rng(43);
      MatXd W(c.faces.size(), 3), X(c.faces.size(), 3);
      for (size_t i = 0; i < c.faces.size(); ++i) {
        const Mat2 S = random_spd(rng);
        W.row(i) << S(0, 0), S(0, 1), S(1, 1);
        X.row(i) = tensor_to_coords(S).transpose();
      }
      InterpolationOptions options;
      options.weights = weights;
      const MatXd R = harmonic_tensor_field(m, c.faces, W, options);
      const MatXd D = direct_block_solve<3>(m, weights, c.faces, X, tensor_transport);
      double err = 0.0;
      for (int f = 0; f < m.num_faces(); ++f) {
        const Vec3 expected = D.row(f).transpose();
        err = std::max(err, (tensor_row(R, f) - coords_to_tensor(expected)).cwiseAbs().maxCoeff());
      }
      EXPECT_LT(err, 1e-9) << m.num_faces() << " faces";
    }
  }
}

TEST(SmoothCrossField, ComplexSolveEqualsDirectRealSystem) {
  // The n x n Hermitian solve for u = exp(4 i theta) against the real 2n x 2n system.
  for (const TriMesh& m : curved_test_meshes()) {
    const FrameConstraints c = random_constraints(m, 9, 47);
    std::vector<double> theta;
    MatXd U(c.faces.size(), 2);
    for (size_t i = 0; i < c.faces.size(); ++i) {
      theta.push_back(decompose_frame(c.frames[i]).theta);
      U.row(i) << std::cos(4.0 * theta.back()), std::sin(4.0 * theta.back());
    }
    const VecXd R = smooth_cross_field(m, c.faces, theta);
    const MatXd D = direct_block_solve<2>(m, FaceWeights::geometric, c.faces, U,
                                          [](double k) { return rotation(4.0 * k); });
    double err = 0.0;
    for (int f = 0; f < m.num_faces(); ++f) {
      // Compare u = |u| exp(4 i theta): the angle alone is ill-conditioned where |u| is small.
      const Vec2 u = D.row(f).transpose();
      const Vec2 expected_dir = u.normalized();
      err = std::max(
          err, u.norm() * (Vec2(std::cos(4.0 * R(f)), std::sin(4.0 * R(f))) - expected_dir).norm());
    }
    EXPECT_LT(err, 1e-9) << m.num_faces() << " faces";
  }
}

TEST(InterpolateFrameField, EqualsSeparateCrossAndTensorSolves) {
  // interpolate_frame_field shares one ordering and one symbolic factorisation between
  // its solves; the result must be that of the two public functions.
  for (const TriMesh& m : curved_test_meshes()) {
    const FrameConstraints c = random_constraints(m, 7, 53);
    std::vector<double> theta;
    MatXd W(c.faces.size(), 3);
    for (size_t i = 0; i < c.faces.size(); ++i) {
      const CrossTensor ct = decompose_frame(c.frames[i]);
      theta.push_back(ct.theta);
      W.row(i) << ct.W(0, 0), ct.W(0, 1), ct.W(1, 1);
    }
    const FrameField field = interpolate_frame_field(m, c);
    const VecXd cross = smooth_cross_field(m, c.faces, theta);
    const MatXd tensor = harmonic_tensor_field(m, c.faces, W);
    double cross_err = 0.0;
    for (int f = 0; f < m.num_faces(); ++f)
      cross_err = std::max(cross_err, cross_distance(field.theta(f), cross(f)));
    EXPECT_LT(cross_err, 1e-12);
    EXPECT_LT((field.W - tensor).cwiseAbs().maxCoeff(), 1e-12);
  }
}
