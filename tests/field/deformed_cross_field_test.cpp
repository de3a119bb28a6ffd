#include "framefield/field/deformed_cross_field.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "field_test_util.h"
#include "framefield/core/error.h"
#include "framefield/core/frame.h"
#include "framefield/core/mesh_io.h"
#include "framefield/core/primitives.h"
#include "framefield/deform/frame_deformer.h"
#include "framefield/field/constraint_sources.h"

using namespace framefield;
using namespace framefield::test;

namespace {

// Mean |residual turning| (radians) of a cross field over the interior edges.
double mean_turning(const TriMesh& m, const VecXd& theta) {
  double sum = 0.0;
  int n = 0;
  for (int e = 0; e < m.num_edges(); ++e) {
    const int f0 = m.EF(e, 0), f1 = m.EF(e, 1);
    if (f1 < 0) continue;
    sum += std::abs(wrap_centered(theta(f0) - theta(f1) - m.transport(e), 0.5 * kPi));
    ++n;
  }
  return sum / n;
}

}  // namespace

// Issue 8 §2 on the reference demo: bumpy_cube, its frame constraints, the deformation,
// then the cross field on the deformed mesh.
TEST(DeformedCrossField, BumpyCubeIsSmoothAndKeepsTheConstrainedFaces) {
  const TriMesh rest = read_mesh(mesh_path("bumpy_cube.off"));
  const FrameConstraints c =
      read_face_constraints_text(mesh_path("bumpy_cube_frame_constraints.txt"), rest);
  const FrameField field = interpolate_frame_field(rest, c);
  const DeformResult d = deform_to_frame_field(rest, field, c.faces, {});
  TriMesh deformed = rest;
  deformed.V = d.V;
  update_geometry(deformed, "deformed");
  const DeformedField df = deformed_frame_field(rest, deformed, field);
  const DeformedCrossField x = deformed_cross_field(deformed, df.frames, c.faces);

  ASSERT_EQ(x.theta.size(), rest.num_faces());
  for (int f : c.faces) ASSERT_EQ(x.theta(f), x.nearest(f)) << f;  // kept exactly
  int agree = 0;
  for (int f = 0; f < rest.num_faces(); ++f) {
    // The nearest cross is the polar rotation, which deform computes its own way.
    if (std::abs(wrap_centered(x.nearest(f) - df.cross(f), 0.5 * kPi)) < 1e-9) ++agree;
    ASSERT_NEAR(x.direction.row(f).norm(), 1.0, 1e-12);
    ASSERT_LT(std::abs(x.direction.row(f).dot(deformed.N.row(f))), 1e-12);
    const Vec2 l = deformed.to_local(f, x.direction.row(f).transpose());
    ASSERT_NEAR(wrap_centered(std::atan2(l(1), l(0)) - x.theta(f), 0.5 * kPi), 0.0, 1e-9);
  }
  EXPECT_GE(agree, rest.num_faces() - d.flipped_triangles);
  const double smooth = mean_turning(deformed, x.theta), near = mean_turning(deformed, x.nearest);
  // Measured: 0.69 degrees against 0.80 for the nearest crosses, 24 + 16 singularities
  // (the reference pipeline's quad mesh has 40 irregular vertices).
  EXPECT_LT(smooth, near);
  EXPECT_LT(smooth * 180 / kPi, 1.0);
  EXPECT_NEAR(x.singularities.total_index_sum, 2.0, 1e-9);
  EXPECT_LT(x.singularities.max_rounding, 1e-9);
  EXPECT_LE(x.singularities.positive + x.singularities.negative, 60);
}

TEST(DeformedCrossField, ConstantFrameOnRotatedGridStaysConstant) {
  TriMesh m = make_grid(6, 6);
  rotate_face_bases(m, random_angles(m.num_faces(), 5));
  FrameField ff;
  ff.theta.resize(m.num_faces());
  ff.W.resize(m.num_faces(), 3);
  for (int f = 0; f < m.num_faces(); ++f) {
    // The global frame diag(2, 0.5) R(0.3), in each face's basis.
    ff.theta(f) = wrap_positive(0.3 - basis_angle(m, f), 0.5 * kPi);
    const Mat2 B = planar_basis(m, f);
    const Mat2 W = B.transpose() * Eigen::Vector2d(2.0, 0.5).asDiagonal() * B;
    ff.W.row(f) << W(0, 0), W(0, 1), W(1, 1);
  }
  const DeformedCrossField x = deformed_cross_field(m, ff, {7});
  for (int f = 0; f < m.num_faces(); ++f) {
    EXPECT_NEAR(wrap_centered(x.theta(f) + basis_angle(m, f) - 0.3, 0.5 * kPi), 0.0, 1e-9);
    EXPECT_NEAR(std::abs(wrap_centered(std::atan2(x.direction(f, 1), x.direction(f, 0)) - 0.3,
                                       0.5 * kPi)),
                0.0, 1e-9);
  }
  EXPECT_EQ(x.singularities.positive + x.singularities.negative, 0);
}

TEST(DeformedCrossField, RejectsBadInput) {
  const TriMesh m = make_grid(3, 3);
  FrameField ff = identity_frame_field(m.num_faces());
  auto expect_invalid = [&](const FrameField& field, const std::vector<int>& faces,
                            const std::string& part) {
    expect_error<InvalidInput>([&] { deformed_cross_field(m, field, faces); }, {part});
  };
  expect_invalid(identity_frame_field(m.num_faces() - 1), {}, "#F");
  FrameField bad = ff;
  bad.theta(4) = std::nan("");
  expect_invalid(bad, {}, "face 4");
  bad = ff;
  bad.W.row(5) << 1.0, 2.0, 1.0;
  expect_invalid(bad, {}, "face 5");
  expect_invalid(ff, {-1}, "constrained_faces[0]");
  expect_invalid(ff, {3, 3}, "repeats");
}
