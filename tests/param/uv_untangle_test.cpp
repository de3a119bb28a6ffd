// The repair path of the integer-grid map: the fold-free untangling of the continuous
// unknowns (uv_untangle.h), the cancellation of adjacent +-1/4 singularities (cut_graph.h)
// and the rounding that keeps singular vertices off one integer point (integer_rounding.h).

#include "framefield/param/uv_untangle.h"

#include <gtest/gtest.h>

#include <cmath>

#include "framefield/core/error.h"
#include "framefield/core/mesh_io.h"
#include "framefield/core/primitives.h"
#include "framefield/field/frame_field_interpolation.h"
#include "framefield/param/integer_grid_map.h"
#include "framefield/param/integer_rounding.h"
#include "param_test_util.h"

using namespace framefield;
using namespace framefield::test;

namespace {

// det of h J_f per face for the UVs given by (xc, no integer unknown) on a cut-free mesh.
VecXd dets(const TriMesh& m, const SeamlessLayout& L, const VecXd& xc, double h) {
  VecXd d(m.num_faces());
  for (int f = 0; f < m.num_faces(); ++f) {
    Vec2 uv[3];
    for (int k = 0; k < 3; ++k) {
      const int v = m.F(f, k);
      uv[k] = L.continuous_index(2 * v) < 0
                  ? Vec2::Zero()
                  : Vec2(xc(L.continuous_index(2 * v)), xc(L.continuous_index(2 * v + 1)));
    }
    Mat2 D;
    D << uv[1] - uv[0], uv[2] - uv[0];
    d(f) = h * h * D.determinant() / m.local_edges(f).determinant();
  }
  return d;
}

// theta of the dipole field 1/4 arg(p - a) - 1/4 arg(p - b) in each face basis: index +1/4
// at one of a, b and -1/4 at the other, regular elsewhere.
VecXd dipole_field(const TriMesh& m, const Vec3& a, const Vec3& b) {
  VecXd theta(m.num_faces());
  for (int f = 0; f < m.num_faces(); ++f) {
    const Vec3 c = (m.V.row(m.F(f, 0)) + m.V.row(m.F(f, 1)) + m.V.row(m.F(f, 2))) / 3.0;
    const double g = 0.25 * (std::atan2(c.y() - a.y(), c.x() - a.x()) -
                             std::atan2(c.y() - b.y(), c.x() - b.x()));
    theta(f) = g - std::atan2(m.B1(f, 1), m.B1(f, 0));
  }
  return theta;
}

// The unit direction of angle theta(f) in each face basis, #F x 3.
MatXd directions(const TriMesh& m, const VecXd& theta) {
  MatXd dir(m.num_faces(), 3);
  for (int f = 0; f < m.num_faces(); ++f)
    dir.row(f) = face_direction(m, f, theta(f)).transpose();
  return dir;
}

}  // namespace

TEST(UvUntangle, AFoldedVertexOfAPlaneIsUnfoldedAndTheRestStays) {
  const TriMesh m = make_grid(10, 10);
  VecXd theta(m.num_faces());
  for (int f = 0; f < m.num_faces(); ++f) theta(f) = -std::atan2(m.B1(f, 1), m.B1(f, 0));
  const CombedCut cut = comb_and_cut(m, theta);
  const SeamlessLayout L = build_seamless_layout(m, cut);
  ASSERT_EQ(L.num_integer, 0);
  const double h = 0.1;
  VecXd xc(L.num_continuous);
  const Vec3 p0 = m.V.row(0).transpose();  // the pinned vertex
  for (int v = 0; v < m.num_vertices(); ++v)
    for (int a = 0; a < 2; ++a)
      if (L.continuous_index(2 * v + a) >= 0)
        xc(L.continuous_index(2 * v + a)) = (m.V(v, a) - p0(a)) / h;
  // Push the centre vertex 2.5 cells to the right: its fan folds over its neighbours.
  int centre = -1;
  for (int v = 0; v < m.num_vertices(); ++v)
    if (std::abs(m.V(v, 0) - 0.5) < 1e-9 && std::abs(m.V(v, 1) - 0.5) < 1e-9) centre = v;
  ASSERT_GE(centre, 0);
  const VecXd rest = xc;
  xc(L.continuous_index(2 * centre)) += 2.5;
  std::vector<int> flipped;
  VecXd d = dets(m, L, xc, h);
  for (int f = 0; f < m.num_faces(); ++f)
    if (d(f) <= 0.0) flipped.push_back(f);
  ASSERT_FALSE(flipped.empty());
  const UntangleResult r =
      untangle_uv_map(m, cut, L, h, VecXd::Ones(m.num_faces()), VecXd(), xc, flipped);
  EXPECT_TRUE(r.remaining.empty());
  d = dets(m, L, xc, h);
  EXPECT_GT(d.minCoeff(), 1e-3);
  // Only vertices near the fold moved: the border of the grid is where it was.
  for (int v = 0; v < m.num_vertices(); ++v) {
    if (!m.boundary_vertex(v) || L.continuous_index(2 * v) < 0) continue;
    EXPECT_EQ(xc(L.continuous_index(2 * v)), rest(L.continuous_index(2 * v))) << v;
  }
  // Nothing to do without flips.
  const VecXd before = xc;
  EXPECT_TRUE(untangle_uv_map(m, cut, L, h, VecXd::Ones(m.num_faces()), VecXd(), xc, {})
                  .remaining.empty());
  EXPECT_EQ(xc, before);
}

TEST(UvUntangle, AnAdjacentPairOfOppositeSingularitiesCancels) {
  const TriMesh m = make_grid(12, 12);
  const Vec3 a(5.0 / 12, 6.0 / 12, 0.0), b(6.0 / 12, 6.0 / 12, 0.0);
  const VecXd theta = dipole_field(m, a, b);
  const CombedCut kept = comb_and_cut(m, theta, false);
  EXPECT_EQ(kept.singular.sum(), 2);
  EXPECT_EQ(kept.cancelled_pairs, 0);
  double sum = 0.0;
  for (int v = 0; v < m.num_vertices(); ++v)
    if (kept.singular(v)) {
      EXPECT_DOUBLE_EQ(std::abs(kept.index(v)), 0.25);
      sum += kept.index(v);
    }
  EXPECT_EQ(sum, 0.0);
  const CombedCut cancelled = comb_and_cut(m, theta, true);
  EXPECT_EQ(cancelled.singular.sum(), 0);
  EXPECT_EQ(cancelled.cancelled_pairs, 1);
  EXPECT_EQ(cancelled.index.cwiseAbs().sum(), 0.0);

  // The map of the cancelled field has no singular vertex and no flip; keeping the pair
  // is still a valid map when the pair lands on distinct points.
  const MatXd dir = directions(m, theta);
  const IntegerGridMap map = integer_grid_map(m, dir, 1.0 / 6);
  EXPECT_EQ(map.cancelled_singularity_pairs, 1);
  EXPECT_TRUE(map.singular_vertices.empty());
  EXPECT_EQ(check_integer_grid_map(m, map, "dipole"), 0);
  IntegerGridOptions o;
  o.cancel_adjacent_singularities = false;
  o.allow_flips = true;
  const IntegerGridMap pair = integer_grid_map(m, dir, 1.0 / 6, o);
  EXPECT_EQ(pair.singular_vertices.size(), 2u);
  EXPECT_EQ(pair.cancelled_singularity_pairs, 0);
}

TEST(UvUntangle, ANearPairOfOppositeSingularitiesCancelsAlongAPath) {
  // +1/4 and -1/4 three grid edges apart (0.25): not adjacent, so only a path cancels them.
  const TriMesh m = make_grid(12, 12);
  const Vec3 a(4.0 / 12, 6.0 / 12, 0.0), b(7.0 / 12, 6.0 / 12, 0.0);
  const VecXd theta = dipole_field(m, a, b);
  const CombedCut adjacent_only = comb_and_cut(m, theta, true);
  ASSERT_EQ(adjacent_only.singular.sum(), 2);
  EXPECT_EQ(adjacent_only.cancelled_pairs, 0);
  EXPECT_EQ(comb_and_cut(m, theta, true, 0.2).singular.sum(), 2);  // the path is longer
  const CombedCut cancelled = comb_and_cut(m, theta, true, 0.3);
  EXPECT_EQ(cancelled.singular.sum(), 0);
  EXPECT_EQ(cancelled.cancelled_pairs, 1);
  EXPECT_EQ(cancelled.index.cwiseAbs().sum(), 0.0);
  EXPECT_EQ(cancelled.cut_edge.sum(), 0);  // a disk with no singularity needs no cut
  EXPECT_EQ(comb_and_cut(m, theta, false, 0.3).singular.sum(), 2);  // only with cancel_pairs
  EXPECT_THROW(comb_and_cut(m, theta, true, -1.0), InvalidInput);
  EXPECT_THROW(comb_and_cut(m, theta, true, std::nan("")), InvalidInput);

  // In the map: cancelled when the pair is closer than cancel_distance cells (h = 1/3:
  // 0.75 cells), kept when it is farther (h = 1/6: 1.5 cells); both maps are valid.
  const MatXd dir = directions(m, theta);
  const IntegerGridMap coarse = integer_grid_map(m, dir, 1.0 / 3);
  EXPECT_EQ(coarse.cancelled_singularity_pairs, 1);
  EXPECT_TRUE(coarse.singular_vertices.empty());
  EXPECT_EQ(check_integer_grid_map(m, coarse, "near dipole, coarse"), 0);
  const IntegerGridMap fine = integer_grid_map(m, dir, 1.0 / 6);
  EXPECT_EQ(fine.cancelled_singularity_pairs, 0);
  EXPECT_EQ(fine.singular_vertices.size(), 2u);
  EXPECT_EQ(check_integer_grid_map(m, fine, "near dipole, fine"), 0);
  IntegerGridOptions o;
  o.cancel_distance = -0.5;
  EXPECT_THROW(integer_grid_map(m, dir, 1.0 / 3, o), InvalidInput);
}

TEST(UvUntangle, RoundingConditionsHoldAndMoveTheOthers) {
  // Relaxed optimum (0.3, 0.4): both round to 0; the condition w0 - w1 = 1 moves them apart.
  const MatXd S = MatXd::Identity(2, 2);
  const VecXd g = Eigen::Vector2d(0.3, 0.4);
  EXPECT_EQ(round_integers_greedily(S, g, "test"), Eigen::Vector2d(0.0, 0.0));
  VecXd relaxed;
  const VecXd w = round_integers_greedily(S, g, {{Eigen::Vector2d(1.0, -1.0), 1.0}}, "test",
                                          &relaxed);
  EXPECT_EQ(w(0) - w(1), 1.0);
  EXPECT_EQ(w, Eigen::Vector2d(1.0, 0.0));
  EXPECT_NEAR(relaxed(0), 0.3, 1e-9);
  EXPECT_NEAR(relaxed(1), 0.4, 1e-9);
  // A condition that repeats another is skipped.
  const VecXd w2 = round_integers_greedily(
      S, g, {{Eigen::Vector2d(1.0, -1.0), 1.0}, {Eigen::Vector2d(2.0, -2.0), 2.0}}, "test");
  EXPECT_EQ(w2, w);
}

TEST(UvUntangle, TheOpenCamelheadCurvatureFieldNeedsTheRepair) {
  // The deformed camelhead of framequad --curvature at 3000 quads left 20 flipped triangles
  // after stiffening before the repair path; here its smoothest field at 1500 cells.
  const TriMesh m = read_mesh(mesh_path("camelhead.off"));
  MatXd dir(m.num_faces(), 3);
  const VecXd theta = smooth_cross_field(m, {}, {});
  for (int f = 0; f < m.num_faces(); ++f)
    dir.row(f) = face_direction(m, f, theta(f)).transpose();
  const double h = edge_length_for_quad_count(m, 1500);
  IntegerGridOptions plain;
  plain.allow_flips = true;
  plain.untangle = false;
  plain.cancel_adjacent_singularities = false;
  const IntegerGridMap before = integer_grid_map(m, dir, h, plain);
  const IntegerGridMap after = integer_grid_map(m, dir, h);
  EXPECT_FALSE(before.flipped_faces.empty());
  EXPECT_EQ(check_integer_grid_map(m, after, "camelhead"), 0);
  EXPECT_EQ(after.status, "ok");
  EXPECT_GT(after.untangled_vertices, 0);
}
