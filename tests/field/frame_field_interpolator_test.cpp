#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "field_test_util.h"
#include "framefield/core/error.h"
#include "framefield/core/frame.h"
#include "framefield/core/mesh_io.h"
#include "framefield/core/primitives.h"
#include "framefield/field/constraint_sources.h"
#include "framefield/field/frame_field_interpolation.h"
#include "framefield/field/frame_field_interpolation_moving.h"

using namespace framefield;
using namespace framefield::test;

namespace {

// Largest difference of two fields: cross angles modulo pi/2, tensor entries relative to
// the largest entry.
double field_difference(const FrameField& a, const FrameField& b) {
  double d = 0.0;
  for (int f = 0; f < a.size(); ++f)
    d = std::max(d, std::abs(wrap_centered(a.theta(f) - b.theta(f), 0.5 * kPi)));
  const double scale = std::max(1.0, a.W.cwiseAbs().maxCoeff());
  return std::max(d, (a.W - b.W).cwiseAbs().maxCoeff() / scale);
}

std::vector<Mat2> random_frames(size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> a(0.0, 2 * kPi);
  std::vector<Mat2> frames(n);
  for (Mat2& fr : frames) fr = random_spd(rng) * rotation(a(rng));
  return frames;
}

// Two grids side by side with no shared edge: a mesh with two components.
TriMesh two_components() {
  const TriMesh a = make_grid(4, 4);
  MatXd V(2 * a.num_vertices(), 3);
  V << a.V, (a.V.rowwise() + Eigen::RowVector3d(3.0, 0.0, 0.0));
  MatXi F(2 * a.num_faces(), 3);
  F << a.F, (a.F.array() + a.num_vertices()).matrix();
  return make_tri_mesh(V, F, "two grids");
}

// The faces whose centroid lies within r of (x, y), with frames that depend on the face.
FrameConstraints disk_constraints(const TriMesh& m, double x, double y, double r) {
  FrameConstraints c;
  for (int f = 0; f < m.num_faces(); ++f) {
    const Eigen::RowVector3d centroid =
        (m.V.row(m.F(f, 0)) + m.V.row(m.F(f, 1)) + m.V.row(m.F(f, 2))) / 3.0;
    if (std::hypot(centroid(0) - x, centroid(1) - y) > r) continue;
    c.faces.push_back(f);
    c.frames.push_back(random_frames(1, static_cast<unsigned>(f))[0]);
  }
  return c;
}

}  // namespace

// Issue 7 §5: new constraint values on the same faces give the field a fresh
// interpolate_frame_field gives.
TEST(FrameFieldInterpolator, NewValuesEqualAFreshInterpolation) {
  const TriMesh m = read_mesh(mesh_path("bumpy_cube.off"));
  const FrameConstraints c =
      read_face_constraints_text(mesh_path("bumpy_cube_frame_constraints.txt"), m);
  const FrameFieldInterpolator interpolator(m, c.faces);
  EXPECT_EQ(interpolator.faces(), c.faces);
  EXPECT_LT(field_difference(interpolator.interpolate(c.frames), interpolate_frame_field(m, c)),
            1e-9);
  for (unsigned seed : {1u, 2u}) {
    FrameConstraints other = c;
    other.frames = random_frames(c.faces.size(), seed);
    const FrameField again = interpolator.interpolate(other.frames);
    const FrameField fresh = interpolate_frame_field(m, other);
    EXPECT_LT(field_difference(again, fresh), 1e-9) << seed;
    // And against the two parts solved on their own (separate code paths).
    FrameField parts;
    std::vector<double> theta;
    MatXd W(static_cast<int>(c.faces.size()), 3);
    for (size_t i = 0; i < c.faces.size(); ++i) {
      const CrossTensor ct = decompose_frame(other.frames[i]);
      theta.push_back(ct.theta);
      W.row(static_cast<int>(i)) << ct.W(0, 0), ct.W(0, 1), ct.W(1, 1);
    }
    parts.theta = smooth_cross_field(m, c.faces, theta);
    parts.W = harmonic_tensor_field(m, c.faces, W);
    EXPECT_LT(field_difference(again, parts), 1e-9) << seed;
    EXPECT_GT(field_difference(again, interpolate_frame_field(m, c)), 0.1);  // values matter
  }
}

TEST(FrameFieldInterpolator, CurvedMeshesWeightsAndUnconstrainedComponents) {
  std::vector<TriMesh> meshes = {read_mesh(mesh_path("3holes.off")), two_components()};
  rotate_face_bases(meshes[0], random_angles(meshes[0].num_faces(), 8));
  for (const TriMesh& m : meshes)
    for (FaceWeights weights : {FaceWeights::geometric, FaceWeights::uniform}) {
      InterpolationOptions o;
      o.weights = weights;
      FrameConstraints c = random_constraints(m, 6, 17);
      if (m.num_faces() == 64) {
        // Constrain only the first grid; the second keeps the defaults.
        for (int& f : c.faces) f %= 32;
        std::sort(c.faces.begin(), c.faces.end());
        c.faces.erase(std::unique(c.faces.begin(), c.faces.end()), c.faces.end());
        c.frames.resize(c.faces.size());
      }
      const FrameFieldInterpolator interpolator(m, c.faces, o);
      for (unsigned seed : {3u, 4u}) {
        c.frames = random_frames(c.faces.size(), seed);
        EXPECT_LT(field_difference(interpolator.interpolate(c.frames),
                                   interpolate_frame_field(m, c, o)),
                  1e-9);
      }
    }
}

TEST(FrameFieldInterpolator, MovesAndRejectsBadInput) {
  const TriMesh m = make_grid(3, 3);
  auto expect_invalid = [](auto fn, const std::vector<std::string>& parts) {
    expect_error<InvalidInput>(fn, parts);
  };
  expect_invalid([&] { FrameFieldInterpolator(m, {}); },
                 {"FrameFieldInterpolator", "no constrained face"});
  expect_invalid([&] { FrameFieldInterpolator(m, {0, 99}); }, {"faces[1]", "99"});
  expect_invalid([&] { FrameFieldInterpolator(m, {2, 2}); }, {"faces[1]", "repeats"});
  FrameFieldInterpolator a(m, {2, 5});
  FrameFieldInterpolator b = std::move(a);
  expect_invalid([&] { b.interpolate({Mat2::Identity()}); }, {"1 frames for 2"});
  Mat2 parallel;
  parallel << 1.0, 2.0, 1.0, 2.0;
  expect_invalid([&] { b.interpolate({Mat2::Identity(), parallel}); },
                 {"interpolate", "frame 1 (face 5)", "parallel"});
  const FrameField f = b.interpolate({Mat2::Identity(), 2.0 * Mat2::Identity()});
  EXPECT_NEAR(f.W(5, 0), 2.0, 1e-12);
}

// Issue 9: a disk dragged over a planar mesh (its faces change at every step) gives the
// batch interpolation's field at every step, with one refactorisation per new set of
// faces and none for new values or another order of the same faces.
TEST(MovingFrameFieldInterpolator, DraggedDiskEqualsTheBatchInterpolation) {
  TriMesh grid = make_grid(16, 12, 1.6, 1.2);
  rotate_face_bases(grid, random_angles(grid.num_faces(), 5));  // still flat
  const auto m = std::make_shared<const TriMesh>(grid);
  for (FaceWeights weights : {FaceWeights::geometric, FaceWeights::uniform}) {
    InterpolationOptions o;
    o.weights = weights;
    MovingFrameFieldInterpolator moving(m, o);
    EXPECT_TRUE(moving.flat());
    int sets = 0;
    std::vector<int> last;
    for (int step = 0; step <= 8; ++step) {
      FrameConstraints c = disk_constraints(*m, 0.4 + 0.1 * step, 0.5 + 0.03 * step, 0.25);
      ASSERT_FALSE(c.faces.empty());
      if (c.faces != last) ++sets;
      last = c.faces;
      EXPECT_LT(field_difference(moving.interpolate(c), interpolate_frame_field(*m, c, o)), 1e-9)
          << "step " << step;
      EXPECT_EQ(moving.refactorisations(), sets);
    }
    // The same faces reversed, new values: no refactorisation, the batch field.
    FrameConstraints c = disk_constraints(*m, 1.2, 0.74, 0.25);
    std::reverse(c.faces.begin(), c.faces.end());
    c.frames = random_frames(c.faces.size(), 99);
    EXPECT_LT(field_difference(moving.interpolate(c), interpolate_frame_field(*m, c, o)), 1e-9);
    EXPECT_EQ(moving.refactorisations(), sets);
  }
}

// A curved surface has no flat gauge (the three systems are factored); a mesh with a
// component left without a constraint gets that component's smoothest field as the batch
// path gives it.
TEST(MovingFrameFieldInterpolator, CurvedMeshesAndUnconstrainedComponents) {
  const auto holes = std::make_shared<const TriMesh>(read_mesh(mesh_path("3holes.off")));
  MovingFrameFieldInterpolator curved(holes);
  EXPECT_FALSE(curved.flat());
  for (unsigned seed : {21u, 22u, 23u}) {
    const FrameConstraints c = random_constraints(*holes, 8, seed);
    EXPECT_LT(field_difference(curved.interpolate(c), interpolate_frame_field(*holes, c)), 1e-9);
  }
  EXPECT_EQ(curved.refactorisations(), 3);

  const auto two = std::make_shared<const TriMesh>(two_components());
  MovingFrameFieldInterpolator split(two);
  EXPECT_TRUE(split.flat());
  FrameConstraints first;  // the first grid only (faces 0-31)
  first.faces = {3, 17, 30};
  first.frames = random_frames(3, 4);
  EXPECT_LT(field_difference(split.interpolate(first), interpolate_frame_field(*two, first)), 1e-9);
  FrameConstraints both = first;
  both.faces.push_back(40);
  both.frames.push_back(2.0 * Mat2::Identity());
  EXPECT_LT(field_difference(split.interpolate(both), interpolate_frame_field(*two, both)), 1e-9);
  std::reverse(first.faces.begin(), first.faces.end());  // the kept fallback, another order
  EXPECT_LT(field_difference(split.interpolate(first), interpolate_frame_field(*two, first)), 1e-9);
}

TEST(MovingFrameFieldInterpolator, RejectsBadInput) {
  const auto m = std::make_shared<const TriMesh>(make_grid(3, 3));
  auto expect_invalid = [](auto fn, const std::vector<std::string>& parts) {
    expect_error<InvalidInput>(fn, parts);
  };
  expect_invalid([&] { MovingFrameFieldInterpolator(nullptr); },
                 {"MovingFrameFieldInterpolator", "no mesh"});
  InterpolationOptions bad;
  bad.weights = static_cast<FaceWeights>(7);
  expect_error<InvalidOption>([&] { MovingFrameFieldInterpolator(m, bad); }, {"weights"});
  MovingFrameFieldInterpolator a(m);
  MovingFrameFieldInterpolator moving = std::move(a);
  FrameConstraints c;
  expect_invalid([&] { moving.interpolate(c); }, {"interpolate", "no constraint"});
  c.faces = {2, 5};
  c.frames = {Mat2::Identity()};
  expect_invalid([&] { moving.interpolate(c); }, {"constraints.faces has 2", "frames has 1"});
  c.frames = {Mat2::Identity(), Mat2::Identity()};
  c.faces = {2, 99};
  expect_invalid([&] { moving.interpolate(c); }, {"constraints.faces[1]", "99", "out of range"});
  c.faces = {5, 5};
  expect_invalid([&] { moving.interpolate(c); }, {"constraints.faces[1]", "repeats"});
  Mat2 parallel;
  parallel << 1.0, 2.0, 1.0, 2.0;
  c.faces = {2, 5};
  c.frames = {Mat2::Identity(), parallel};
  expect_invalid([&] { moving.interpolate(c); }, {"interpolate", "frame 1 (face 5)", "parallel"});
  // After the refusals it still answers.
  c.frames = {Mat2::Identity(), 2.0 * Mat2::Identity()};
  EXPECT_NEAR(moving.interpolate(c).W(5, 0), 2.0, 1e-12);
}
