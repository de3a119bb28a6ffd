// framewarp's outputs and inputs end to end: every output checked before solving, all of
// them or none written, no output replacing an input or another output, --map-in refusing
// the flags it would ignore, hostile and damaged images refused with the file's name, and
// what photo users expect (orientation, colour profile, the format the name asks for).

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include "app_runner.h"
#include "framefield/core/image.h"
#include "framefield/imageio/image_io.h"

namespace fs = std::filesystem;
namespace ff = framefield;

using namespace framefield::test;  // run_app, unique_name, Outcome

namespace {

const std::string kImages = std::string(FRAMEFIELD_SOURCE_DIR) + "/images";
const std::string kTestData = std::string(FRAMEFIELD_SOURCE_DIR) + "/tests/data/image";

Outcome framewarp(const std::string& args) {
  return run_app("framewarp", args);
}

/// An empty folder private to the running test (outputs go there, so that what a run
/// leaves behind can be listed, hidden files included).
std::string scratch() {
  const std::string dir = fs::absolute(unique_name("dir")).string();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::set<std::string> listing(const std::string& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    names.insert(fs::relative(e.path(), dir).string());
  return names;
}

std::string write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A small RGB picture (64 x 48, PNG) in `dir`: every byte different from its neighbours.
std::string small_image(const std::string& dir) {
  ff::Image img(64, 48, 3, ff::PixelType::u8);
  for (std::size_t k = 0; k < img.data.size(); ++k)
    img.data[k] = static_cast<std::uint8_t>((k * 37) % 251);
  const std::string path = dir + "/small.png";
  ff::write_image(path, img);
  return path;
}

/// A constraint file that magnifies the middle of the small image.
std::string magnify(const std::string& dir) {
  return write_text(dir + "/c.json",
                    R"({"version": 1, "border": "identity", "constraints": [{"point": [32, 24], "radius": 10,
                        "scale": [1.5, 1.5]}]})");
}

void expect_contains(const std::string& text, std::initializer_list<std::string> parts) {
  for (const std::string& p : parts) EXPECT_NE(text.find(p), std::string::npos) << text;
}

}  // namespace

TEST(FramewarpOutputs, AllOutputsAreWrittenTogetherAndNothingElse) {
  const std::string d = scratch();
  const std::string img = small_image(d), c = magnify(d);
  const Outcome r =
      framewarp(img + " -c " + c + " -o " + d + "/out.png --mesh-out " + d + "/mesh.obj --stats " +
                d + "/stats.json --map-out " + d + "/map.exr --hatch " + d + "/field.jpg -q");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::set<std::string> want = {"small.png", "c.json",    "out.png",
                                      "mesh.obj",  "mesh.mtl",  "stats.json",
                                      "map.exr",   "field.jpg", "field_warped.jpg"};
  EXPECT_EQ(listing(d), want) << "no staging folder or temporary file is left";
  // The OBJ names its .mtl by the final name.
  expect_contains(file_bytes(d + "/mesh.obj"), {"mtllib mesh.mtl"});
  // --hatch x.jpg writes JPEG, not PNG bytes under a .jpg name.
  for (const char* name : {"/field.jpg", "/field_warped.jpg"})
    EXPECT_EQ(file_bytes(d + name).substr(0, 3), "\xff\xd8\xff") << name;
  EXPECT_EQ(file_bytes(d + "/out.png").substr(1, 3), "PNG");
}

TEST(FramewarpOutputs, AnOutputThatCannotBeWrittenFailsBeforeSolvingAndLeavesNothing) {
  const std::string d = scratch();
  const std::string img = small_image(d), c = magnify(d);
  write_text(d + "/a_file", "x");
  write_text(d + "/old.png", "the previous output");
  // Every output is asked for; each case replaces one of them by a name that cannot work.
  const std::map<std::string, std::string> good = {{"-o", d + "/old.png"},
                                                   {"--mesh-out", d + "/m.obj"},
                                                   {"--stats", d + "/s.json"},
                                                   {"--map-out", d + "/w.exr"},
                                                   {"--hatch", d + "/h.png"}};
  struct Case {
    std::string flag, value;
    std::initializer_list<std::string> message;
  };
  const Case cases[] = {
      {"--mesh-out", d + "/missing/m2.obj", {"--mesh-out", "missing", "does not exist"}},
      {"--stats", d + "/a_file/s2.json", {"--stats", "a_file", "not a folder"}},
      {"--stats", "/proc/framewarp_stats.json", {"--stats", "/proc", "cannot be written"}},
      {"--stats", d, {"--stats", "is a folder"}},
      {"--map-out", d + "/w2.png", {"--map-out", "w2.png", ".exr"}},
      {"--hatch", d + "/field", {"--hatch", "field", "no extension"}},
      {"--mesh-out", d + "/m2.ply", {"--mesh-out", "m2.ply", ".obj"}},
      {"-o", d + "/o.unknownformat", {"-o", "o.unknownformat"}},
  };
  const std::set<std::string> before = listing(d);
  for (const Case& k : cases) {
    SCOPED_TRACE(k.flag + " " + k.value);
    std::string args = img + " -c " + c + " -v";
    for (const auto& [flag, value] : good)
      args += " " + flag + " " + (flag == k.flag ? k.value : value);
    const Outcome r = framewarp(args);
    EXPECT_EQ(r.code, 2) << r.err;
    expect_contains(r.err, k.message);
    EXPECT_EQ(r.err.find("triangles"), std::string::npos) << "it failed before solving";
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(listing(d), before);
    EXPECT_EQ(file_bytes(d + "/old.png"), "the previous output");
  }
}

TEST(FramewarpOutputs, AFailureAfterSolvingLeavesNoOutputAndKeepsTheOldOne) {
  const std::string d = scratch();
  const std::string img = small_image(d), c = magnify(d);
  write_text(d + "/old.png", "the previous output");
  const std::set<std::string> before = listing(d);
  // The warped canvas (larger than the 64 x 48 source) is above --max-pixels: found after
  // the solve, when every output has been planned.
  const Outcome r = framewarp(img + " -c " + c + " -o " + d + "/old.png --stats " + d +
                              "/s.json --mesh-out " + d + "/m.obj --max-pixels 3100");
  EXPECT_EQ(r.code, 2) << r.err;
  expect_contains(r.err, {"warped image", "--max-pixels"});
  EXPECT_EQ(listing(d), before);
  EXPECT_EQ(file_bytes(d + "/old.png"), "the previous output");
}

TEST(FramewarpOutputs, NoOutputMayReplaceAnInputOrAnotherOutput) {
  const std::string d = scratch();
  const std::string img = small_image(d), c = magnify(d);
  fs::create_symlink(img, d + "/link.png");
  fs::create_hard_link(img, d + "/hard.png");
  const std::string original = file_bytes(img);
  struct Case {
    std::string flags;
    std::initializer_list<std::string> message;
  };
  const Case cases[] = {
      {" -o " + img, {"-o", "the input image"}},
      {" -o " + d + "/./small.png", {"-o", "the input image"}},
      {" -o " + d + "/link.png", {"-o", "link.png", "the input image"}},
      {" -o " + d + "/hard.png", {"-o", "hard.png", "the input image"}},
      {" -o " + c, {"-o", "c.json", "-c"}},
      {" -o " + d + "/o.png --hatch " + d + "/o.png", {"--hatch", "also -o"}},
      {" -o " + d + "/o_warped.png --hatch " + d + "/o.png",
       {"deformed hatching of --hatch", "o_warped.png", "also -o"}},
      {" -o " + d + "/o.png --stats " + d + "/o.png", {"--stats", "also -o"}},
      {" -o " + d + "/o.png --mesh-out " + d + "/m.obj --stats " + d + "/m.mtl",
       {"--stats", "m.mtl", "also the .mtl of --mesh-out"}},
      {" -o " + d + "/o.png --hatch " + img, {"--hatch", "the input image"}},
  };
  const std::set<std::string> before = listing(d);
  for (const Case& k : cases) {
    SCOPED_TRACE(k.flags);
    const Outcome r = framewarp(img + " -c " + c + k.flags);
    EXPECT_EQ(r.code, 2) << r.err;
    expect_contains(r.err, k.message);
    EXPECT_EQ(listing(d), before);
    EXPECT_EQ(file_bytes(img), original);
  }
}

TEST(FramewarpOutputs, MapInRefusesTheFlagsItWouldIgnore) {
  const std::string d = scratch();
  const std::string img = small_image(d), c = magnify(d);
  ASSERT_EQ(framewarp(img + " -c " + c + " -o " + d + "/o.png --map-out " + d + "/w.exr").code, 0);
  const std::set<std::string> before = listing(d);
  const std::string ignored[] = {"-c " + c,
                                 "--mesh-out " + d + "/m.obj",
                                 "--stats " + d + "/s.json",
                                 "--hatch " + d + "/h.png",
                                 "--map-out " + d + "/w2.exr",
                                 std::string("--lambda 0.2"),
                                 std::string("--triangles 500"),
                                 std::string("--canvas source")};
  for (const std::string& flags : ignored) {
    SCOPED_TRACE(flags);
    const Outcome r = framewarp(img + " --map-in " + d + "/w.exr -o " + d + "/a.png " + flags);
    EXPECT_EQ(r.code, 1) << r.err;
    expect_contains(r.err, {flags.substr(0, flags.find(' ')), "--map-in"});
    EXPECT_EQ(listing(d), before);
  }
  // What it does take still works.
  const Outcome ok =
      framewarp(img + " --map-in " + d + "/w.exr -o " + d + "/a.png --interp nearest --threads 1");
  EXPECT_EQ(ok.code, 0) << ok.err;
  // A map that is not one names the flag and the file.
  const Outcome bad = framewarp(img + " --map-in " + img + " -o " + d + "/b.png");
  EXPECT_EQ(bad.code, 2);
  expect_contains(bad.err, {"--map-in", "small.png", "not a warp map"});
  EXPECT_FALSE(fs::exists(d + "/b.png"));
}

TEST(FramewarpOutputs, DamagedAndHostileImagesAreRefusedWithTheFileName) {
  const std::string d = scratch();
  const std::string c = write_text(d + "/c.json", R"({"version": 1, "constraints": []})");
  const std::string jpeg = file_bytes(kImages + "/rocket.jpg");
  const std::string cut = write_text(d + "/cut.jpg", jpeg.substr(0, jpeg.size() / 2));
  const std::string huge = write_text(d + "/huge.ppm", "P6\n99999999 99999999\n255\n");
  const std::string claim = write_text(d + "/claim.ppm", "P6\n40000 40000\n255\nxyz");
  const std::string wrap =
      write_text(d + "/wrap.ppm", "P6\n2147380029 1431724848\n65535\n" + std::string(11936, 'x'));
  const std::string maxval =
      write_text(d + "/maxval.ppm", "P6\n2 2\n65536\n" + std::string(24, 'x'));
  struct Case {
    std::string args;
    std::initializer_list<std::string> message;
  };
  const Case cases[] = {
      {cut, {"cut.jpg", "truncated"}},
      {huge, {"huge.ppm", "too large", "--max-pixels"}},
      {claim + " --max-pixels 2000000000", {"claim.ppm", "truncated", "holds 3"}},
      {wrap, {"wrap.ppm", "too large"}},
      {wrap + " --max-pixels 1099511627776", {"wrap.ppm", "too large"}},
      {maxval, {"maxval.ppm", "maxval 65536"}},
  };
  for (const Case& k : cases) {
    SCOPED_TRACE(k.args);
    const Outcome r = framewarp(k.args + " -c " + c + " -o " + d + "/out.png");
    EXPECT_EQ(r.code, 2) << r.err;
    expect_contains(r.err, k.message);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(d + "/out.png"));
  }
  // --max-pixels is a positive count.
  EXPECT_EQ(framewarp(huge + " -c " + c + " -o " + d + "/out.png --max-pixels 0").code, 1);
}

TEST(FramewarpOutputs, ThePhotoIsWarpedAsViewersShowItAndKeepsItsColourProfile) {
  const std::string d = scratch();
  const std::string c = write_text(d + "/c.json", R"({"version": 1, "constraints": []})");
  // A portrait JPEG stored 16 x 32 with EXIF orientation 6: the output is 32 x 16.
  Outcome r = framewarp(kTestData + "/orientation_6.jpg -c " + c + " -o " + d +
                        "/turned.png --canvas source");
  ASSERT_EQ(r.code, 0) << r.err;
  const ff::Image turned = ff::read_image(d + "/turned.png");
  EXPECT_EQ(turned.width, 32);
  EXPECT_EQ(turned.height, 16);
  // rocket.jpg carries an Adobe RGB (1998) profile: the warped PNG, the hatching and the
  // --map-in output carry it too.
  const std::string rocket = kImages + "/rocket.jpg";
  const std::vector<std::uint8_t> profile = ff::read_image(rocket).icc_profile;
  ASSERT_FALSE(profile.empty());
  r = framewarp(rocket + " -c " + c + " -o " + d + "/r.png --hatch " + d + "/h.png --map-out " + d +
                "/w.exr");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* name : {"/r.png", "/h.png", "/h_warped.png"})
    EXPECT_EQ(ff::read_image(d + name).icc_profile, profile) << name;
  r = framewarp(rocket + " --map-in " + d + "/w.exr -o " + d + "/again.tif");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(ff::read_image(d + "/again.tif").icc_profile, profile);
}
