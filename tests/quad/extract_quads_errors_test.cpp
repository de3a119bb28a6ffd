// Bad input to extract_quads: one clear InvalidInput naming the argument and the item.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "framefield/core/error.h"
#include "framefield/quad/extract_quads.h"
#include "quad_test_util.h"

using namespace framefield;
using namespace framefield::test;

namespace {

// Runs extract_quads and returns the InvalidInput message ("" if it did not throw).
std::string error_of(const TriMesh& mesh, const MatXd& uv, const QuadExtractionOptions& o = {}) {
  try {
    extract_quads(mesh, uv, o);
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

MappedMesh square() {
  return mapped_grid(4, 4, 4, 4, Mat2::Identity());
}

}  // namespace

TEST(ExtractQuadsErrors, WrongShapeOfCornerUv) {
  const MappedMesh m = square();
  EXPECT_NE(error_of(m.mesh, m.corner_uv.topRows(10)).find("#F*3 x 2"), std::string::npos);
  EXPECT_NE(error_of(m.mesh, MatXd::Zero(m.corner_uv.rows(), 3)).find("got 96 x 3"),
            std::string::npos);
}

TEST(ExtractQuadsErrors, NonFiniteAndHugeUvs) {
  const MappedMesh m = square();
  MatXd uv = m.corner_uv;
  uv(7, 1) = std::numeric_limits<double>::quiet_NaN();
  const std::string nan = error_of(m.mesh, uv);
  EXPECT_NE(nan.find("corner_uv row 7 (face 2, corner 1) is not finite"), std::string::npos) << nan;
  uv(7, 1) = std::numeric_limits<double>::infinity();
  EXPECT_NE(error_of(m.mesh, uv).find("row 7"), std::string::npos);
  uv(7, 1) = 1e9;
  EXPECT_NE(error_of(m.mesh, uv).find("exceeds"), std::string::npos);
}

TEST(ExtractQuadsErrors, NotSeamlessAcrossAnEdge) {
  const MappedMesh m = square();
  MatXd uv = m.corner_uv;
  // Shift one face by half a cell: no integer translation maps it onto its neighbours.
  for (int c = 0; c < 3; ++c) uv.row(3 * 9 + c) += Eigen::RowVector2d(0.5, 0.0);
  const std::string msg = error_of(m.mesh, uv);
  EXPECT_NE(msg.find("not seamless across edge"), std::string::npos) << msg;
  EXPECT_NE(msg.find("faces"), std::string::npos) << msg;
  EXPECT_NE(msg.find(" 9"), std::string::npos) << msg;
  // A rotation by other than k * 90 degrees is not a transition either.
  MatXd rot = m.corner_uv;
  for (int c = 0; c < 3; ++c) {
    const Eigen::RowVector2d p = rot.row(3 * 9 + c);
    rot.row(3 * 9 + c) << 0.8 * p.x() - 0.6 * p.y(), 0.6 * p.x() + 0.8 * p.y();
  }
  EXPECT_NE(error_of(m.mesh, rot).find("not seamless"), std::string::npos);
  // Within the tolerance it is accepted; beyond it refused.
  MatXd noisy = m.corner_uv;
  noisy(3 * 9, 0) += 1e-7;
  EXPECT_EQ(error_of(m.mesh, noisy), "");
  noisy(3 * 9, 0) += 1e-3;
  EXPECT_NE(error_of(m.mesh, noisy).find("seam_tolerance"), std::string::npos);
}

TEST(ExtractQuadsErrors, ConeOffTheGrid) {
  // The cube with its charts scaled by 1.5: the transitions are no longer integral.
  const MappedMesh c = cube(1, 1);
  const std::string msg = error_of(c.mesh, 1.5 * c.corner_uv);
  EXPECT_NE(msg.find("not seamless"), std::string::npos) << msg;
}

TEST(ExtractQuadsErrors, HalfTurnConeOnAHalfIntegerPoint) {
  // Integral transitions, but the cones at x = 1.5 are not grid points.
  const MappedMesh p = pillowcase(3, 2, 1.5, 1);
  const std::string msg = error_of(p.mesh, p.corner_uv);
  EXPECT_NE(msg.find("is a cone (rotation by 180 degrees"), std::string::npos) << msg;
  EXPECT_NE(msg.find("(1.5, "), std::string::npos) << msg;
  EXPECT_NE(msg.find("not an integer point"), std::string::npos) << msg;
}

TEST(ExtractQuadsErrors, OptionsOutOfRange) {
  const MappedMesh m = square();
  QuadExtractionOptions o;
  o.seam_tolerance = 0.0;
  EXPECT_NE(error_of(m.mesh, m.corner_uv, o).find("seam_tolerance"), std::string::npos);
  o.seam_tolerance = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(error_of(m.mesh, m.corner_uv, o).find("seam_tolerance"), std::string::npos);
  o = {};
  o.boundary_corner_degrees = 200;
  EXPECT_NE(error_of(m.mesh, m.corner_uv, o).find("boundary_corner_degrees"), std::string::npos);
  o = {};
  o.max_grid_points = 0;
  EXPECT_NE(error_of(m.mesh, m.corner_uv, o).find("max_grid_points"), std::string::npos);
}

TEST(ExtractQuadsErrors, TooManyGridPointsIsRefusedNotAllocated) {
  const MappedMesh m = square();
  QuadExtractionOptions o;
  o.max_grid_points = 1000;
  // 4e6 cells: refused before the search, from the UV area.
  const std::string msg = error_of(m.mesh, 500.0 * m.corner_uv, o);
  EXPECT_NE(msg.find("more than 1000 grid points"), std::string::npos) << msg;
  // 1600 cells: found to be too many during the search.
  o.max_grid_points = 1500;
  EXPECT_NE(error_of(m.mesh, 10.0 * m.corner_uv, o).find("more than 1500"), std::string::npos);
  // Slivers of no area spanning many grid lines: the search itself is bounded.
  MatXd sliver = m.corner_uv;
  for (Eigen::Index r = 0; r < sliver.rows(); ++r) sliver.row(r) << 4e6 * sliver(r, 0), 0.5;
  // (36 edges crossing 4e6 lines each: past the budget of 16 * 10 + 1e8 steps.)
  o.max_grid_points = 10;
  const std::string thin = error_of(m.mesh, sliver, o);
  EXPECT_NE(thin.find("more than 10 grid points"), std::string::npos) << thin;
}
