#include "framefield/field/singularities.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "field_test_util.h"
#include "framefield/core/error.h"
#include "framefield/core/primitives.h"
#include "framefield/field/frame_field_interpolation.h"

using namespace framefield;
using namespace framefield::test;

namespace {

// Distance of x to the nearest multiple of 1/4.
double quarter_residual(double x) {
  return std::abs(4.0 * x - std::round(4.0 * x)) / 4.0;
}

void expect_valid_indices(const TriMesh& m, const Singularities& s, const std::string& what) {
  ASSERT_EQ(s.index.size(), m.num_vertices());
  double worst = 0.0, sum = 0.0;
  int pos = 0, neg = 0;
  for (int v = 0; v < m.num_vertices(); ++v) {
    worst = std::max(worst, quarter_residual(s.index(v)));
    sum += s.index(v);
    pos += s.index(v) > 0.125;
    neg += s.index(v) < -0.125;
  }
  EXPECT_LT(worst, 1e-12) << what;
  // The raw indices (before snapping) must already be multiples of 1/4: a wrong
  // transport sign gives residuals of the order of the angle defects.
  EXPECT_LT(s.max_rounding, 1e-9) << what;
  EXPECT_NEAR(sum, s.index_sum, 1e-9) << what;
  EXPECT_EQ(pos, s.positive) << what;
  EXPECT_EQ(neg, s.negative) << what;
  ASSERT_EQ(s.boundary_index.size(), m.num_vertices());
  double bsum = 0.0;
  for (int v = 0; v < m.num_vertices(); ++v) {
    EXPECT_LT(quarter_residual(s.boundary_index(v)), 1e-12) << what;
    if (!m.boundary_vertex(v)) {
      EXPECT_EQ(s.boundary_index(v), 0.0) << what;
    }
    bsum += s.boundary_index(v);
  }
  EXPECT_NEAR(bsum, s.boundary_index_sum, 1e-9) << what;
  EXPECT_NEAR(s.total_index_sum, euler_characteristic(m), 1e-9) << what;
}

struct ClosedMesh {
  std::string name;
  int genus;
};

TriMesh load(const ClosedMesh& c) {
  if (c.name == "icosphere") return make_icosphere(3);
  if (c.name == "torus") return make_torus(40, 16);
  return read_mesh(mesh_path(c.name));
}

}  // namespace

TEST(CrossFieldSingularities, IndicesAreQuartersAndSumToEulerCharacteristic) {
  const std::vector<ClosedMesh> meshes = {{"icosphere", 0},      {"torus", 1},
                                          {"3holes.off", 3},     {"fertility.off", 4},
                                          {"rocker_arm.off", 1}, {"bunny_npm.off", 0}};
  for (const auto& c : meshes) {
    const TriMesh m = load(c);
    ASSERT_EQ(count_boundary_loops(m), 0) << c.name;
    const int chi = euler_characteristic(m);
    ASSERT_EQ(chi, 2 - 2 * c.genus) << c.name;
    for (unsigned seed = 1; seed <= 2; ++seed) {
      const FrameConstraints fc = random_constraints(m, 2 + 3 * seed, seed);
      const FrameField field = interpolate_frame_field(m, fc);
      const Singularities s = cross_field_singularities(m, field.theta);
      expect_valid_indices(m, s, c.name);
      EXPECT_NEAR(s.index_sum, chi, 1e-9) << c.name << " seed " << seed;
      EXPECT_GT(s.positive + s.negative, 0) << c.name;  // chi != 0 or seeded defects
    }
  }
}

TEST(CrossFieldSingularities, RandomFieldOnCurvedMeshStillGivesQuarters) {
  // A field that is not smooth at all: every vertex may be singular, but each index
  // must still be a multiple of 1/4 (a wrong transport sign breaks this), and the
  // sum is still the Euler characteristic.
  TriMesh m = read_mesh(mesh_path("3holes.off"));
  rotate_face_bases(m, random_angles(m.num_faces(), 2));
  const VecXd theta = 10.0 * random_angles(m.num_faces(), 5);
  const Singularities s = cross_field_singularities(m, theta);
  expect_valid_indices(m, s, "random field");
  EXPECT_NEAR(s.index_sum, -4.0, 1e-9);
  EXPECT_GT(s.positive, 10);
  EXPECT_GT(s.negative, 10);
}

TEST(CrossFieldSingularities, KnownIndicesOnFlatGrid) {
  // Field with global angle k phi / 4 around the centre vertex: index k / 4 there, 0 elsewhere.
  TriMesh m = make_grid(10, 10, 2.0, 2.0);
  rotate_face_bases(m, random_angles(m.num_faces(), 13));
  int centre = -1;
  for (int v = 0; v < m.num_vertices(); ++v)
    if ((m.V.row(v) - Eigen::RowVector3d(1.0, 1.0, 0.0)).norm() < 1e-12) centre = v;
  ASSERT_GE(centre, 0);
  for (int k : {1, -1, 2, -2}) {
    VecXd theta(m.num_faces());
    for (int f = 0; f < m.num_faces(); ++f) {
      Vec3 c = Vec3::Zero();
      for (int i = 0; i < 3; ++i) c += m.V.row(m.F(f, i)).transpose() / 3.0;
      const double phi = std::atan2(c(1) - 1.0, c(0) - 1.0);
      theta(f) = k * phi / 4.0 - basis_angle(m, f);
    }
    const Singularities s = cross_field_singularities(m, theta);
    for (int v = 0; v < m.num_vertices(); ++v)
      EXPECT_NEAR(s.index(v), v == centre ? k / 4.0 : 0.0, 1e-9) << "k " << k << " v " << v;
    EXPECT_EQ(s.positive, k > 0 ? 1 : 0);
    EXPECT_EQ(s.negative, k < 0 ? 1 : 0);
  }
}

TEST(CrossFieldSingularities, SmoothestFieldOnSphereHasPositiveQuarterSingularities) {
  const TriMesh m = make_icosphere(3);
  const Singularities s = cross_field_singularities(m, smooth_cross_field(m, {}, {}));
  expect_valid_indices(m, s, "sphere");
  EXPECT_NEAR(s.index_sum, 2.0, 1e-9);
  EXPECT_GE(s.positive, 8);
  EXPECT_LE(s.negative, s.positive - 8);
}

TEST(CrossFieldSingularities, BoundaryVerticesHaveIndexZero) {
  const TriMesh m = make_grid(4, 4);
  const Singularities s = cross_field_singularities(m, random_angles(m.num_faces(), 1));
  for (int v = 0; v < m.num_vertices(); ++v)
    if (m.boundary_vertex(v)) {
      EXPECT_EQ(s.index(v), 0.0);
    }
}

TEST(CrossFieldSingularities, RejectsBadInput) {
  const TriMesh m = make_grid(2, 2);
  try {
    cross_field_singularities(m, VecXd::Zero(3));
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("cross_field_singularities: theta"), std::string::npos);
  }
  VecXd t = VecXd::Zero(m.num_faces());
  t(6) = std::nan("");
  try {
    cross_field_singularities(m, t);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("theta(6)"), std::string::npos);
  }
}

TEST(CrossFieldSingularities, RandomFieldOnOpenMeshesSumsToEulerCharacteristicWithBoundary) {
  // Any field, aligned with the boundary or not: boundary indices are quarters and the
  // interior and boundary indices together sum to the Euler characteristic.
  for (const char* name : {"camelhead.off", "three_peaks.off"}) {
    TriMesh m = read_mesh(mesh_path(name));
    ASSERT_GT(count_boundary_loops(m), 0);
    rotate_face_bases(m, random_angles(m.num_faces(), 4));
    const Singularities s = cross_field_singularities(m, 10.0 * random_angles(m.num_faces(), 9));
    expect_valid_indices(m, s, name);
    EXPECT_GT(s.boundary_positive + s.boundary_negative, 0) << name;
  }
}

// An L-shaped planar domain cut from a grid, the constant axis field on it.
TEST(CrossFieldSingularities, BoundaryIndicesOfConvexAndConcaveCorners) {
  const TriMesh grid = make_grid(8, 8);
  std::vector<int> keep;
  for (int f = 0; f < grid.num_faces(); ++f) {
    Vec3 c = Vec3::Zero();
    for (int i = 0; i < 3; ++i) c += grid.V.row(grid.F(f, i)).transpose() / 3.0;
    if (!(c(0) > 0.5 && c(1) > 0.5)) keep.push_back(f);
  }
  std::vector<int> id(grid.num_vertices(), -1);
  MatXi F(static_cast<int>(keep.size()), 3);
  int nv = 0;
  for (size_t k = 0; k < keep.size(); ++k)
    for (int i = 0; i < 3; ++i) {
      int& v = id[grid.F(keep[k], i)];
      if (v < 0) v = nv++;
      F(static_cast<int>(k), i) = v;
    }
  MatXd V(nv, 3);
  for (int v = 0; v < grid.num_vertices(); ++v)
    if (id[v] >= 0) V.row(id[v]) = grid.V.row(v);
  TriMesh m = make_tri_mesh(V, F, "L");
  rotate_face_bases(m, random_angles(m.num_faces(), 21));
  VecXd theta(m.num_faces());
  for (int f = 0; f < m.num_faces(); ++f) theta(f) = 0.1 - basis_angle(m, f) + 0.5 * kPi * (f % 3);
  // A field at 0.1 rad from the axes: not aligned, yet every corner counts as for the
  // aligned field, since the end terms measure the field against the boundary edges.
  for (double offset : {0.0, 0.1}) {
    VecXd t = theta.array() - 0.1 + offset;
    const Singularities s = cross_field_singularities(m, t);
    expect_valid_indices(m, s, "L");
    EXPECT_EQ(s.positive + s.negative, 0);
    for (int v = 0; v < m.num_vertices(); ++v) {
      const Vec3 p = m.V.row(v);
      const bool concave = (p - Vec3(0.5, 0.5, 0.0)).norm() < 1e-12;
      const bool convex = (p - Vec3(0, 0, 0)).norm() < 1e-12 || (p - Vec3(1, 0, 0)).norm() < 1e-12 ||
                          (p - Vec3(0, 1, 0)).norm() < 1e-12 ||
                          (p - Vec3(1, 0.5, 0)).norm() < 1e-12 ||
                          (p - Vec3(0.5, 1, 0)).norm() < 1e-12;
      EXPECT_EQ(s.boundary_index(v), concave ? -0.25 : convex ? 0.25 : 0.0) << p.transpose();
    }
    EXPECT_EQ(s.boundary_positive, 5);
    EXPECT_EQ(s.boundary_negative, 1);
  }
}
