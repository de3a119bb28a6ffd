// The 2D pipeline (image/frame_warp.h): the border modes, the per-constraint
// figures and warnings, the stage reports, stage failures and the OBJ output.
// Solves only (no pixels), so every case is a real solve on an image-sized mesh.

#include "framefield/warp2d/frame_warp.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "framefield/core/error.h"
#include "framefield/deform/frame_deformer.h"

using namespace framefield;

namespace {

ConstraintSet parse(const std::string& json, double w, double h) {
  return parse_constraints(json, "c.json", w, h);
}

bool on_border(const WarpSolution& s, int v) {
  const double x = s.mesh.V(v, 0), y = s.mesh.V(v, 1);
  return x == 0.0 || y == 0.0 || x == s.width || y == s.height;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::string kAstronaut =
    std::string(FRAMEFIELD_SOURCE_DIR) + "/images/astronaut_magnify.json";

}  // namespace

// ---------------------------------------------------------------------------
// "border": "fixed"

TEST(FrameWarpBorder, FixedKeepsEveryBorderVertexExactlyInPlace) {
  // The astronaut sample (a 512 x 512 photo) with its default border.
  const ConstraintSet c = read_constraints(kAstronaut, 512, 512);
  ASSERT_EQ(c.border, ConstraintSet::Border::fixed);
  const WarpSolution s = solve_warp(512, 512, c);
  int border = 0;
  for (int v = 0; v < s.mesh.num_vertices(); ++v) {
    if (!on_border(s, v)) continue;
    ++border;
    EXPECT_EQ(s.deformation.V(v, 0), s.mesh.V(v, 0)) << v;
    EXPECT_EQ(s.deformation.V(v, 1), s.mesh.V(v, 1)) << v;
  }
  EXPECT_GT(border, 40);
  EXPECT_EQ(static_cast<int>(s.face_stretch.border_vertices.size()), border);
  EXPECT_EQ(s.border_motion_max, 0.0);
  EXPECT_EQ(s.deformation.flipped_triangles, 0);
  EXPECT_EQ(count_flipped_triangles(s.mesh, s.deformation.V), 0);
  // The canvas is the source's, whatever the mode asks.
  for (auto mode : {WarpOptions::CanvasMode::bbox, WarpOptions::CanvasMode::source}) {
    const Canvas canvas = warp_canvas(s, mode);
    EXPECT_EQ(canvas.width, 512);
    EXPECT_EQ(canvas.height, 512);
    EXPECT_EQ(canvas.origin_x, 0.0);
    EXPECT_EQ(canvas.origin_y, 0.0);
  }
  // Every interior vertex stays inside the frame.
  EXPECT_GE(s.deformation.V.col(0).minCoeff(), 0.0);
  EXPECT_LE(s.deformation.V.col(0).maxCoeff(), 512.0);
  EXPECT_GE(s.deformation.V.col(1).minCoeff(), 0.0);
  EXPECT_LE(s.deformation.V.col(1).maxCoeff(), 512.0);
}

// The accuracy promise of the fixed border on the sample: the magnified face
// within 6% in its worst direction. (This depends on the deformer not stalling.)
TEST(FrameWarpBorder, FixedMagnifiesTheAstronautsFaceWithinSixPercent) {
  const WarpSolution s = solve_warp(512, 512, read_constraints(kAstronaut, 512, 512));
  ASSERT_EQ(s.reports.size(), 1u);
  EXPECT_GT(s.reports[0].faces, 50);
  EXPECT_LE(s.reports[0].direction_error, 0.06) << to_string(s.deformation.status);
  EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
}

TEST(FrameWarpBorder, FixedWorksWithPinsAndAllowedFlips) {
  // Pins on the border and inside; the flip limiter off.
  const ConstraintSet c = parse(R"({"version": 1, "border": "fixed",
      "constraints": [{"point": [300, 200], "radius": 80, "scale": [1.6, 1.6]}],
      "pins": [[0, 200], [600, 200], [300, 60]]})",
                                600, 400);
  WarpOptions o;
  o.deform.prevent_flips = false;
  const WarpSolution s = solve_warp(600, 400, c, o);
  for (int v : s.face_stretch.border_vertices) {
    EXPECT_EQ(s.deformation.V(v, 0), s.mesh.V(v, 0));
    EXPECT_EQ(s.deformation.V(v, 1), s.mesh.V(v, 1));
  }
  ASSERT_EQ(s.pin_error.size(), 3u);  // the file's pins only, not the border's
  for (double e : s.pin_error) EXPECT_EQ(e, 0.0);
}

TEST(FrameWarpBorder, IdentityAndFreeLetTheBorderMove) {
  for (const char* mode : {"identity", "free"}) {
    const ConstraintSet c = parse(std::string(R"({"version": 1, "border": ")") + mode +
                                      R"(", "constraints": [{"point": [226, 112], "radius": 72,
                                      "scale": [1.6, 1.6]}]})",
                                  512, 512);
    const WarpSolution s = solve_warp(512, 512, c);
    EXPECT_TRUE(s.face_stretch.border_vertices.empty()) << mode;
    EXPECT_GT(s.border_motion_median, 1.0) << mode;
    EXPECT_GE(s.border_motion_max, s.border_motion_median) << mode;
    const Canvas bbox = warp_canvas(s, WarpOptions::CanvasMode::bbox);
    EXPECT_TRUE(bbox.width != 512 || bbox.height != 512) << mode;
  }
}

// ---------------------------------------------------------------------------
// Per-constraint figures

TEST(FrameWarpReport, DirectionErrorIsTheAreaWeightedWorstSingularValue) {
  const ConstraintSet c = parse(R"({"version": 1, "constraints": [
      {"point": [300, 200], "radius": 90, "scale": [1.8, 0.7], "angle_deg": 30},
      {"stroke": [[100, 300], [300, 330], [500, 300]], "width": 40,
       "scale": [1, 1], "scale_end": [1.5, 1]}]})",
                                600, 400);
  const WarpSolution s = solve_warp(600, 400, c);
  std::vector<double> area(2, 0.0), sum(2, 0.0);
  for (size_t i = 0; i < s.face_stretch.faces.size(); ++i) {
    const int k = s.face_stretch.item[i];
    if (k < 0) continue;
    const int f = s.face_stretch.faces[i];
    const Mat2 M = image_jacobian(s.mesh, s.deformation.V, f) * s.face_stretch.stretch[i].inverse();
    const Eigen::JacobiSVD<Mat2> svd(M);
    const double sign = M.determinant() < 0 ? -1.0 : 1.0;
    const double e = std::max(std::abs(svd.singularValues()(0) - 1.0),
                              std::abs(sign * svd.singularValues()(1) - 1.0));
    area[k] += s.mesh.area(f);
    sum[k] += s.mesh.area(f) * e;
  }
  for (int k = 0; k < 2; ++k) {
    ASSERT_GT(area[k], 0.0);
    EXPECT_NEAR(s.reports[k].direction_error, sum[k] / area[k], 1e-12) << k;
    EXPECT_NEAR(s.reports[k].area, area[k], 1e-9 * area[k]) << k;
  }
}

TEST(FrameWarpReport, AnExactlyReachableStretchHasNoError) {
  // One polygon over the whole image, free border: the affine map S is reachable.
  const ConstraintSet c = parse(R"({"version": 1, "border": "free", "constraints": [
      {"polygon": [[0, 0], [200, 0], [200, 100], [0, 100]], "stretch": [[2, 0.3], [0, 0.5]]}]})",
                                200, 100);
  const WarpSolution s = solve_warp(200, 100, c);
  EXPECT_LT(s.reports[0].direction_error, 1e-6);
  EXPECT_LT(s.reports[0].error, 1e-6);
}

TEST(FrameWarpReport, DirectionErrorSeesTheSmallDirection) {
  // A thin squeeze: the relative Frobenius error is dominated by the large
  // direction and hides that the small one is far off; the per-direction one does not.
  const ConstraintSet c = parse(R"({"version": 1, "constraints": [
      {"point": [300, 200], "radius": 60, "scale": [0.01, 1]}]})",
                                600, 400);
  // The paper's iteration, which leaves the small direction far off (the fold-free
  // solve's accuracy rounds bring it to about 12%).
  WarpOptions o;
  o.deform.prevent_flips = false;
  const WarpSolution s = solve_warp(600, 400, c, o);
  const ConstraintReport& r = s.reports[0];
  EXPECT_GT(r.direction_error, 1.0);  // the x stretch is more than twice the request
  EXPECT_GT(r.direction_error, 5.0 * r.error);
  ASSERT_FALSE(s.warnings.empty());
  EXPECT_NE(s.warnings[0].find("c.json: constraints[0]"), std::string::npos) << s.warnings[0];
  EXPECT_NE(s.warnings[0].find("more than 6%"), std::string::npos) << s.warnings[0];
}

TEST(FrameWarpReport, AnItemCoveredByALaterOneOwnsNoFace) {
  const ConstraintSet c = parse(R"({"version": 1, "constraints": [
      {"point": [100, 100], "radius": 20, "scale": [2, 2]},
      {"polygon": [[50, 50], [150, 50], [150, 150], [50, 150]], "scale": [1.2, 1.2]}]})",
                                300, 200);
  const WarpSolution s = solve_warp(300, 200, c);
  ASSERT_EQ(s.reports.size(), 2u);
  EXPECT_EQ(s.reports[0].faces, 0);
  EXPECT_EQ(s.reports[0].area, 0.0);
  EXPECT_GT(s.reports[1].faces, 0);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("c.json: constraints[0] owns no face"), std::string::npos)
      << s.warnings[0];

  // The stats name it with "faces": 0 and no figures.
  const std::string path = "frame_warp_test_covered_stats.json";
  write_warp_stats(path, s, warp_canvas(s, WarpOptions::CanvasMode::bbox), 0.0);
  const nlohmann::json j = nlohmann::json::parse(read_text(path));
  const auto& item = j["constraints"][0];
  EXPECT_EQ(item["faces"].get<int>(), 0);
  for (const char* key : {"requested", "achieved", "error", "direction_error"})
    EXPECT_FALSE(item.contains(key)) << key;
  EXPECT_TRUE(j["constraints"][1].contains("direction_error"));
  EXPECT_EQ(j["warnings"].size(), 1u);
  const std::string status = j["status"].get<std::string>();
  EXPECT_TRUE(status == "converged" || status == "iteration_cap" || status == "stalled") << status;
  EXPECT_EQ(j["border"].get<std::string>(), "fixed");
  for (const char* key : {"triangulate", "interpolate", "deform", "resample", "hatch", "io"})
    EXPECT_TRUE(j["timings"].contains(key)) << key;
}

// ---------------------------------------------------------------------------
// Stage reports and stage failures

namespace {

struct Recorder {
  std::vector<std::pair<std::string, double>> calls;
  static void callback(const char* stage, double fraction, void* user) {
    static_cast<Recorder*>(user)->calls.emplace_back(stage, fraction);
  }
};

}  // namespace

TEST(FrameWarpStages, EveryStageReportsItsStartAndEnd) {
  const ConstraintSet c = parse(R"({"version": 1, "constraints": [
      {"point": [60, 40], "radius": 15, "scale": [1.5, 1.5]}]})",
                                120, 80);
  Recorder rec;
  WarpOptions o;
  o.progress = &Recorder::callback;
  o.progress_user = &rec;
  WarpSolution s = solve_warp(120, 80, c, o);
  const Image source(120, 80, 3, PixelType::u8);
  render_warp(source, s, warp_canvas(s, o.canvas), o.resample, o.progress, o.progress_user);
  std::vector<std::string> order;
  for (const auto& [stage, f] : rec.calls) {
    EXPECT_GE(f, 0.0) << stage;
    EXPECT_LE(f, 1.0) << stage;
    if (order.empty() || order.back() != stage) {
      EXPECT_EQ(f, 0.0) << stage << " starts with 0";
      order.push_back(stage);
    }
  }
  EXPECT_EQ(order, (std::vector<std::string>{"triangulate", "interpolate", "deform", "resample"}));
  EXPECT_EQ(rec.calls.back(), std::make_pair(std::string("resample"), 1.0));
  // The deformation reports every iteration in between.
  int deform_calls = 0;
  for (const auto& [stage, f] : rec.calls) deform_calls += stage == "deform";
  EXPECT_GE(deform_calls, 2 + s.deformation.iterations);
}

TEST(FrameWarpStages, AFailingStageNamesTheFileAndTheItem) {
  // A set built in code, past the parser's bounds: the interpolation cannot
  // represent its frame (S^-1 = 1e-300 I decomposes as zero).
  ConstraintSet c = parse(R"({"version": 1, "constraints": [
      {"point": [60, 40], "radius": 15, "scale": [1.5, 1.5]},
      {"point": [30, 40], "radius": 10, "scale": [1.2, 1.2]}]})",
                          120, 80);
  c.items[1].form = ConstraintItem::Form::stretch;
  c.items[1].stretch = 1e300 * Mat2::Identity();
  try {
    solve_warp(120, 80, c);
    ADD_FAILURE() << "no exception";
  } catch (const SolverError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("c.json: the interpolation failed on constraints[1]", 0), 0u) << m;
  }
}

// ---------------------------------------------------------------------------
// --mesh-out

TEST(FrameWarpObj, FlipCountAgreesWithTheObjFile) {
  // A nearly collapsed triangle (this case squashes one to ~1e-8 of its area
  // with the step-limited deformer): the OBJ must keep every orientation, so a
  // count of signed areas from the file equals the solution's count.
  const ConstraintSet c = parse(R"({"version": 1, "constraints": [
      {"point": [456.7824871718292, 446.0747488381296], "radius": 58.6263732171556,
       "scale": [0.6, 1.2]},
      {"point": [997.8809836753655, 335.3816722329335], "radius": 115.80694018583428,
       "scale": [0.6, 0.3]}],
      "pins": [[1004.3291356058058, 477.431310268845], [705.0127097144921, 430.33053196279246],
               [1180.935390624079, 790.1551512601584], [1008.1088373375475, 363.20638619626277]]})",
                                1200, 800);
  const WarpSolution s = solve_warp(1200, 800, c);
  const std::string obj = "frame_warp_test_flips.obj";
  write_warp_obj(obj, s, "source.png");
  std::vector<Vec2> v;
  std::vector<std::array<int, 3>> f;
  std::istringstream in(read_text(obj));
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream l(line);
    std::string tag;
    l >> tag;
    if (tag == "v") {
      double x = 0, y = 0;
      l >> x >> y;
      v.emplace_back(x, y);
    } else if (tag == "f") {
      std::array<int, 3> t{};
      for (int& i : t) {
        std::string corner;
        l >> corner;
        i = std::stoi(corner.substr(0, corner.find('/'))) - 1;
      }
      f.push_back(t);
    }
  }
  ASSERT_EQ(static_cast<int>(v.size()), s.mesh.num_vertices());
  ASSERT_EQ(static_cast<int>(f.size()), s.mesh.num_faces());
  for (size_t i = 0; i < v.size(); ++i) {
    ASSERT_EQ(v[i].x(), s.deformation.V(static_cast<int>(i), 0)) << "vertex " << i;
    ASSERT_EQ(v[i].y(), s.deformation.V(static_cast<int>(i), 1)) << "vertex " << i;
  }
  int flipped = 0;
  double smallest = std::numeric_limits<double>::infinity();
  for (const auto& t : f) {
    const Vec2 a = v[t[0]], b = v[t[1]], d = v[t[2]];
    const double area = (b - a).x() * (d - a).y() - (b - a).y() * (d - a).x();
    flipped += !(area > 0.0);
    smallest = std::min(smallest, area);
  }
  EXPECT_EQ(flipped, s.deformation.flipped_triangles) << "smallest doubled area " << smallest;
}
