// Boundary alignment of the integer-grid map (seamless_system.h, docs/parametrization.md
// §5a): on an open mesh every boundary edge lies on an integer iso-line of its face's chart,
// the corners of the boundary on integer points; closed meshes are unchanged.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "framefield/core/primitives.h"
#include "framefield/param/integer_grid_map.h"
#include "framefield/param/seamless_system.h"
#include "framefield/param/uv_untangle.h"
#include "param_test_util.h"

using namespace framefield;
using namespace framefield::test;

namespace {

bool is_integer(double x) { return x == std::round(x); }

// The grid of make_grid(nx, ny) without the faces whose centroid lies in the open box
// (x0, x1) x (y0, y1): a plate with a rectangular hole (two boundary loops).
TriMesh plate_with_hole(int nx, int ny, double x0, double x1, double y0, double y1) {
  const TriMesh g = make_grid(nx, ny, 1.0, 1.0);
  std::vector<int> keep;
  for (int f = 0; f < g.num_faces(); ++f) {
    Vec3 c = Vec3::Zero();
    for (int k = 0; k < 3; ++k) c += g.V.row(g.F(f, k)).transpose() / 3.0;
    if (!(c.x() > x0 && c.x() < x1 && c.y() > y0 && c.y() < y1)) keep.push_back(f);
  }
  std::vector<int> index(g.num_vertices(), -1);
  int nv = 0;
  MatXi F(static_cast<int>(keep.size()), 3);
  for (size_t i = 0; i < keep.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      int& id = index[g.F(keep[i], k)];
      if (id < 0) id = nv++;
      F(static_cast<int>(i), k) = id;
    }
  MatXd V(nv, 3);
  for (int v = 0; v < g.num_vertices(); ++v)
    if (index[v] >= 0) V.row(index[v]) = g.V.row(v);
  return make_tri_mesh(V, F, "plate with a hole");
}

MatXd constant_directions(const TriMesh& m, double angle) {
  const Vec3 d(std::cos(angle), std::sin(angle), 0.0);
  return d.transpose().replicate(m.num_faces(), 1);
}

struct BoundaryReport {
  int edges = 0;          ///< boundary edges
  int off_line = 0;       ///< boundary edges not on an integer iso-line of their face
  int corners = 0;        ///< boundary vertices where the two edges hold different coordinates
  int corners_off = 0;    ///< such corners not on an integer point
};

// For every boundary edge: the coordinate that is the same at both endpoints (in the
// chart of its face) must be an integer there.
BoundaryReport boundary_report(const TriMesh& m, const IntegerGridMap& map) {
  BoundaryReport r;
  std::vector<int> axis_mask(m.num_vertices(), 0);
  for (int e = 0; e < m.num_edges(); ++e) {
    if (!m.is_boundary_edge(e)) continue;
    ++r.edges;
    const int f = m.EF(e, 0), i = m.edge_index_in_face(f, e);
    const Vec2 a = map.corner_uv.row(3 * f + i).transpose();
    const Vec2 b = map.corner_uv.row(3 * f + (i + 1) % 3).transpose();
    int axis = -1;
    for (int c = 0; c < 2; ++c)
      if (a(c) == b(c) && is_integer(a(c))) axis = c;
    if (axis < 0) {
      ++r.off_line;
      continue;
    }
    // The grid direction of the line, seen from the surface: along u (axis 1 constant) or v.
    for (int s = 0; s < 2; ++s) axis_mask[m.EV(e, s)] |= 1 << axis;
  }
  for (int f = 0; f < m.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int v = m.F(f, k);
      if (axis_mask[v] != 3) continue;
      axis_mask[v] = 4;  // counted once
      ++r.corners;
      const Vec2 p = map.corner_uv.row(3 * f + k).transpose();
      if (!is_integer(p.x()) || !is_integer(p.y())) ++r.corners_off;
    }
  return r;
}

}  // namespace

TEST(BoundaryAlignment, ARectangleLiesOnFourIsoLinesWithItsCornersOnIntegerPoints) {
  // The cross 0.1 rad off the sides: each side is held on the iso-line nearest its direction.
  const TriMesh m = make_grid(10, 8, 1.0, 0.75);
  const IntegerGridMap map = integer_grid_map(m, constant_directions(m, 0.1), 0.1);
  EXPECT_EQ(check_integer_grid_map(m, map, "rectangle"), 0);
  const BoundaryReport r = boundary_report(m, map);
  EXPECT_EQ(r.edges, 36);
  EXPECT_EQ(map.aligned_boundary_edges, 36);
  EXPECT_NEAR(map.boundary_misalignment_max_deg, 0.1 * 180.0 / kPi, 1e-9);
  EXPECT_NEAR(map.boundary_misalignment_mean_deg, 0.1 * 180.0 / kPi, 1e-9);
  EXPECT_EQ(r.off_line, 0);
  EXPECT_EQ(r.corners, 4);
  EXPECT_EQ(r.corners_off, 0);
  // The sides are about 10 and 7.5 cells long: the integer lines are 10 and 7 or 8 apart,
  // so the map stays close to the field (no collapse, no fold).
  EXPECT_LT(map.max_distortion, 0.5);
}

TEST(BoundaryAlignment, AHoleGetsItsOwnIsoLinesAndCorners) {
  const TriMesh m = plate_with_hole(12, 12, 0.34, 0.66, 0.34, 0.66);
  for (double angle : {0.0, 0.5 * kPi + 0.05, -0.08}) {
    const IntegerGridMap map = integer_grid_map(m, constant_directions(m, angle), 1.0 / 12.0);
    EXPECT_EQ(check_integer_grid_map(m, map, "plate"), 0) << angle;
    const BoundaryReport r = boundary_report(m, map);
    EXPECT_EQ(r.off_line, 0) << angle;
    EXPECT_EQ(r.corners, 8) << angle;  // four outside, four around the hole
    EXPECT_EQ(r.corners_off, 0) << angle;
    EXPECT_LT(map.max_distortion, 0.3) << angle;
  }
}

TEST(BoundaryAlignment, WithoutItTheBoundaryIsFree) {
  const TriMesh m = make_grid(10, 8, 1.0, 0.75);
  IntegerGridOptions o;
  o.align_boundary = false;
  const IntegerGridMap map = integer_grid_map(m, constant_directions(m, 0.1), 0.1, o);
  EXPECT_EQ(map.aligned_boundary_edges, 0);
  EXPECT_EQ(map.num_integer_variables, 0);
  EXPECT_GT(boundary_report(m, map).off_line, 0);
  EXPECT_LT(map.max_distortion, 1e-4);  // the affine map of the field
}

TEST(BoundaryAlignment, ClosedMeshesGetTheSameMapWithOrWithoutIt) {
  // A torus with the field around its tube (along the minor circles, the major ones at 90
  // degrees): no singularity, two handle cuts.
  const TriMesh m = make_torus(48, 16);
  MatXd dir(m.num_faces(), 3);
  for (int f = 0; f < m.num_faces(); ++f) {
    const Vec3 n = m.N.row(f).transpose();
    const Vec3 around = Vec3::UnitZ().cross(Vec3(m.V.row(m.F(f, 0)).transpose()));
    dir.row(f) = n.cross(around).normalized().transpose();
  }
  IntegerGridOptions off;
  off.align_boundary = false;
  const double h = 2.0 * kPi / 24.0;
  const IntegerGridMap a = integer_grid_map(m, dir, h);
  const IntegerGridMap b = integer_grid_map(m, dir, h, off);
  EXPECT_EQ(check_integer_grid_map(m, a, "torus"), 0);
  EXPECT_EQ(a.aligned_boundary_edges, 0);
  EXPECT_EQ(a.num_integer_variables, b.num_integer_variables);
  EXPECT_TRUE(a.corner_uv == b.corner_uv);
}

TEST(BoundaryAlignment, TheRepairSlidesABoundaryVertexAlongItsLine) {
  // A 10 x 10 grid with the cross along x: every boundary vertex has one integer coordinate
  // (two at the corners). Push a vertex of the bottom side 2.5 cells along it: its fan
  // folds; the repair moves it back along the line v = 0, which it never leaves.
  const TriMesh m = make_grid(10, 10);
  VecXd theta(m.num_faces());
  for (int f = 0; f < m.num_faces(); ++f) theta(f) = -std::atan2(m.B1(f, 1), m.B1(f, 0));
  const CombedCut cut = comb_and_cut(m, theta);
  const SeamlessLayout L = build_seamless_layout(m, cut, true);
  EXPECT_EQ(L.boundary_edges, 40);
  const double h = 0.1;
  VecXd xc(L.num_continuous), xi(L.num_integer);
  for (int v = 0; v < m.num_vertices(); ++v)
    for (int a = 0; a < 2; ++a) {
      const double x = m.V(v, a) / h;  // the pinned corner is at the origin
      if (L.continuous_index(2 * v + a) >= 0) xc(L.continuous_index(2 * v + a)) = x;
      if (L.integer_index(2 * v + a) >= 0) xi(L.integer_index(2 * v + a)) = std::round(x);
    }
  auto uv = [&](int v) {
    Vec2 p = Vec2::Zero();
    for (int a = 0; a < 2; ++a) {
      const int c = L.continuous_index(2 * v + a), i = L.integer_index(2 * v + a);
      p(a) = c >= 0 ? xc(c) : i >= 0 ? xi(i) : 0.0;
    }
    return p;
  };
  auto flipped = [&]() {
    std::vector<int> out;
    for (int f = 0; f < m.num_faces(); ++f) {
      Mat2 D;
      D << uv(m.F(f, 1)) - uv(m.F(f, 0)), uv(m.F(f, 2)) - uv(m.F(f, 0));
      if (!(D.determinant() > 0.0)) out.push_back(f);
    }
    return out;
  };
  ASSERT_TRUE(flipped().empty());
  int v0 = -1;
  for (int v = 0; v < m.num_vertices(); ++v)
    if (std::abs(m.V(v, 0) - 0.5) < 1e-9 && m.V(v, 1) == 0.0) v0 = v;
  ASSERT_GE(v0, 0);
  ASSERT_GE(L.continuous_index(2 * v0), 0);  // u slides
  ASSERT_GE(L.integer_index(2 * v0 + 1), 0);  // v on the line
  xc(L.continuous_index(2 * v0)) += 2.5;
  const std::vector<int> bad = flipped();
  ASSERT_FALSE(bad.empty());
  const UntangleResult r = untangle_uv_map(m, cut, L, h, VecXd::Ones(m.num_faces()), xi, xc, bad);
  EXPECT_TRUE(r.remaining.empty());
  EXPECT_TRUE(flipped().empty());
  EXPECT_EQ(uv(v0).y(), 0.0);
  EXPECT_GT(uv(v0).x(), 4.0);
  EXPECT_LT(uv(v0).x(), 6.0);
}
