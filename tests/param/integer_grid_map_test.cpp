#include "framefield/param/integer_grid_map.h"

#include <gtest/gtest.h>

#include <cmath>

#include "framefield/core/error.h"
#include "framefield/core/primitives.h"
#include "framefield/field/constraint_sources.h"
#include "framefield/field/frame_field_interpolation.h"
#include "framefield/field/singularities.h"
#include "param_test_util.h"

using namespace framefield;
using namespace framefield::test;

namespace {

// Directions of the smooth cross field of the (cross parts of the) given constraints.
MatXd cross_directions(const TriMesh& m, const VecXd& theta) {
  MatXd d(m.num_faces(), 3);
  for (int f = 0; f < m.num_faces(); ++f) d.row(f) = face_direction(m, f, theta(f)).transpose();
  return d;
}

// Unit tangent of the major circle of a torus around z, projected onto each face.
MatXd torus_directions(const TriMesh& m) {
  MatXd d(m.num_faces(), 3);
  for (int f = 0; f < m.num_faces(); ++f) {
    const Vec3 c = (m.V.row(m.F(f, 0)) + m.V.row(m.F(f, 1)) + m.V.row(m.F(f, 2))) / 3.0;
    const double phi = std::atan2(c.y(), c.x());
    const Vec3 n = m.N.row(f).transpose();
    Vec3 t(-std::sin(phi), std::cos(phi), 0.0);
    t -= t.dot(n) * n;
    d.row(f) = t.normalized().transpose();
  }
  return d;
}

}  // namespace

TEST(IntegerGridMap, PlaneWithConstantCrossIsAffineWithoutSeams) {
  const TriMesh m = make_grid(8, 6, 1.0, 0.75);
  const double a = 0.3, h = 0.1;
  const Vec3 d(std::cos(a), std::sin(a), 0.0), dp(-std::sin(a), std::cos(a), 0.0);
  const MatXd dir = d.transpose().replicate(m.num_faces(), 1);
  IntegerGridOptions o;
  o.align_boundary = false;  // the cross is 0.3 rad off the boundary: left free there
  const IntegerGridMap map = integer_grid_map(m, dir, h, o);
  EXPECT_EQ(check_integer_grid_map(m, map, "plane"), 0);
  EXPECT_EQ(map.status, "ok");
  EXPECT_EQ(map.cut_edge.sum(), 0);
  EXPECT_TRUE(map.singular_vertices.empty());
  EXPECT_EQ(map.num_integer_variables, 0);
  EXPECT_EQ(map.transition_rotation.cwiseAbs().sum(), 0);
  EXPECT_EQ(map.transition_translation.cwiseAbs().sum(), 0);
  // uv(p) = uv(p0) + [d . (p - p0), d_perp . (p - p0)] / h on every corner.
  const Vec3 p0 = m.V.row(m.F(0, 0)).transpose();
  const Vec2 uv0 = map.corner_uv.row(0).transpose();
  double worst = 0.0;
  for (int r = 0; r < map.corner_uv.rows(); ++r) {
    const Vec3 p = m.V.row(m.F(r / 3, r % 3)).transpose() - p0;
    const Vec2 expected = uv0 + Vec2(d.dot(p), dp.dot(p)) / h;
    worst = std::max(worst, (map.corner_uv.row(r).transpose() - expected).norm());
  }
  EXPECT_LT(worst, 1e-5);  // the snapping quantum is 2^-20 cells
  EXPECT_LT(map.max_distortion, 1e-4);
}

TEST(IntegerGridMap, TorusWithSmoothFieldHasNoFlipAndExactTransitions) {
  const TriMesh m = make_torus(48, 16);
  const IntegerGridMap map = integer_grid_map(m, torus_directions(m), 2.0 * kPi / 24.0);
  EXPECT_EQ(check_integer_grid_map(m, map, "torus"), 0);
  EXPECT_TRUE(map.flipped_faces.empty());
  EXPECT_TRUE(map.singular_vertices.empty());
  EXPECT_GT(map.cut_edge.sum(), 0);  // the two loops around the handle
  EXPECT_GE(map.num_integer_variables, 4);
  EXPECT_LT(map.max_distortion, 0.6);
}

TEST(IntegerGridMap, TorusWithAQuarterTurnAroundTheHoleHasNoValidMap) {
  // The cross turns by 90 degrees once around the hole: no singularity, but the seam across
  // the tube rotates the chart. Around the node of the cut the transitions compose to
  // x + (R - I) t, so the translation around the tube must be 0: the tube collapses in UV and
  // no valid map exists (a quad mesh without irregular vertex has a flat, holonomy-free
  // metric). The seams are still exact (and no vertex is pinned: the energy fixes the
  // translation), and the call fails naming the folded faces.
  const TriMesh m = make_torus(96, 8, 4.0, 0.2);
  MatXd dir = torus_directions(m);
  for (int f = 0; f < m.num_faces(); ++f) {
    const Vec3 c = (m.V.row(m.F(f, 0)) + m.V.row(m.F(f, 1)) + m.V.row(m.F(f, 2))) / 3.0;
    const double twist = 0.25 * std::atan2(c.y(), c.x());
    const Vec3 n = m.N.row(f).transpose(), d = dir.row(f).transpose();
    dir.row(f) = (std::cos(twist) * d + std::sin(twist) * n.cross(d)).normalized().transpose();
  }
  const double h = 2.0 * kPi * 0.2 / 6.0;
  EXPECT_THROW(integer_grid_map(m, dir, h), SolverError);
  IntegerGridOptions o;
  o.allow_flips = true;
  const IntegerGridMap map = integer_grid_map(m, dir, h, o);
  EXPECT_TRUE(map.singular_vertices.empty());
  EXPECT_GT(map.transition_rotation.cwiseAbs().sum(), 0);  // some seam rotates the chart
  EXPECT_EQ(map.status, "flipped");
  EXPECT_EQ(check_integer_grid_map(m, map, "twisted torus"),
            static_cast<int>(map.flipped_faces.size()));
}

TEST(IntegerGridMap, EachComponentGetsItsOwnMap) {
  const TriMesh a = make_grid(4, 4), b = make_grid(3, 5, 2.0, 1.0);
  MatXd V(a.num_vertices() + b.num_vertices(), 3);
  V << a.V, (b.V.rowwise() + Eigen::RowVector3d(3.0, 0.0, 0.0));
  MatXi F(a.num_faces() + b.num_faces(), 3);
  F << a.F, (b.F.array() + a.num_vertices()).matrix();
  const TriMesh m = make_tri_mesh(V, F);
  const MatXd dir = Vec3(0, 1, 0).transpose().replicate(m.num_faces(), 1);
  const IntegerGridMap map = integer_grid_map(m, dir, 0.25);
  EXPECT_EQ(check_integer_grid_map(m, map, "two grids"), 0);
  EXPECT_LT(map.max_distortion, 1e-4);
  EXPECT_EQ(map.cut_edge.sum(), 0);
}

TEST(IntegerGridMap, BumpyCubeGivesAValidSeamlessMap) {
  const TriMesh m = read_mesh(mesh_path("bumpy_cube.off"));
  const FrameConstraints fc =
      read_face_constraints_text(mesh_path("bumpy_cube_frame_constraints.txt"), m);
  std::vector<double> theta;
  for (const Mat2& F : fc.frames) theta.push_back(decompose_frame(F).theta);
  const VecXd field = smooth_cross_field(m, fc.faces, theta);
  const IntegerGridMap map =
      integer_grid_map(m, cross_directions(m, field), edge_length_for_quad_count(m, 2700));
  EXPECT_EQ(check_integer_grid_map(m, map, "bumpy_cube"), 0);
  EXPECT_EQ(map.status, "ok");
  // The singularities are those of the field module.
  const Singularities s = cross_field_singularities(m, field);
  ASSERT_EQ(static_cast<int>(map.singular_vertices.size()), s.positive + s.negative);
  for (int v : map.singular_vertices) EXPECT_EQ(map.vertex_index(v), s.index(v));
  EXPECT_NEAR(map.vertex_index.sum(), 2.0, 1e-12);
  EXPECT_GT(map.num_integer_variables, 0);
}

TEST(IntegerGridMap, GenusThreeMeshIsCutAroundItsHandles) {
  // 3holes with its smoothest field: 24 singularities, three handles; valid at 2000 cells.
  const TriMesh m = read_mesh(mesh_path("3holes.off"));
  const VecXd field = smooth_cross_field(m, {}, {});
  const IntegerGridMap map =
      integer_grid_map(m, cross_directions(m, field), edge_length_for_quad_count(m, 2000));
  EXPECT_EQ(check_integer_grid_map(m, map, "3holes"), 0);
  EXPECT_NEAR(map.vertex_index.sum(), euler_characteristic(m), 1e-12);
  EXPECT_EQ(euler_characteristic(m), -4);
  EXPECT_FALSE(map.singular_vertices.empty());
}

TEST(IntegerGridMap, AMapThatCannotBeValidNamesTheFlippedFaces) {
  // Cells ten times the size of the sphere: every singularity lands on one grid point.
  const TriMesh m = make_icosphere(2);
  const MatXd dir = cross_directions(m, smooth_cross_field(m, {}, {}));
  IntegerGridOptions o;
  o.stiffening_rounds = 1;
  try {
    integer_grid_map(m, dir, 20.0, o);
    FAIL() << "expected SolverError";
  } catch (const SolverError& e) {
    EXPECT_NE(std::string(e.what()).find("flipped"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("faces"), std::string::npos) << e.what();
  }
  o.allow_flips = true;
  const IntegerGridMap map = integer_grid_map(m, dir, 20.0, o);
  EXPECT_EQ(map.status, "flipped");
  EXPECT_FALSE(map.flipped_faces.empty());
  EXPECT_EQ(check_integer_grid_map(m, map, "collapsed sphere"),
            static_cast<int>(map.flipped_faces.size()));
}

TEST(IntegerGridMap, RejectsBadInput) {
  const TriMesh m = make_grid(3, 3);
  const MatXd good = Vec3(1, 0, 0).transpose().replicate(m.num_faces(), 1);
  auto expect_invalid = [&](const MatXd& dir, double h, const IntegerGridOptions& o,
                            const std::string& needle) {
    try {
      integer_grid_map(m, dir, h, o);
      ADD_FAILURE() << "expected InvalidInput mentioning '" << needle << "'";
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  const IntegerGridOptions o;
  EXPECT_NO_THROW(integer_grid_map(m, good, 0.1, o));
  expect_invalid(good.topRows(5), 0.1, o, "#F x 3");
  expect_invalid(good.leftCols(2), 0.1, o, "#F x 3");
  MatXd bad = good;
  bad(4, 1) = std::nan("");
  expect_invalid(bad, 0.1, o, "row 4");
  bad = good;
  bad.row(7).setZero();
  expect_invalid(bad, 0.1, o, "row 7 (face 7) is not a unit vector");
  bad = good;
  bad.row(2) *= 2.0;
  expect_invalid(bad, 0.1, o, "row 2 (face 2) is not a unit vector");
  bad = good;
  bad.row(3) << 0.0, 0.6, 0.8;
  expect_invalid(bad, 0.1, o, "row 3 (face 3) is not tangent");
  expect_invalid(good, 0.0, o, "edge length h");
  expect_invalid(good, -1.0, o, "edge length h");
  expect_invalid(good, std::nan(""), o, "edge length h");
  expect_invalid(good, std::numeric_limits<double>::infinity(), o, "edge length h");
  expect_invalid(good, 1e-12, o, "too small");
  IntegerGridOptions o2;
  o2.stiffening_rounds = -1;
  expect_invalid(good, 0.1, o2, "stiffening_rounds");
  o2 = {};
  o2.stiffening_threshold = std::nan("");
  expect_invalid(good, 0.1, o2, "stiffening_threshold");
  EXPECT_THROW(edge_length_for_quad_count(m, 0.0), InvalidInput);
  EXPECT_THROW(edge_length_for_quad_count(m, std::nan("")), InvalidInput);
  EXPECT_NEAR(std::pow(edge_length_for_quad_count(m, 400.0), 2) * 400.0, m.total_area(), 1e-12);
}
