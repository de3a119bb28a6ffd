// End-to-end tests of framequad --field-only: outputs, stats, exit codes and a
// clear one-line message for every kind of bad mesh.

#include <gtest/gtest.h>

#include "app_runner.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "framefield/core/mesh_io.h"

namespace fs = std::filesystem;

using framefield::test::Outcome;
using framefield::test::run_app;
using framefield::test::unique_name;

namespace {

const std::string kMeshes = std::string(FRAMEFIELD_SOURCE_DIR) + "/meshes";
const std::string kBad = std::string(FRAMEFIELD_SOURCE_DIR) + "/tests/data/mesh";

Outcome framequad(const std::string& args) {
  return run_app("framequad", args);
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

}  // namespace

TEST(Framequad, ReferenceConstraintsOnBumpyCube) {
  fs::remove(unique_name("stats.json"));
  const Outcome r = framequad(kMeshes + "/bumpy_cube.off -c " + kMeshes +
                              "/bumpy_cube_frame_constraints.txt --field-only --stats " +
                              unique_name("stats.json") +
                              " --field-out cube_field.txt --deformed-out cube_deformed.obj");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json s = read_json(unique_name("stats.json"));
  EXPECT_EQ(s["faces"].get<int>(), 39936);
  EXPECT_EQ(s["vertices"].get<int>(), 19970);
  EXPECT_EQ(s["constrained_faces"].get<int>(), 22224);
  EXPECT_LE(s["E_d"].get<double>(), 0.040);
  EXPECT_EQ(s["flipped_triangles"].get<int>(), 0);
  EXPECT_EQ(s["euler_characteristic"].get<int>(), 2);
  EXPECT_EQ(s["singularities"]["index_sum"].get<double>(), 2.0);
  for (const char* key : {"interpolate", "deform"}) EXPECT_GT(s["timings"][key].get<double>(), 0.0);
  // One line per face with six numbers; the deformed mesh keeps the connectivity.
  std::ifstream field("cube_field.txt");
  int lines = 0;
  for (std::string line; std::getline(field, line); ++lines) {
    std::istringstream in(line);
    double x;
    int n = 0;
    while (in >> x) ++n;
    ASSERT_EQ(n, 6) << "line " << lines;
  }
  EXPECT_EQ(lines, 39936);
  const framefield::MeshData deformed = framefield::read_mesh_data("cube_deformed.obj");
  const framefield::MeshData input = framefield::read_mesh_data(kMeshes + "/bumpy_cube.off");
  EXPECT_EQ(deformed.F, input.F);
}

TEST(Framequad, CurvatureFieldOnEveryClosedMesh) {
  for (const char* mesh : {"bunny_npm.off", "hand.off", "3holes.off", "fertility.off",
                           "rocker_arm.off", "decimated_knight.off"}) {
    const Outcome r = framequad(kMeshes + "/" + mesh + " --curvature --field-only --stats " +
                                unique_name("curv.json"));
    ASSERT_EQ(r.code, 0) << mesh << ": " << r.err;
    const nlohmann::json s = read_json(unique_name("curv.json"));
    EXPECT_EQ(s["singularities"]["index_sum"].get<double>(),
              s["euler_characteristic"].get<double>())
        << mesh;
  }
}

TEST(Framequad, HatchPictures) {
  fs::remove("knight.png");
  fs::remove("knight_deformed.png");
  const Outcome r = framequad(kMeshes +
                              "/decimated_knight.off --curvature --field-only --hatch "
                              "knight.png --size 200 --stats knight.json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_GT(fs::file_size("knight.png"), 1000u);
  EXPECT_GT(fs::file_size("knight_deformed.png"), 1000u);
  EXPECT_GT(read_json("knight.json")["timings"]["hatch"].get<double>(), 0.0);
}

TEST(Framequad, UsageErrors) {
  EXPECT_EQ(framequad("--help").code, 0);
  EXPECT_EQ(framequad("--version").code, 0);
  EXPECT_EQ(framequad(kMeshes + "/hand.off --field-only").code, 1);  // no source
  EXPECT_EQ(framequad(kMeshes + "/hand.off --curvature").code, 1);   // no --field-only
  EXPECT_EQ(framequad(kMeshes + "/hand.off --curvature --uv-jacobian --field-only").code, 1);
  EXPECT_EQ(framequad(kMeshes + "/hand.off --curvature --field-only --lambda -1").code, 1);
  EXPECT_EQ(framequad(kMeshes + "/hand.off --curvature --field-only --lambda nan").code, 1);
  EXPECT_EQ(framequad(kMeshes + "/hand.off --curvature --field-only --yaw nan").code, 1);
  EXPECT_EQ(framequad(kMeshes + "/hand.off --curvature --field-only --anisotropy 2").code, 1);
}

/// Each bad mesh: exit code 2 and one line naming the file and the offender.
class BadMesh : public ::testing::TestWithParam<std::pair<const char*, const char*>> {};

TEST_P(BadMesh, IsRefusedWithAClearMessage) {
  const std::string file = GetParam().first;
  const Outcome r = framequad(kBad + "/" + file + " --curvature --field-only");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(GetParam().second), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

INSTANTIATE_TEST_SUITE_P(
    Files, BadMesh,
    ::testing::Values(std::make_pair("nonmanifold_edge.off", "non-manifold edge"),
                      std::make_pair("nonmanifold_vertex.off", "non-manifold vertex"),
                      std::make_pair("zero_area.off", "face"),
                      std::make_pair("repeated_vertex.off", "face"),
                      std::make_pair("nan_coordinate.off", "vertex"),
                      std::make_pair("two_components.off", "components"),
                      std::make_pair("truncated.off", "truncated"),
                      std::make_pair("index_out_of_range.ply", "out of range"),
                      std::make_pair("inconsistent_orientation.off", "orient"),
                      std::make_pair("no_such_mesh.off", "no_such_mesh.off")),
    [](const auto& info) { return fs::path(info.param.first).stem().string(); });

TEST(Framequad, BadConstraintFile) {
  std::ofstream("bad_constraints.txt") << "0 1 0 0 0 1 0\n99999999 1 0 0 0 1 0\n";
  const Outcome r = framequad(kMeshes + "/hand.off -c bad_constraints.txt --field-only");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("bad_constraints.txt"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("2"), std::string::npos) << r.err;  // the line
}
