// faces_beyond_margin (surface/constraint_margin.h): which constrained faces keep their
// nearest cross when the parametrised mesh's cross field is smoothed.

#include "framefield/surface/constraint_margin.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "framefield/core/primitives.h"
#include "test_checks.h"

using namespace framefield;

namespace {

double centroid_x(const TriMesh& m, int f) {
  return (m.V(m.F(f, 0), 0) + m.V(m.F(f, 1), 0) + m.V(m.F(f, 2), 0)) / 3.0;
}

// A 20 x 20 grid on the unit square, constrained where the centroid has x > 0.5.
struct HalfGrid {
  TriMesh mesh = make_grid(20, 20);
  std::vector<int> right;
  HalfGrid() {
    for (int f = 0; f < mesh.num_faces(); ++f)
      if (centroid_x(mesh, f) > 0.5) right.push_back(f);
  }
};

TEST(ConstraintMargin, ZeroKeepsEveryConstrainedFaceSortedOnce) {
  const HalfGrid g;
  std::vector<int> shuffled(g.right.rbegin(), g.right.rend());
  shuffled.push_back(g.right.front());  // a repeat
  EXPECT_EQ(faces_beyond_margin(g.mesh, shuffled, 0.0), g.right);
}

TEST(ConstraintMargin, FreesTheFacesNearTheBorderOnly) {
  const HalfGrid g;
  const double margin = 0.2;  // 4 cells of 0.05
  const std::vector<int> kept = faces_beyond_margin(g.mesh, g.right, margin);
  ASSERT_FALSE(kept.empty());
  for (int f : kept) EXPECT_GT(centroid_x(g.mesh, f), 0.5 + margin - 0.05) << f;
  // Far from the border every constrained face is kept: path lengths between centroids
  // are at least the straight distance and at most about 1.5 times it on this grid.
  int far = 0, kept_far = 0;
  for (int f : g.right)
    if (centroid_x(g.mesh, f) > 0.5 + 1.6 * margin) ++far;
  for (int f : kept)
    if (centroid_x(g.mesh, f) > 0.5 + 1.6 * margin) ++kept_far;
  EXPECT_GT(far, 0);
  EXPECT_EQ(kept_far, far);
  // A larger margin keeps a subset.
  const std::vector<int> fewer = faces_beyond_margin(g.mesh, g.right, 2.0 * margin);
  EXPECT_LT(fewer.size(), kept.size());
  for (int f : fewer) EXPECT_TRUE(std::binary_search(kept.begin(), kept.end(), f)) << f;
}

TEST(ConstraintMargin, AllConstrainedKeepsAll) {
  const TriMesh m = make_grid(4, 4);
  std::vector<int> all(m.num_faces());
  for (int f = 0; f < m.num_faces(); ++f) all[f] = f;
  EXPECT_EQ(faces_beyond_margin(m, all, 100.0), all);
}

TEST(ConstraintMargin, BadArgumentsAreRefused) {
  const TriMesh m = make_grid(2, 2);
  test::expect_invalid([&] { faces_beyond_margin(m, {0}, -1.0); }, "margin");
  test::expect_invalid([&] { faces_beyond_margin(m, {0}, std::nan("")); }, "margin");
  test::expect_invalid([&] { faces_beyond_margin(m, {0}, INFINITY); }, "margin");
  test::expect_invalid([&] { faces_beyond_margin(m, {0, m.num_faces()}, 1.0); },
                       "constrained[1]");
  test::expect_invalid([&] { faces_beyond_margin(m, {-1}, 1.0); }, "constrained[0]");
}

}  // namespace
