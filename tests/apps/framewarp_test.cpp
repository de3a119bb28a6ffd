// End-to-end tests of the framewarp command line: exit codes, messages, outputs,
// and the accuracy promised for the bundled samples.

#include <gtest/gtest.h>

#include "app_runner.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "framefield/imageio/image_io.h"

namespace fs = std::filesystem;
namespace ff = framefield;

using framefield::test::Outcome;
using framefield::test::run_app;
using framefield::test::unique_name;

namespace {

const std::string kBin = std::string(FRAMEFIELD_BIN_DIR) + "/framewarp";
const std::string kImages = std::string(FRAMEFIELD_SOURCE_DIR) + "/images";

Outcome framewarp(const std::string& args) {
  return run_app("framewarp", args);
}

std::string write_file(const std::string& name, const std::string& text) {
  std::ofstream(name) << text;
  return name;
}

/// A small RGB test image (a gradient), written once.
std::string small_image() {
  const std::string path = unique_name("small.png");
  {
    ff::Image img(64, 48, 3, ff::PixelType::u8);
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 64; ++x) {
        std::uint8_t* p = img.pixels<std::uint8_t>() + (y * 64 + x) * 3;
        p[0] = static_cast<std::uint8_t>(4 * x);
        p[1] = static_cast<std::uint8_t>(5 * y);
        p[2] = static_cast<std::uint8_t>((x * y) % 256);
      }
    ff::write_image(path, img);
  }
  return path;
}

/// Runs a constraints document that must fail with exit code 2, a message that
/// contains every `expected` fragment, and no output file.
void expect_bad_constraints(const std::string& json, std::initializer_list<std::string> expected) {
  const std::string c = write_file(unique_name("bad.json"), json);
  const std::string out = unique_name("out.png");
  fs::remove(out);
  const Outcome r = framewarp(small_image() + " -c " + c + " -o " + out);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(c), std::string::npos) << r.err;
  for (const std::string& e : expected) EXPECT_NE(r.err.find(e), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
}

}  // namespace

TEST(Framewarp, HelpAndVersion) {
  Outcome r = framewarp("--help");
  EXPECT_EQ(r.code, 0);
  r = framewarp("--version");
  EXPECT_EQ(r.code, 0);
}

TEST(Framewarp, HelpListsEveryFlagWithItsDefault) {
  const std::string out = unique_name("help.txt");
  ASSERT_EQ(std::system((kBin + " --help > " + out).c_str()), 0);
  std::ifstream in(out);
  std::stringstream s;
  s << in.rdbuf();
  for (const char* flag : {"--constraints", "--output", "--mesh-out", "--stats", "--hatch",
                           "--triangles", "--interp", "--canvas", "--lambda", "--iterations",
                           "--threads", "--fidelity", "--map-out", "--map-in", "Example"})
    EXPECT_NE(s.str().find(flag), std::string::npos) << flag;
  EXPECT_NE(s.str().find("0.1"), std::string::npos);  // the default lambda
}

TEST(Framewarp, UsageErrorsExitWithOne) {
  EXPECT_EQ(framewarp(small_image() + " -c x.json").code, 1);   // no -o
  EXPECT_EQ(framewarp(small_image() + " -o out.png").code, 1);  // no -c / --map-in
  EXPECT_EQ(framewarp(small_image() + " -c x.json -o o.png --interp bogus").code, 1);
  EXPECT_EQ(framewarp(small_image() + " -c x.json -o o.png --lambda -1").code, 1);
  EXPECT_EQ(framewarp(small_image() + " -c x.json -o o.png --lambda nan").code, 1);
  EXPECT_EQ(framewarp(small_image() + " -c x.json -o o.png --tolerance nan").code, 1);
  EXPECT_EQ(framewarp(small_image() + " -c x.json -o o.png --fidelity inf").code, 1);
  EXPECT_EQ(framewarp(small_image() + " -c x.json -o o.png --canvas nowhere").code, 1);
  EXPECT_EQ(framewarp(small_image() + " -c x.json -o o.png --iterations -3").code, 1);
  EXPECT_EQ(framewarp(small_image() + " -c x.json -o o.png --frobnicate").code, 1);
}

TEST(Framewarp, ChoicesAreReadByName) {
  const std::string c = write_file(unique_name("c.json"), R"({"version": 1, "constraints": []})");
  for (const char* flags : {"--interp nearest --canvas bbox", "--interp CUBIC --canvas Source",
                            "--interp lanczos", "--interp linear --canvas source"}) {
    const Outcome r =
        framewarp(small_image() + " -c " + c + " -o " + unique_name("o.png") + " " + flags);
    EXPECT_EQ(r.code, 0) << flags << ": " << r.err;
  }
  const Outcome r = framewarp(small_image() + " -c " + c + " -o o.png --interp bogus");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("'bogus' is not one of"), std::string::npos) << r.err;
}

TEST(Framewarp, MissingOrUnreadableImage) {
  const std::string c =
      write_file(unique_name("empty.json"), R"({"version": 1, "constraints": []})");
  Outcome r = framewarp("no_such_image.png -c " + c + " -o out_missing.png");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no_such_image.png"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists("out_missing.png"));
  const std::string garbage =
      write_file(unique_name("garbage.png"), "this is not a png file at all");
  r = framewarp(garbage + " -c " + c + " -o out_garbage.png");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(garbage), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists("out_garbage.png"));
}

TEST(Framewarp, MissingConstraintsFile) {
  const Outcome r = framewarp(small_image() + " -c no_such.json -o out.png");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no_such.json"), std::string::npos) << r.err;
}

TEST(Framewarp, MalformedJson) {
  expect_bad_constraints(R"({"version": 1, "constraints": [ {"point": [1, 2], )", {});
}

TEST(Framewarp, NotANumber) {
  expect_bad_constraints(R"({"version": 1, "constraints": [{"point": [10, 10], "radius": 5,
                             "scale": [NaN, 1]}]})",
                         {});
  expect_bad_constraints(R"({"version": 1, "constraints": [{"point": [10, 10], "radius": 5,
                             "scale": [1e999, 1]}]})",
                         {"constraints[0]", "scale"});
  expect_bad_constraints(R"({"version": 1, "constraints": [{"point": [10, 10], "radius": "five",
                             "scale": [1, 1]}]})",
                         {"constraints[0]", "radius"});
}

TEST(Framewarp, ConstraintOutsideTheImage) {
  expect_bad_constraints(R"({"version": 1, "constraints": [{"point": [500, 10], "radius": 5,
                             "scale": [2, 2]}]})",
                         {"constraints[0]", "point"});
}

TEST(Framewarp, ZeroOrNegativeScale) {
  expect_bad_constraints(R"({"version": 1, "constraints": [{"point": [10, 10], "radius": 5,
                             "scale": [0, 1]}]})",
                         {"constraints[0]", "scale"});
  expect_bad_constraints(R"({"version": 1, "constraints": [{"point": [10, 10], "radius": 5,
                             "scale": [1, -2]}]})",
                         {"constraints[0]", "scale"});
}

TEST(Framewarp, DeterminantNotPositive) {
  expect_bad_constraints(R"({"version": 1, "constraints": [{"point": [10, 10], "radius": 5,
                             "stretch": [[1, 0], [0, -1]]}]})",
                         {"constraints[0]", "stretch"});
  expect_bad_constraints(R"({"version": 1, "constraints": [{"point": [10, 10], "radius": 5,
                             "frame": [[1, 2], [2, 4]]}]})",
                         {"constraints[0]", "frame"});
}

TEST(Framewarp, UnknownKey) {
  expect_bad_constraints(R"({"version": 1, "constraints": [{"point": [10, 10], "radius": 5,
                             "scale": [1, 1], "colour": "red"}]})",
                         {"constraints[0]", "colour"});
  expect_bad_constraints(R"({"version": 1, "constrains": []})", {"constrains"});
}

TEST(Framewarp, BadPolygons) {
  expect_bad_constraints(R"({"version": 1, "constraints": [{"polygon": [], "scale": [1, 1]}]})",
                         {"constraints[0]", "polygon"});
  expect_bad_constraints(R"({"version": 1, "constraints": [{"polygon": [[5, 5], [40, 40],
                             [40, 5], [5, 40]], "scale": [1.5, 1]}]})",
                         {"constraints[0]", "polygon"});
}

TEST(Framewarp, ContradictingPins) {
  expect_bad_constraints(R"({"version": 1, "constraints": [{"polygon": [[5, 5], [50, 5],
                             [50, 40], [5, 40]], "scale": [2, 1],
                             "pins": [[10, 20], [45, 20]]}]})",
                         {"pins"});
}

TEST(Framewarp, WrongVersion) {
  expect_bad_constraints(R"({"version": 7, "constraints": []})", {"version"});
}

TEST(Framewarp, IdentityWarpIsPixelExact) {
  // Every border mode, also on the default (bounding box) canvas: no ring of empty pixels
  // around the image where the solver leaves the border 1e-10 px off.
  for (const char* border : {"fixed", "identity", "free"}) {
    const std::string c =
        write_file(unique_name("identity.json"), std::string(R"({"version": 1, "border": ")") +
                                                     border + R"(", "constraints": []})");
    for (const char* canvas : {" --canvas source", ""}) {
      const std::string what = std::string(border) + canvas;
      const Outcome r =
          framewarp(small_image() + " -c " + c + " -o " + unique_name("out.png") + canvas);
      ASSERT_EQ(r.code, 0) << r.err;
      const ff::Image in = ff::read_image(small_image());
      const ff::Image out = ff::read_image(unique_name("out.png"));
      ASSERT_EQ(out.width, in.width) << what;
      ASSERT_EQ(out.height, in.height) << what;
      ASSERT_EQ(out.channels, 4);
      for (std::size_t p = 0; p < in.pixel_count(); ++p) {
        for (int k = 0; k < 3; ++k)
          ASSERT_EQ(out.pixels<std::uint8_t>()[4 * p + k], in.pixels<std::uint8_t>()[3 * p + k])
              << "pixel " << p << " " << what;
        ASSERT_EQ(out.pixels<std::uint8_t>()[4 * p + 3], 255) << "pixel " << p << " " << what;
      }
    }
  }
}

/// Every bundled sample: each constrained region within 6% of its request in its
/// worst direction (ConstraintReport::direction_error), pins
/// within 0.2 px, no flipped triangle, and every output written.
class Samples : public ::testing::TestWithParam<std::pair<const char*, const char*>> {};

TEST_P(Samples, MeetTheAccuracyPromise) {
  const std::string image = kImages + "/" + GetParam().first;
  const std::string constraints = kImages + "/" + GetParam().second;
  const std::string stem = fs::path(GetParam().second).stem().string();
  const Outcome r =
      framewarp(image + " -c " + constraints + " -o " + stem + ".png --stats " + stem +
                ".json --mesh-out " + stem + ".obj --hatch " + stem + "_hatch.png");
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(stem + ".json");
  const nlohmann::json stats = nlohmann::json::parse(in);
  EXPECT_EQ(stats["flipped_triangles"].get<int>(), 0);
  ASSERT_FALSE(stats["constraints"].empty());
  for (const auto& item : stats["constraints"]) {
    EXPECT_GT(item["faces"].get<int>(), 0);
    // The promise holds in every direction, not only on average (Frobenius).
    EXPECT_LT(item["direction_error"].get<double>(), 0.06) << "item " << item["item"];
  }
  EXPECT_TRUE(stats["warnings"].empty()) << stats["warnings"];
  for (const auto& e : stats["pin_error"]) EXPECT_LT(e.get<double>(), 0.2);
  for (const char* key : {"triangulate", "interpolate", "deform", "resample", "io"})
    EXPECT_GE(stats["timings"][key].get<double>(), 0.0) << key;
  EXPECT_GT(stats["timings"]["hatch"].get<double>(), 0.0);  // --hatch has its own time
  EXPECT_TRUE(fs::exists(stem + ".obj"));
  EXPECT_TRUE(fs::exists(stem + ".mtl"));
  EXPECT_TRUE(fs::exists(stem + "_hatch.png"));
  EXPECT_TRUE(fs::exists(stem + "_hatch_warped.png"));
}

INSTANTIATE_TEST_SUITE_P(
    Bundled, Samples,
    ::testing::Values(std::make_pair("astronaut.png", "astronaut_magnify.json"),
                      std::make_pair("rocket.jpg", "rocket_wider_shorter.json"),
                      std::make_pair("coffee.png", "coffee_spoon_stroke.json"),
                      std::make_pair("coffee.png", "coffee_anisotropic.json"),
                      std::make_pair("camera.png", "camera_shear_band.json")),
    [](const auto& info) { return fs::path(info.param.second).stem().string(); });

TEST(Framewarp, SavedMapAppliesTheSameWarpToALabelMask) {
  const std::string c = write_file(
      unique_name("c.json"),
      R"({"version": 1, "constraints": [{"point": [32, 24], "radius": 12, "scale": [1.5, 1.5]}]})");
  const std::string map = unique_name("map.exr"), warped = unique_name("warped.png");
  Outcome r = framewarp(small_image() + " -c " + c + " -o " + warped + " --map-out " + map);
  ASSERT_EQ(r.code, 0) << r.err;
  // Applying the saved map to the same image reproduces the warp (but for the antialiased
  // outline, which a map of pixel centres does not hold).
  const std::string again = unique_name("again.png");
  r = framewarp(small_image() + " --map-in " + map + " -o " + again);
  ASSERT_EQ(r.code, 0) << r.err;
  const ff::Image a = ff::read_image(warped), b = ff::read_image(again);
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.height, b.height);
  int differ = 0;
  for (std::size_t k = 0; k < a.data.size(); ++k) {
    const int alpha = a.data[k / 4 * 4 + 3];
    if (alpha > 0 && alpha < 255) continue;  // on the outline
    differ += std::abs(int(a.data[k]) - int(b.data[k])) > 2;
  }
  EXPECT_LT(differ, static_cast<int>(a.data.size() / 200)) << "of " << a.data.size();

  // A label mask with nearest-neighbour sampling keeps exactly its label values.
  ff::Image labels(64, 48, 1, ff::PixelType::u8);
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x)
      labels.pixels<std::uint8_t>()[y * 64 + x] = (x / 8 + y / 8) % 3 * 7;
  const std::string mask = unique_name("labels.png"), mask_out = unique_name("labels_out.png");
  ff::write_image(mask, labels);
  r = framewarp(mask + " --map-in " + map + " --interp nearest -o " + mask_out);
  ASSERT_EQ(r.code, 0) << r.err;
  const ff::Image m = ff::read_image(mask_out);
  ASSERT_EQ(m.channels, 2);
  int inside = 0;
  for (std::size_t p = 0; p < m.pixel_count(); ++p) {
    const std::uint8_t v = m.pixels<std::uint8_t>()[2 * p],
                       alpha = m.pixels<std::uint8_t>()[2 * p + 1];
    if (alpha == 0) continue;
    ++inside;
    EXPECT_TRUE(v == 0 || v == 7 || v == 14) << "pixel " << p << " has label " << int(v);
  }
  EXPECT_GT(inside, 64 * 48 / 2);

  // A map made for another image size is refused.
  ff::write_image(unique_name("big.png"), ff::Image(80, 48, 3, ff::PixelType::u8));
  r = framewarp(unique_name("big.png") + " --map-in " + map + " -o " + unique_name("no.png"));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_FALSE(fs::exists(unique_name("no.png")));
}

TEST(Framewarp, HardPinsStayExactlySoftPinsNearly) {
  const std::string c = write_file(unique_name("c.json"), R"({"version": 1, "border": "free",
      "constraints": [{"point": [32, 24], "radius": 10, "scale": [1.5, 1.5]}],
      "pins": [[6, 24], [58, 24]]})");
  for (const bool soft : {false, true}) {
    const std::string stats = unique_name(soft ? "soft.json" : "hard.json");
    const Outcome r = framewarp(small_image() + " -c " + c + " -o " + unique_name("o.png") +
                                " --stats " + stats + (soft ? " --soft-pins" : ""));
    ASSERT_EQ(r.code, 0) << r.err;
    std::ifstream in(stats);
    const nlohmann::json s = nlohmann::json::parse(in);
    ASSERT_EQ(s["pin_error"].size(), 2u);
    double worst = 0.0;
    for (const auto& e : s["pin_error"]) worst = std::max(worst, e.get<double>());
    if (soft) {
      EXPECT_GT(worst, 1e-6);  // pulled, not held: the magnified disk pushes them a little
      EXPECT_LT(worst, 1.0);
    } else {
      EXPECT_LT(worst, 1e-9);
    }
  }
}
