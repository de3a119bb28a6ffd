// The quad metrics of issue 8 §6 on cases whose answers are known by hand: planar grids of
// quads on a planar triangle mesh with a constant frame field.

#include "framefield/surface/quad_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "framefield/core/primitives.h"
#include "framefield/surface/surface_distance.h"
#include "test_checks.h"

using namespace framefield;

namespace {

constexpr double kPi = 3.14159265358979323846;

// nx x ny quads with corners p0 + i a + j b (counter-clockwise for det[a b] > 0).
QuadMesh quad_grid(int nx, int ny, const Vec3& p0, const Vec3& a, const Vec3& b) {
  QuadMesh q;
  q.V.resize((nx + 1) * (ny + 1), 3);
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) q.V.row(j * (nx + 1) + i) = (p0 + i * a + j * b).transpose();
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int v = j * (nx + 1) + i;
      q.quads.push_back({v, v + 1, v + nx + 2, v + nx + 1});
    }
  return q;
}

// The same world frame (u, v) on every face.
FrameField constant_field(const TriMesh& m, const Vec3& u, const Vec3& v) {
  MatXd U(m.num_faces(), 3), W(m.num_faces(), 3);
  for (int f = 0; f < m.num_faces(); ++f) {
    U.row(f) = u.transpose();
    W.row(f) = v.transpose();
  }
  return frame_field_from_vectors(m, U, W);
}

TEST(QuadMetrics, QuadsShapedLikeTheFramesFitExactlyAndAreAligned) {
  const TriMesh m = make_grid(8, 8, 4.0, 2.0);
  // Frames 2 x 1; quads 0.5 x 0.25: the same shape at one global scale (1/4).
  const FrameField field = constant_field(m, Vec3(2, 0, 0), Vec3(0, 1, 0));
  const QuadMesh q = quad_grid(8, 8, Vec3::Zero(), Vec3(0.5, 0, 0), Vec3(0, 0.25, 0));
  const QuadMetrics r = measure_quad_mesh(q, m, field);
  EXPECT_EQ(r.quads, 64);
  EXPECT_EQ(r.non_quads, 0);
  EXPECT_EQ(r.irregular_vertices, 0);
  EXPECT_NEAR(r.frame_fit_error, 0.0, 1e-9);
  EXPECT_NEAR(r.frame_fit_scale, 4.0, 1e-9);
  EXPECT_NEAR(r.edge_alignment_deg, 0.0, 1e-6);
  EXPECT_NEAR(r.min_angle_deg, 90.0, 1e-9);
  EXPECT_NEAR(r.hausdorff_max_percent, 0.0, 1e-9);
  EXPECT_NEAR(r.hausdorff_mean_percent, 0.0, 1e-9);
}

TEST(QuadMetrics, EveryLabellingOfTheQuadIsTried) {
  // The quads are the frames turned by 90 degrees: another labelling of the same cell.
  const TriMesh m = make_grid(8, 8, 2.0, 4.0);
  const FrameField field = constant_field(m, Vec3(2, 0, 0), Vec3(0, 1, 0));
  const QuadMesh q = quad_grid(8, 8, Vec3::Zero(), Vec3(0.25, 0, 0), Vec3(0, 0.5, 0));
  EXPECT_GT(measure_quad_mesh(q, m, field).frame_fit_error, 0.1);  // not the frame's shape
  const FrameField turned = constant_field(m, Vec3(0, 2, 0), Vec3(-1, 0, 0));
  EXPECT_NEAR(measure_quad_mesh(q, m, turned).frame_fit_error, 0.0, 1e-9);
}

TEST(QuadMetrics, SquaresAgainstTwoByOneFramesHaveTheHandComputedError) {
  // M = F^-1 Q = diag(1/2, 1) q; least squares s = (1/2 + 1) / (1/4 + 1) = 1.2 / q;
  // ||diag(0.6, 1.2) - I||_F = sqrt(0.16 + 0.04).
  const TriMesh m = make_grid(8, 8, 2.0, 2.0);
  const FrameField field = constant_field(m, Vec3(2, 0, 0), Vec3(0, 1, 0));
  const QuadMesh q = quad_grid(4, 4, Vec3::Zero(), Vec3(0.5, 0, 0), Vec3(0, 0.5, 0));
  const QuadMetrics r = measure_quad_mesh(q, m, field);
  EXPECT_NEAR(r.frame_fit_error, std::sqrt(0.2), 1e-9);
  EXPECT_NEAR(r.frame_fit_scale, 1.2 / 0.5, 1e-9);
}

TEST(QuadMetrics, EdgesTurnedByTenDegreesAreTenDegreesOff) {
  const TriMesh m = make_grid(10, 10, 4.0, 4.0);
  const FrameField field = constant_field(m, Vec3(1, 0, 0), Vec3(0, 1, 0));
  const double t = 10.0 * kPi / 180.0;
  const Vec3 a(0.3 * std::cos(t), 0.3 * std::sin(t), 0), b(-0.3 * std::sin(t), 0.3 * std::cos(t), 0);
  const QuadMesh q = quad_grid(6, 6, Vec3(1.5, 0.5, 0), a, b);
  const QuadMetrics r = measure_quad_mesh(q, m, field);
  EXPECT_NEAR(r.edge_alignment_deg, 10.0, 1e-6);
  // A rotation of the frame's shape: after the best scale (cos(10 deg) / 0.3) the error is
  // ||cos(t) R(t) - I||_F = sqrt(2) sin(t).
  EXPECT_NEAR(r.frame_fit_error, std::sqrt(2.0) * std::sin(t), 1e-9);
}

TEST(QuadMetrics, ParallelogramsHaveTheirCornerAngle) {
  const TriMesh m = make_grid(10, 10, 4.0, 4.0);
  const FrameField field = constant_field(m, Vec3(1, 0, 0), Vec3(0, 1, 0));
  const double t = 60.0 * kPi / 180.0;
  const QuadMesh q = quad_grid(4, 4, Vec3(0.5, 0.5, 0), Vec3(0.5, 0, 0),
                               Vec3(0.5 * std::cos(t), 0.5 * std::sin(t), 0));
  EXPECT_NEAR(measure_quad_mesh(q, m, field).min_angle_deg, 60.0, 1e-9);
}

TEST(QuadMetrics, HausdorffOfAnOffsetPlaneIsTheOffset) {
  const TriMesh m = make_grid(10, 10, 3.0, 4.0);  // diagonal 5
  const FrameField field = constant_field(m, Vec3(1, 0, 0), Vec3(0, 1, 0));
  const QuadMesh q = quad_grid(6, 8, Vec3(0, 0, 0.1), Vec3(0.5, 0, 0), Vec3(0, 0.5, 0));
  const QuadMetrics r = measure_quad_mesh(q, m, field);
  EXPECT_NEAR(r.hausdorff_max_percent, 100.0 * 0.1 / 5.0, 1e-9);
  EXPECT_NEAR(r.hausdorff_mean_percent, 100.0 * 0.1 / 5.0, 1e-9);
}

TEST(QuadMetrics, HausdorffSeesTheUncoveredPartOfTheSurface) {
  // Quads cover [0, 2] x [0, 4] of a 3 x 4 plane: the far side is 1 away, on one side only.
  const TriMesh m = make_grid(12, 16, 3.0, 4.0);
  const FrameField field = constant_field(m, Vec3(1, 0, 0), Vec3(0, 1, 0));
  const QuadMesh q = quad_grid(4, 8, Vec3::Zero(), Vec3(0.5, 0, 0), Vec3(0, 0.5, 0));
  const QuadMetrics r = measure_quad_mesh(q, m, field);
  EXPECT_NEAR(r.hausdorff_max_percent, 100.0 * 1.0 / 5.0, 1e-9);
  // The mean from the plane to the quads: a third of the plane at mean distance 0.5.
  EXPECT_NEAR(r.hausdorff_mean_percent, 100.0 * 0.5 * (0.5 / 3.0) / 5.0, 0.05);
}

TEST(SurfaceDistance, NearestPointsMatchABruteForceSearch) {
  const TriMesh m = make_torus(24, 12, 1.0, 0.4);
  const TriangleLocator locator(m.V, m.F);
  for (int i = 0; i < 200; ++i) {
    const Vec3 p(std::sin(1.3 * i) * 2.0, std::cos(0.7 * i) * 2.0, std::sin(0.31 * i) * 1.5);
    double best = 1e300;
    for (int f = 0; f < m.num_faces(); ++f)
      best = std::min(best, (closest_point_on_triangle(p, m.V.row(m.F(f, 0)), m.V.row(m.F(f, 1)),
                                                       m.V.row(m.F(f, 2))) -
                             p)
                                .norm());
    EXPECT_NEAR(locator.nearest(p).distance, best, 1e-12) << "point " << i;
  }
}

TEST(QuadMetrics, BadInputIsRefused) {
  const TriMesh m = make_grid(4, 4);
  const FrameField field = constant_field(m, Vec3(1, 0, 0), Vec3(0, 1, 0));
  test::expect_invalid([&] { measure_quad_mesh(QuadMesh{}, m, field); }, "no face");
  QuadMesh q = quad_grid(2, 2, Vec3::Zero(), Vec3(0.5, 0, 0), Vec3(0, 0.5, 0));
  test::expect_invalid([&] { measure_quad_mesh(q, m, identity_frame_field(3)); }, "frames");
  q.quads[0][2] = 99;
  test::expect_invalid([&] { measure_quad_mesh(q, m, field); }, "vertex 99");
  q = quad_grid(2, 2, Vec3::Zero(), Vec3(0.5, 0, 0), Vec3(0, 0.5, 0));
  q.V(0, 0) = std::nan("");
  test::expect_invalid([&] { measure_quad_mesh(q, m, field); }, "not finite");
}

}  // namespace
