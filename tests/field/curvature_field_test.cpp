#include "framefield/field/curvature_field.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "field_test_util.h"
#include "framefield/core/error.h"
#include "framefield/core/frame.h"
#include "framefield/core/mesh_io.h"
#include "framefield/core/primitives.h"
#include "framefield/field/singularities.h"

using namespace framefield;
using namespace framefield::test;

namespace {

int singular_vertices(const Singularities& s) {
  return s.positive + s.negative + s.boundary_positive + s.boundary_negative;
}

// Checks the Poincaré–Hopf sum (interior plus boundary) and returns the singular vertices.
int checked_singularities(const TriMesh& m, const VecXd& theta, const std::string& what) {
  const Singularities s = cross_field_singularities(m, theta);
  EXPECT_LT(s.max_rounding, 1e-9) << what;
  EXPECT_NEAR(s.total_index_sum, euler_characteristic(m), 1e-9) << what;
  return singular_vertices(s);
}

// Per face: the angle (face basis) of its longest boundary edge, NaN without one.
VecXd longest_boundary_edge_angles(const TriMesh& m) {
  VecXd angle = VecXd::Constant(m.num_faces(), std::nan("")), length = VecXd::Zero(m.num_faces());
  for (int e = 0; e < m.num_edges(); ++e) {
    if (!m.is_boundary_edge(e)) continue;
    const int f = m.EF(e, 0);  // EV is oriented as an edge of EF(e, 0)
    const Vec3 d = (m.V.row(m.EV(e, 1)) - m.V.row(m.EV(e, 0))).transpose();
    if (d.norm() <= length(f)) continue;
    length(f) = d.norm();
    angle(f) = std::atan2(d.dot(m.B2.row(f)), d.dot(m.B1.row(f)));
  }
  return angle;
}

}  // namespace

// Issue 8 §1: the scans of the shared data set get at most 300 singular vertices each,
// in the dense field and in the field interpolated from its constraints (what framequad
// --curvature uses). Before: armadillo 5296, horse 2612, bunny scan 3290.
TEST(CurvatureField, ScansHaveAtMost300Singularities) {
  int found = 0;
  for (const char* name : {"armadillo.off", "horse.off", "bunny_stanford_scan.off"}) {
    const std::string path = shared_mesh_path(name);
    if (path.empty()) continue;
    ++found;
    const TriMesh m = read_mesh(path);
    const CurvatureField cf = curvature_frame_field(m);
    EXPECT_LE(checked_singularities(m, cf.field.theta, name), 300) << name;
    ASSERT_FALSE(cf.constraints.faces.empty()) << name;
    const FrameField interpolated = interpolate_frame_field(m, cf.constraints);
    EXPECT_LE(checked_singularities(m, interpolated.theta, std::string(name) + " interpolated"),
              300)
        << name;
  }
  if (found == 0) GTEST_SKIP() << "no scan in the shared data set (" FRAMEFIELD_SHARED_DATA_DIR ")";
}

// The count does not grow with the resolution: fandisk and its 1-to-4 subdivision (the
// same surface) within 25%; before 48 and 206. The target is 30; 26 of the 32
// singularities sit on the model's corners with angle defects of +-80..90 degrees.
TEST(CurvatureField, FandiskSingularitiesDoNotGrowWithResolution) {
  const TriMesh coarse = read_mesh(mesh_path("fandisk.off"));
  const TriMesh fine = subdivide_midpoint(coarse);
  const int n_coarse =
      checked_singularities(coarse, curvature_frame_field(coarse).field.theta, "fandisk");
  const int n_fine =
      checked_singularities(fine, curvature_frame_field(fine).field.theta, "fandisk x4");
  EXPECT_LE(n_coarse, 32);
  EXPECT_LE(std::abs(n_fine - n_coarse), 0.25 * n_coarse) << n_coarse << " vs " << n_fine;
}

TEST(CurvatureField, OpenSurfacesFollowTheBoundaryAndSumToEulerCharacteristic) {
  for (const char* name : {"camelhead.off", "three_peaks.off"}) {
    const TriMesh m = read_mesh(mesh_path(name));
    ASSERT_GT(count_boundary_loops(m), 0) << name;
    const CurvatureField cf = curvature_frame_field(m);
    const VecXd edge_angle = longest_boundary_edge_angles(m);
    int boundary_faces = 0;
    for (int f = 0; f < m.num_faces(); ++f) {
      const double a = edge_angle(f);
      if (!std::isfinite(a)) continue;
      ++boundary_faces;
      EXPECT_NEAR(wrap_centered(cf.field.theta(f) - a, 0.5 * kPi), 0.0, 1e-9) << name << f;
      EXPECT_EQ(cf.confidence(f), 1.0);
    }
    EXPECT_GT(boundary_faces, 10) << name;
    EXPECT_LE(checked_singularities(m, cf.field.theta, name), 100) << name;
    // The constraints hold every boundary face, so the interpolated field follows it too.
    const FrameField interpolated = interpolate_frame_field(m, cf.constraints);
    for (int f = 0; f < m.num_faces(); ++f) {
      const double a = edge_angle(f);
      if (std::isfinite(a)) {
        EXPECT_NEAR(wrap_centered(interpolated.theta(f) - a, 0.5 * kPi), 0.0, 1e-9) << f;
      }
    }
    checked_singularities(m, interpolated.theta, std::string(name) + " interpolated");
  }
}

TEST(CurvatureField, FlatSquareGivesTheAxisFieldWithFourCorners) {
  // No curvature: the boundary alone sets the field, constant along the axes; the four
  // 90-degree corners carry boundary index 1/4 each and nothing else is singular.
  TriMesh m = make_grid(8, 8, 2.0, 1.0);
  rotate_face_bases(m, random_angles(m.num_faces(), 3));
  const CurvatureField cf = curvature_frame_field(m);
  EXPECT_TRUE(cf.constraints.faces.empty());  // nothing is curved: no confident face
  for (int f = 0; f < m.num_faces(); ++f)
    EXPECT_NEAR(wrap_centered(cf.field.theta(f) + basis_angle(m, f), 0.5 * kPi), 0.0, 1e-6) << f;
  const Singularities s = cross_field_singularities(m, cf.field.theta);
  EXPECT_EQ(s.positive + s.negative, 0);
  EXPECT_EQ(s.boundary_positive, 4);
  EXPECT_EQ(s.boundary_negative, 0);
  EXPECT_NEAR(s.total_index_sum, 1.0, 1e-12);
}

TEST(CurvatureField, CylinderFollowsTheCircumferenceWithLengthR) {
  const double r = 0.5;
  const TriMesh m = make_cylinder(48, 20, r);
  CurvatureConstraintOptions o;
  o.max_length = 10.0;
  const CurvatureField cf = curvature_frame_field(m, o);
  EXPECT_EQ(checked_singularities(m, cf.field.theta, "cylinder"), 0);
  int checked = 0, interior = 0;
  for (int f = 0; f < m.num_faces(); ++f) {
    EXPECT_NEAR(cf.curvature.k1(f), 1.0 / r, 0.05 / r) << f;
    Vec3 ctr = Vec3::Zero();
    for (int q = 0; q < 3; ++q) ctr += m.V.row(m.F(f, q)).transpose() / 3.0;
    if (ctr(2) < 0.3 || ctr(2) > 1.7) continue;  // away from the open rims
    ++interior;
    const Mat2 frame = cf.field.frame(f);
    // One frame vector is circumferential with length r (1 / k1).
    for (int k = 0; k < 2; ++k) {
      const Vec3 d = m.to_world(f, frame.col(k));
      if (std::abs(d.normalized()(2)) < 0.05) {
        ++checked;
        EXPECT_NEAR(d.norm(), r, 0.05 * r) << f;
      }
    }
  }
  EXPECT_EQ(checked, interior);
  EXPECT_GT(interior, 1000);
}

TEST(CurvatureField, CurvatureAtScaleIgnoresNoise) {
  // A sphere with 0.5% radial noise: from the 1-ring the curvature looks anisotropic on
  // most faces; at 5% of the diagonal it is nearly umbilic again.
  TriMesh m = make_icosphere(4);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.005, 0.005);
  for (int v = 0; v < m.num_vertices(); ++v) m.V.row(v) *= 1.0 + u(rng);
  update_geometry(m);
  auto mean_anisotropy = [&](const FaceCurvature& k) {
    double s = 0.0;
    for (int f = 0; f < m.num_faces(); ++f) s += (k.k1(f) - k.k2(f)) / k.k1(f);
    return s / m.num_faces();
  };
  const double ring = mean_anisotropy(face_curvature(m, 0));
  const double scaled = mean_anisotropy(face_curvature_at_scale(m, 0.05 * m.bbox_diagonal()));
  EXPECT_GT(ring, 0.3);
  EXPECT_LT(scaled, 0.1 * ring);
  EXPECT_TRUE(curvature_constraints(m).faces.empty());
}

TEST(CurvatureField, RejectsBadOptions) {
  const TriMesh m = make_icosphere(1);
  auto expect_invalid = [&](const CurvatureConstraintOptions& o, const std::string& part) {
    expect_error<InvalidInput>([&] { curvature_frame_field(m, o); }, {part});
  };
  CurvatureConstraintOptions o;
  o.curvature_radius = 0.0;
  expect_invalid(o, "curvature_radius");
  o = {};
  o.curvature_radius = std::nan("");
  expect_invalid(o, "curvature_radius");
  o = {};
  o.alignment_length = 2.0;
  expect_invalid(o, "alignment_length");
  o = {};
  o.confident_anisotropy = -1.0;
  expect_invalid(o, "confident_anisotropy");
  o = {};
  o.anisotropy = -0.1;
  expect_invalid(o, "anisotropy");
  for (double radius : {0.0, -1.0, std::nan(""), HUGE_VAL})
    expect_error<InvalidInput>([&] { face_curvature_at_scale(m, radius); }, {"radius"});
}
