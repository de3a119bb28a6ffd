// The fold-free deformation on the constraint sets of tests/data/flipfree (corner
// pins, opposite pins, pins close to a region, a free border with pins, four
// overlapping items, 10x and 0.1x disks, 1:5 anisotropy, a stroke with scale_end,
// shear 0.6, ...) against the paper's unlimited local/global iteration.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "framefield/warp2d/frame_warp.h"

namespace framefield {
namespace {

/// Worst over the items of the area-weighted max |sigma - 1|, sigma the singular
/// values of J S^-1 (1 iff the face got the requested stretch up to a rotation).
double worst_direction_error(const WarpSolution& s, size_t items) {
  std::vector<double> err(items, 0.0), area(items, 0.0);
  for (size_t i = 0; i < s.face_stretch.faces.size(); ++i) {
    const int item = s.face_stretch.item[i];
    if (item < 0) continue;
    const int f = s.face_stretch.faces[i];
    const Eigen::JacobiSVD<Mat2> svd(image_jacobian(s.mesh, s.deformation.V, f) *
                                     s.face_stretch.stretch[i].inverse());
    err[item] += s.mesh.area(f) * std::max(std::abs(svd.singularValues()(0) - 1.0),
                                           std::abs(svd.singularValues()(1) - 1.0));
    area[item] += s.mesh.area(f);
  }
  double worst = 0.0;
  for (size_t k = 0; k < items; ++k)
    if (area[k] > 0.0) worst = std::max(worst, err[k] / area[k]);
  return worst;
}

/// Smallest det J relative to the requested det S (1 where nothing is requested).
double smallest_area_ratio(const WarpSolution& s) {
  std::vector<double> requested(s.mesh.num_faces(), 1.0);
  for (size_t i = 0; i < s.face_stretch.faces.size(); ++i)
    requested[s.face_stretch.faces[i]] = s.face_stretch.stretch[i].determinant();
  double smallest = 1e300;
  for (int f = 0; f < s.mesh.num_faces(); ++f)
    smallest = std::min(smallest,
                        image_jacobian(s.mesh, s.deformation.V, f).determinant() / requested[f]);
  return smallest;
}

/// Counted from the positions alone (not through count_flipped_triangles).
int inverted_triangles(const WarpSolution& s) {
  int n = 0;
  const MatXd& V = s.deformation.V;
  for (int f = 0; f < s.mesh.num_faces(); ++f) {
    const int a = s.mesh.F(f, 0), b = s.mesh.F(f, 1), c = s.mesh.F(f, 2);
    const double area2 = (V(b, 0) - V(a, 0)) * (V(c, 1) - V(a, 1)) -
                         (V(b, 1) - V(a, 1)) * (V(c, 0) - V(a, 0));
    if (!(area2 > 0.0)) ++n;
  }
  return n;
}

class FoldFree : public ::testing::TestWithParam<std::string> {};

TEST_P(FoldFree, NoFlipNoCollapseNoStallAndTheUnlimitedAccuracy) {
  const std::string path =
      std::string(FRAMEFIELD_SOURCE_DIR) + "/tests/data/flipfree/" + GetParam() + ".json";
  const ConstraintSet set = read_constraints(path, 600, 400);
  WarpOptions fold_free;
  WarpOptions unlimited = fold_free;
  unlimited.deform.prevent_flips = false;
  const WarpSolution u = solve_warp(600, 400, set, unlimited);
  const WarpSolution s = solve_warp(600, 400, set, fold_free);

  EXPECT_EQ(s.deformation.flipped_triangles, 0);
  EXPECT_EQ(inverted_triangles(s), 0);
  EXPECT_GT(smallest_area_ratio(s), 1e-3);
  EXPECT_NE(s.deformation.status, DeformStatus::stalled);
  for (double e : s.pin_error) EXPECT_LT(e, 1e-9);
  const double eu = worst_direction_error(u, set.items.size());
  const double ef = worst_direction_error(s, set.items.size());
  // The promise (issue 6 §1): within 6% wherever the unlimited solver gets there
  // without flips, and otherwise within 2 points of the unlimited solver's error, also
  // where that one folds triangles to reach it.
  if (eu <= 0.06 && u.deformation.flipped_triangles == 0) {
    EXPECT_LE(ef, 0.06) << "unlimited " << eu;
  } else {
    EXPECT_LE(ef, eu + 0.02) << "unlimited " << eu << " with "
                             << u.deformation.flipped_triangles << " flipped triangles";
  }
}

TEST(FoldFreeAccuracyRounds, ASolveCutShortByTheIterationCapStaysAsTheCallerLimitedIt) {
  // pins_near_region ends above 6% after its first solve, so it runs rounds by default.
  const ConstraintSet set = read_constraints(
      std::string(FRAMEFIELD_SOURCE_DIR) + "/tests/data/flipfree/pins_near_region.json", 600, 400);
  WarpOptions o;
  o.deform.max_iterations = 5;
  const WarpSolution capped = solve_warp(600, 400, set, o);
  EXPECT_EQ(capped.deformation.status, DeformStatus::iteration_cap);
  EXPECT_EQ(capped.deformation.iterations, 5);
  // With the default cap the rounds run, and their iterations are counted.
  const WarpSolution s = solve_warp(600, 400, set);
  EXPECT_GT(s.deformation.iterations, 100);  // the first solve alone converges in 68
  EXPECT_LE(worst_direction_error(s, set.items.size()), 0.097);  // 15.2% without rounds
}

std::vector<std::string> configurations() {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(std::string(FRAMEFIELD_SOURCE_DIR) +
                                                           "/tests/data/flipfree"))
    if (e.path().extension() == ".json") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

INSTANTIATE_TEST_SUITE_P(Configurations, FoldFree, ::testing::ValuesIn(configurations()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string n = info.param;
                           std::replace(n.begin(), n.end(), '.', '_');
                           return n;
                         });

}  // namespace
}  // namespace framefield
