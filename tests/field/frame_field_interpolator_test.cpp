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
