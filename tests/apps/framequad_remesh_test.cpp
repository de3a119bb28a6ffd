// End-to-end tests of framequad's quad remeshing: the quad OBJ, --stats with the metrics
// of issue 8 §6, --render, --uniform, the usage rules of the new flags, bad input, and a
// parametrisation failure (exit 3, the flipped faces named, no output written).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "framequad_runner.h"
#include "framefield/core/mesh_io.h"

namespace fs = std::filesystem;

using namespace framefield::test;

namespace {

const std::string kCube = kMeshes + "/bumpy_cube.off -c " + kMeshes +
                          "/bumpy_cube_frame_constraints.txt";

// Face lines of an OBJ and their corner counts.
struct ObjFaces {
  int vertices = 0, quads = 0, others = 0;
};
ObjFaces read_obj_faces(const std::string& path) {
  std::ifstream in(path);
  ObjFaces r;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("v ", 0) == 0) ++r.vertices;
    if (line.rfind("f ", 0) != 0) continue;
    int corners = 0;
    bool in_word = false;
    for (char ch : line.substr(1)) {
      if (ch != ' ' && !in_word) ++corners;
      in_word = ch != ' ';
    }
    (corners == 4 ? r.quads : r.others)++;
  }
  return r;
}

TEST(FramequadRemesh, BumpyCubeWritesPureQuadsStatsAndAPicture) {
  const std::string obj = unique_name("quads.obj"), stats = unique_name("stats.json"),
                    png = unique_name("quads.png");
  const Outcome r =
      framequad(kCube + " -o " + obj + " --stats " + stats + " --render " + png + " --size 256");
  ASSERT_EQ(r.code, 0) << r.err;
  const ObjFaces faces = read_obj_faces(obj);
  EXPECT_GT(faces.quads, 1500);
  EXPECT_EQ(faces.others, 0);
  const nlohmann::json j = read_json(stats);
  EXPECT_EQ(j["quads"].get<int>(), faces.quads);
  EXPECT_EQ(j["quad_vertices"].get<int>(), faces.vertices);
  EXPECT_EQ(j["non_quads"].get<int>(), 0);
  EXPECT_EQ(j["flipped_uv_triangles"].get<int>(), 0);
  EXPECT_GT(j["irregular_vertices"].get<int>(), 0);
  EXPECT_LE(j["irregular_vertices"].get<int>(), j["param"]["singular_vertices"].get<int>());
  EXPECT_LT(j["frame_fit_error"].get<double>(), 0.35);
  EXPECT_LT(j["edge_alignment_deg"].get<double>(), 6.0);
  EXPECT_LT(j["hausdorff_percent"]["max"].get<double>(), 2.0);
  EXPECT_GE(j["hausdorff_percent"]["max"].get<double>(), j["hausdorff_percent"]["mean"].get<double>());
  EXPECT_GT(j["min_angle_deg"].get<double>(), 10.0);
  for (const char* key : {"interpolate", "deform", "parametrize", "extract", "cpu", "total"})
    EXPECT_GT(j["timings"][key].get<double>(), 0.0) << key;
  EXPECT_FALSE(j["uniform"].get<bool>());
  EXPECT_GT(fs::file_size(png), 1000u);
  for (const auto& e : fs::directory_iterator("."))  // no staging folder left behind
    EXPECT_NE(e.path().filename().string().rfind(".framequad-", 0), 0u) << e.path();
  RecordProperty("quads", faces.quads);
  RecordProperty("frame_fit_error", std::to_string(j["frame_fit_error"].get<double>()));
  RecordProperty("edge_alignment_deg", std::to_string(j["edge_alignment_deg"].get<double>()));
}

TEST(FramequadRemesh, UniformSkipsTheDeformation) {
  const std::string obj = unique_name("uniform.obj"), stats = unique_name("stats.json");
  const Outcome r = framequad(kCube + " --uniform --quads 1500 -o " + obj + " --stats " + stats);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = read_json(stats);
  EXPECT_TRUE(j["uniform"].get<bool>());
  EXPECT_EQ(j["iterations"].get<int>(), 0);
  EXPECT_EQ(j["timings"]["deform"].get<double>(), 0.0);
  EXPECT_EQ(j["non_quads"].get<int>(), 0);
  EXPECT_GT(j["quads"].get<int>(), 1000);
  EXPECT_LT(j["quads"].get<int>(), 2200);
  // One global size: the fit to a field whose sizes vary 3x is worse than the remesh's.
  EXPECT_GT(j["frame_fit_error"].get<double>(), 0.35);
  EXPECT_EQ(read_obj_faces(obj).others, 0);
}

TEST(FramequadRemesh, AFailedParametrisationIsExitThreeWithoutOutput) {
  const std::string obj = unique_name("quads.obj"), stats = unique_name("stats.json");
  fs::remove(obj);
  const Outcome r = framequad(kCube + " -o " + obj + " --stats " + stats +
                              " --stiffening-rounds 0 --singular-fan-weight 1 --no-untangle");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("flipped"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("faces "), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(obj));
  EXPECT_FALSE(fs::exists(stats));
}

TEST(FramequadRemesh, UsageRules) {
  const std::string hand = kMeshes + "/hand.off --curvature";
  EXPECT_EQ(framequad(hand).code, 1);  // neither -o nor --field-only
  EXPECT_EQ(framequad(hand + " --field-only -o x.obj").code, 1);
  EXPECT_EQ(framequad(hand + " --field-only --uniform").code, 1);
  EXPECT_EQ(framequad(hand + " --field-only --render x.png").code, 1);
  EXPECT_EQ(framequad(hand + " -o x.obj --quads 100 --edge-length 0.1").code, 1);
  EXPECT_EQ(framequad(hand + " -o x.obj --quads 0.5").code, 1);
  // 0 is the options' "not given"; typed by a user it is refused, not read as the default.
  EXPECT_EQ(framequad(hand + " -o x.obj --quads 0").code, 1);
  EXPECT_EQ(framequad(hand + " -o x.obj --edge-length 0").code, 1);
  EXPECT_EQ(framequad(hand + " --field-only --edge-length 0").code, 1);
  EXPECT_NE(framequad(hand + " -o x.obj --quads 0").err.find("--quads"), std::string::npos);
  EXPECT_EQ(framequad(hand + " -o x.obj --quads nan").code, 1);
  EXPECT_EQ(framequad(hand + " -o x.obj --edge-length -1").code, 1);
  EXPECT_EQ(framequad(hand + " -o x.obj --uniform --deformed-out d.obj").code, 1);
  EXPECT_EQ(framequad(hand + " -o x.obj --stiffening-rounds 1000").code, 1);
  EXPECT_FALSE(fs::exists("x.obj"));
}

TEST(FramequadRemesh, BadInputAndOutputsAreRefusedBeforeAnyWork) {
  const std::string obj = unique_name("quads.obj");
  Outcome r = framequad(kMeshes + "/no_such.off --curvature -o " + obj);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no_such.off"), std::string::npos) << r.err;
  r = framequad(kCube + " -o no_such_folder/quads.obj");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("-o"), std::string::npos) << r.err;
  r = framequad(kCube + " -o " + obj + " --render " + unique_name("picture.xyz"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--render"), std::string::npos) << r.err;
  r = framequad(kCube + " -o " + kMeshes + "/bumpy_cube.off");  // would replace the input
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("input"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(obj));
  const std::string bad = framefield::test::write_text_file(unique_name("bad.txt"), "0 1 0 0\n");
  r = framequad(kMeshes + "/bumpy_cube.off -c " + bad + " -o " + obj);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(bad), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(obj));
}

}  // namespace
