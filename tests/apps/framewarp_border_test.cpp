// framewarp end to end: the fixed border, the figures it reports (status, both
// errors, warnings, stages), the flip count against the --mesh-out file, and
// hostile constraint files. The ctest TIMEOUT of this executable is the hang
// detector for the hostile files; nothing here is timed.

#include <gtest/gtest.h>

#include "app_runner.h"

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "framefield/imageio/image_io.h"

namespace ff = framefield;
namespace ft = framefield::test;

namespace {

const std::string kImages = std::string(FRAMEFIELD_SOURCE_DIR) + "/images";

using ft::Outcome;
using ft::read_text_file;
using ft::run_app;
using ft::unique_name;

std::string write_file(const std::string& name, const std::string& text) {
  return ft::write_text_file(name, text);
}

nlohmann::json read_json(const std::string& path) {
  return nlohmann::json::parse(read_text_file(path));
}

/// A w x h RGB PPM (a gradient), private to the test.
std::string ppm(int w, int h) {
  const std::string path = unique_name(std::to_string(w) + "x" + std::to_string(h) + ".ppm");
  ff::Image img(w, h, 3, ff::PixelType::u8);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = img.pixels<std::uint8_t>() + (static_cast<size_t>(y) * w + x) * 3;
      p[0] = static_cast<std::uint8_t>(x);
      p[1] = static_cast<std::uint8_t>(y);
      p[2] = static_cast<std::uint8_t>(x ^ y);
    }
  ff::write_image(path, img);
  return path;
}

std::string points(const std::vector<std::array<double, 2>>& pts) {
  std::ostringstream s;
  s.precision(17);
  s << "[";
  for (size_t i = 0; i < pts.size(); ++i)
    s << (i ? ", [" : "[") << pts[i][0] << ", " << pts[i][1] << "]";
  s << "]";
  return s.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string l;
  while (std::getline(in, l)) out.push_back(l);
  return out;
}

}  // namespace

TEST(FramewarpBorder, FixedKeepsTheSourceFrame) {
  const std::string out = unique_name("out.png"), stats = unique_name("stats.json");
  const Outcome r = run_app("framewarp", kImages + "/astronaut.png -c " + kImages +
                                             "/astronaut_magnify.json -o " + out +
                                             " --canvas bbox --stats " + stats);
  ASSERT_EQ(r.code, 0) << r.err;
  const ff::Image img = ff::read_image(out);
  EXPECT_EQ(img.width, 512);
  EXPECT_EQ(img.height, 512);
  const nlohmann::json s = read_json(stats);
  EXPECT_EQ(s["border"], "fixed");
  EXPECT_EQ(s["border_motion"]["max"].get<double>(), 0.0);
  EXPECT_EQ(s["output"]["width"].get<int>(), 512);
  EXPECT_EQ(s["flipped_triangles"].get<int>(), 0);
  // The sample keeps its promise in the worst direction, so no warning.
  EXPECT_LE(s["constraints"][0]["direction_error"].get<double>(), 0.06);
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
}

TEST(FramewarpBorder, VerboseNamesEveryStageAsItStartsAndTheStatus) {
  const std::string c = write_file(unique_name("c.json"), R"({"version": 1, "constraints": [
      {"point": [30, 20], "radius": 10, "scale": [1.4, 1.4]}]})");
  const std::string stats = unique_name("stats.json");
  const Outcome r =
      run_app("framewarp", ppm(64, 48) + " -c " + c + " -o " + unique_name("o.png") + " --hatch " +
                               unique_name("h.png") + " --stats " + stats + " -v");
  ASSERT_EQ(r.code, 0) << r.err;
  std::vector<std::string> stages;
  for (const std::string& l : lines_of(r.err))
    if (l.rfind("framewarp: ", 0) == 0 && l.find(' ', 11) == std::string::npos)
      stages.push_back(l.substr(11));
  EXPECT_EQ(stages, (std::vector<std::string>{"triangulate", "interpolate", "deform", "resample",
                                              "write", "hatch"}))
      << r.err;
  // Not a terminal: no progress bar.
  EXPECT_EQ(r.err.find('\r'), std::string::npos);
  const nlohmann::json s = read_json(stats);
  const std::string status = s["status"];
  EXPECT_TRUE(status == "converged" || status == "iteration_cap" || status == "stalled") << status;
  EXPECT_NE(r.err.find("iterations, " + status + ")"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("worst direction"), std::string::npos) << r.err;
  EXPECT_GT(s["timings"]["hatch"].get<double>(), 0.0);
  for (const auto& item : s["constraints"]) {
    EXPECT_TRUE(item.contains("error"));
    EXPECT_GE(item["direction_error"].get<double>(), 0.0);
  }
}

TEST(FramewarpBorder, WarnsWhenAConstraintEndsAboveSixPercent) {
  // Ten times larger inside a fixed frame: far from reachable.
  const std::string c = write_file(unique_name("ten.json"), R"({"version": 1, "constraints": [
      {"point": [32, 24], "radius": 8, "scale": [10, 10]}]})");
  const std::string stats = unique_name("stats.json");
  const Outcome r = run_app(
      "framewarp", ppm(64, 48) + " -c " + c + " -o " + unique_name("o.png") + " --stats " + stats);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("framewarp: warning: " + c + ": constraints[0] ends "), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("more than 6%"), std::string::npos) << r.err;
  const nlohmann::json s = read_json(stats);
  EXPECT_GT(s["max_direction_error"].get<double>(), 0.06);
  EXPECT_EQ(s["warnings"].size(), 1u);
  // -q prints nothing, not even the warning.
  const Outcome q =
      run_app("framewarp", ppm(64, 48) + " -c " + c + " -o " + unique_name("q.png") + " -q");
  EXPECT_EQ(q.code, 0);
  EXPECT_EQ(q.err, "");
}

TEST(FramewarpBorder, AnItemCoveredByALaterOneHasNoFigures) {
  const std::string c = write_file(unique_name("covered.json"), R"({"version": 1, "constraints": [
      {"point": [32, 24], "radius": 5, "scale": [2, 2]},
      {"polygon": [[20, 12], [44, 12], [44, 36], [20, 36]], "scale": [1.1, 1.1]}]})");
  const std::string stats = unique_name("stats.json");
  const Outcome r = run_app("framewarp", ppm(64, 48) + " -c " + c + " -o " + unique_name("o.png") +
                                             " --stats " + stats + " -v");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: " + c + ": constraints[0] owns no face"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("constraint 0: no face of its own"), std::string::npos) << r.err;
  const nlohmann::json s = read_json(stats);
  EXPECT_EQ(s["constraints"][0]["faces"].get<int>(), 0);
  EXPECT_FALSE(s["constraints"][0].contains("requested"));
  EXPECT_FALSE(s["constraints"][0].contains("achieved"));
  EXPECT_GT(s["constraints"][1]["faces"].get<int>(), 0);
}

TEST(FramewarpBorder, FlipCountAgreesWithTheMeshOut) {
  // A configuration whose step-limited deformation squashes one triangle to
  // about 1e-8 of its area: the OBJ must keep its orientation.
  const std::string c = write_file(unique_name("squash.json"), R"({"version": 1, "constraints": [
      {"point": [456.7824871718292, 446.0747488381296], "radius": 58.6263732171556,
       "scale": [0.6, 1.2]},
      {"point": [997.8809836753655, 335.3816722329335], "radius": 115.80694018583428,
       "scale": [0.6, 0.3]}],
      "pins": [[1004.3291356058058, 477.431310268845], [705.0127097144921, 430.33053196279246],
               [1180.935390624079, 790.1551512601584], [1008.1088373375475, 363.20638619626277]]})");
  const std::string obj = unique_name("mesh.obj"), stats = unique_name("stats.json");
  const Outcome r =
      run_app("framewarp", ppm(1200, 800) + " -c " + c + " -o " + unique_name("o.ppm") +
                               " --mesh-out " + obj + " --stats " + stats);
  ASSERT_EQ(r.code, 0) << r.err;
  std::vector<std::array<double, 2>> v;
  int flipped = 0, faces = 0;
  for (const std::string& line : lines_of(read_text_file(obj))) {
    std::istringstream l(line);
    std::string tag;
    l >> tag;
    if (tag == "v") {
      std::array<double, 2> p{};
      l >> p[0] >> p[1];
      v.push_back(p);
    } else if (tag == "f") {
      int id[3];
      for (int& i : id) {
        std::string corner;
        l >> corner;
        i = std::stoi(corner.substr(0, corner.find('/'))) - 1;
      }
      const auto &a = v.at(id[0]), &b = v.at(id[1]), &d = v.at(id[2]);
      const double area = (b[0] - a[0]) * (d[1] - a[1]) - (b[1] - a[1]) * (d[0] - a[0]);
      flipped += !(area > 0.0);
      ++faces;
    }
  }
  const nlohmann::json s = read_json(stats);
  EXPECT_EQ(faces, s["triangles"].get<int>());
  EXPECT_EQ(flipped, s["flipped_triangles"].get<int>());
}

// ---------------------------------------------------------------------------
// Hostile constraint files: refused with the file, the item and the field, or
// accepted and solved; either way quickly (ctest TIMEOUT).

namespace {

void expect_refused(const std::string& json, std::initializer_list<std::string> fragments) {
  const std::string c = write_file(unique_name("hostile.json"), json);
  const std::string out = unique_name("out.ppm");
  std::filesystem::remove(out);
  const Outcome r = run_app("framewarp", ppm(600, 400) + " -c " + c + " -o " + out);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("framewarp: error: " + c + ": "), std::string::npos) << r.err;
  for (const std::string& f : fragments) EXPECT_NE(r.err.find(f), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

void expect_solved(const std::string& json) {
  const std::string c = write_file(unique_name("huge.json"), json);
  const Outcome r =
      run_app("framewarp", ppm(600, 400) + " -c " + c + " -o " + unique_name("out.ppm"));
  EXPECT_EQ(r.code, 0) << r.err;
}

std::string disk_with_scale(const char* s) {
  return std::string(
             R"({"version": 1, "constraints": [{"point": [300, 200], "radius": 50, "scale": [)") +
         s + ", " + s + "]}]}";
}

}  // namespace

TEST(FramewarpHostile, ScalesTheSolveCannotRepresent) {
  for (const char* s : {"1e20", "1e-20", "1e300"})
    expect_refused(disk_with_scale(s), {"constraints[0].scale[0]", "must be in [1e-6, 1e6]"});
  expect_refused(R"({"version": 1, "constraints": [{"point": [300, 200], "radius": 50,
                     "frame": [[1e-300, 0], [0, 1e-300]]}]})",
                 {"constraints[0].frame", "singular values"});
}

TEST(FramewarpHostile, HugeRadiusAndWidthAreClipped) {
  expect_solved(R"({"version": 1, "border": "free", "constraints": [
      {"point": [300, 200], "radius": 1e300, "scale": [1.2, 1.2]}]})");
  expect_solved(R"({"version": 1, "border": "free", "constraints": [
      {"stroke": [[100, 100], [200, 200]], "width": 1e308, "scale": [1.2, 1.2]}]})");
}

TEST(FramewarpHostile, TwentyThousandVertexPolygon) {
  std::vector<std::array<double, 2>> p;
  for (int i = 0; i < 20000; ++i) {
    const double a = 2.0 * 3.14159265358979 * i / 20000;
    p.push_back({300 + 150 * std::cos(a), 200 + 150 * std::sin(a)});
  }
  expect_refused(
      R"({"version": 1, "constraints": [{"polygon": )" + points(p) + R"(, "scale": [1.2, 1.2]}]})",
      {"constraints[0].polygon", "has 20000 vertices (at most 4096)"});
}

TEST(FramewarpHostile, ThreeThousandPointZigzagStroke) {
  std::vector<std::array<double, 2>> z;
  for (int i = 0; i < 3000; ++i) z.push_back({50 + i * 0.16, 200.0 + (i % 2 ? 10 : -10)});
  expect_refused(R"({"version": 1, "constraints": [{"stroke": )" + points(z) +
                     R"(, "width": 20, "scale": [1.3, 1]}]})",
                 {"constraints[0].stroke", "its outline"});
}

TEST(FramewarpHostile, TwentyThousandPins) {
  std::vector<std::array<double, 2>> p;
  for (int i = 0; i < 20000; ++i) p.push_back({1 + (i % 200) * 2.9, 1 + (i / 200) * 3.9});
  expect_refused(R"({"version": 1, "constraints": [], "pins": )" + points(p) + "}",
                 {"pins: has 20000 pins (at most 1024)"});
}

TEST(FramewarpHostile, DenseButValidStrokeIsSolved) {
  // 4000 points 0.125 px apart: simplified before its outline is traced (this
  // crashed the triangulation before).
  std::vector<std::array<double, 2>> p;
  for (int i = 0; i < 4000; ++i) {
    const double x = 50.0 + 0.125 * i;
    p.push_back({x, 200.0 + 80.0 * std::sin(x / 40.0)});
  }
  expect_solved(R"({"version": 1, "constraints": [{"stroke": )" + points(p) +
                R"(, "width": 40, "scale": [1.3, 1]}]})");
}

TEST(FramewarpHostile, ManyOverlappingDisksAreSolved) {
  // 60 disks crossing each other: thousands of outline crossings, which crashed
  // the triangulation before they became input points (100 disks ran for minutes).
  std::string items;
  for (int i = 0; i < 60; ++i) {
    const double x = 300 + 250 * std::cos(i * 2.39996), y = 200 + 170 * std::sin(i * 2.39996);
    items += std::string(i ? ", " : "") + R"({"point": [)" + std::to_string(std::round(x)) + ", " +
             std::to_string(std::round(y)) + R"(], "radius": 120, "scale": [1.1, 1.1]})";
  }
  expect_solved(R"({"version": 1, "constraints": [)" + items + "]}");
}
