// End-to-end tests of framequad --field-only: outputs, stats, exit codes and a
// clear one-line message for every kind of bad mesh; and the quads of the curvature field
// on every closed mesh of meshes/.

#include <gtest/gtest.h>

#include "framequad_runner.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "framefield/core/mesh_io.h"

namespace fs = std::filesystem;

using framefield::test::framequad;
using framefield::test::kMeshes;
using framefield::test::Outcome;
using framefield::test::read_json;
using framefield::test::unique_name;

namespace {

const std::string kBad = std::string(FRAMEFIELD_SOURCE_DIR) + "/tests/data/mesh";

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

namespace {

// Undirected edges of an OBJ's faces that are not used exactly twice (once each way), and
// faces that are not quads.
std::pair<int, int> open_edges_and_non_quads(const std::string& path) {
  std::ifstream in(path);
  std::map<std::pair<long, long>, int> directed;
  int non_quads = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("f ", 0) != 0) continue;
    std::istringstream words(line.substr(2));
    std::vector<long> ids;
    for (std::string w; words >> w;) ids.push_back(std::stol(w.substr(0, w.find('/'))));
    if (ids.size() != 4) ++non_quads;
    for (size_t k = 0; k < ids.size(); ++k) ++directed[{ids[k], ids[(k + 1) % ids.size()]}];
  }
  int open = 0;
  for (const auto& [e, n] : directed) {
    const auto back = directed.find({e.second, e.first});
    if (n != 1 || back == directed.end() || back->second != 1) ++open;
  }
  return {open, non_quads};
}

}  // namespace

// Issue 8: on every closed mesh of meshes/ (bumpy_cube, with its constraints, has its own
// tests) the curvature field gives a valid pure-quad mesh: every face a quad, every edge
// shared by two faces, no flipped UV triangle. (The larger closed scans of the shared data,
// horse and armadillo, are measured by bench/remesh/bench_remesh.sh.) decimated_knight has its
// own test below.
TEST(Framequad, CurvatureFieldOnEveryClosedMesh) {
  for (const char* mesh : {"bunny_npm.off", "hand.off", "3holes.off", "fertility.off",
                           "rocker_arm.off", "fandisk.off"}) {
    const std::string obj = unique_name("curv.obj"), stats = unique_name("curv.json");
    const Outcome r =
        framequad(kMeshes + "/" + mesh + " --curvature -q -o " + obj + " --stats " + stats);
    ASSERT_EQ(r.code, 0) << mesh << ": " << r.err;
    const nlohmann::json s = read_json(stats);
    EXPECT_EQ(s["singularities"]["index_sum"].get<double>(),
              s["euler_characteristic"].get<double>())
        << mesh;
    EXPECT_EQ(s["flipped_uv_triangles"].get<int>(), 0) << mesh;
    EXPECT_GT(s["quads"].get<int>(), 1000) << mesh;
    EXPECT_EQ(s["non_quads"].get<int>(), 0) << mesh;
    const auto [open, non_quads] = open_edges_and_non_quads(obj);
    EXPECT_EQ(open, 0) << mesh;
    EXPECT_EQ(non_quads, 0) << mesh;
  }
}

// Issue 8: "never a broken OBJ". The 1000-face knight's extraction has given quads that
// repeat a vertex (docs/parametrization.md, known limits): whatever the extraction does, the
// run either writes a mesh whose every face has distinct vertices and whose every edge is
// used at most once per direction, or ends with exit 3, one line saying why, and no file.
TEST(Framequad, AnExtractionThatIsNotAMeshIsExitThreeNeverABrokenObj) {
  const std::string obj = unique_name("knight.obj");
  fs::remove(obj);
  const Outcome r = framequad(kMeshes + "/decimated_knight.off --curvature -q -o " + obj);
  if (r.code == 0) {
    std::ifstream in(obj);
    std::string line;
    std::map<std::pair<long, long>, int> directed;
    while (std::getline(in, line)) {
      if (line.rfind("f ", 0) != 0) continue;
      std::istringstream s(line.substr(2));
      std::vector<long> f;
      std::string token;
      while (s >> token) f.push_back(std::stol(token));
      std::set<long> distinct(f.begin(), f.end());
      EXPECT_EQ(distinct.size(), f.size()) << line;
      for (size_t i = 0; i < f.size(); ++i) ++directed[{f[i], f[(i + 1) % f.size()]}];
    }
    for (const auto& [edge, count] : directed)
      EXPECT_EQ(count, 1) << "edge " << edge.first << "-" << edge.second;
  } else {
    EXPECT_EQ(r.code, 3) << r.err;
    EXPECT_NE(r.err.find("quad extraction"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(obj));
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

TEST(Framequad, WhatThePapersIterationFoldsIsRepairedUnlessFlipsAreAllowed) {
  // The knight's curvature field: the local/global iteration bends 5 edges past 90 degrees.
  const std::string knight = kMeshes + "/decimated_knight.off --curvature --field-only --stats ";
  const std::string repaired = unique_name("repaired.json"), allowed = unique_name("allowed.json");
  Outcome r = framequad(knight + repaired);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json a = read_json(repaired);
  ASSERT_TRUE(a["fold_repair"].is_object()) << a.dump();
  EXPECT_GT(a["fold_repair"]["folded_edges"].get<int>() +
                a["fold_repair"]["flipped_triangles"].get<int>(),
            0);
  EXPECT_FALSE(a["fold_repair"].contains("error"));
  EXPECT_EQ(a["folded_edges"].get<int>(), 0);
  EXPECT_EQ(a["flipped_triangles"].get<int>(), 0);
  r = framequad(knight + allowed + " --allow-flips");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json b = read_json(allowed);
  EXPECT_TRUE(b["fold_repair"].is_null());
  EXPECT_EQ(b["folded_edges"].get<int>(), a["fold_repair"]["folded_edges"].get<int>());
  EXPECT_EQ(framequad(knight + allowed + " --allow-flips --prevent-flips").code, 1);
}

TEST(Framequad, UsageErrors) {
  EXPECT_EQ(framequad("--help").code, 0);
  EXPECT_EQ(framequad("--version").code, 0);
  EXPECT_EQ(framequad(kMeshes + "/hand.off --field-only").code, 1);  // no source
  EXPECT_EQ(framequad(kMeshes + "/hand.off --curvature").code, 1);   // neither -o nor --field-only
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
                      std::make_pair("two_components.off", "--keep-largest-component"),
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

TEST(Framequad, ErrorsNameTheUsersFlagsNotInternalNames) {
  const Outcome r = framequad(kBad + "/two_components.off --curvature --field-only");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("2 connected components (triangles in each: 2, 1)"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("--keep-largest-component"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("ComponentMode"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("keep_largest"), std::string::npos) << r.err;
}

TEST(Framequad, AnEmptyConstraintFileIsReportedAgainstItself) {
  const std::string txt = unique_name("empty.txt"), json = unique_name("empty.json");
  std::ofstream(txt) << "# nothing here\n\n";
  std::ofstream(json) << R"({"version": 1, "faces": []})";
  for (const std::string& file : {txt, json}) {
    const Outcome r = framequad(kMeshes + "/hand.off -c " + file + " --field-only");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find(file + ": constrains no face"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("hand.off:"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

TEST(Framequad, SurfaceVectorsAlongTheNormalOrParallelAreRefusedByFace) {
  // Face 0 of the grid-like first faces of bumpy_cube: take its normal from the mesh.
  const framefield::TriMesh m = framefield::read_mesh(kMeshes + "/bumpy_cube.off");
  const framefield::Vec3 n = m.N.row(0), t = m.B1.row(0), b = m.B2.row(0);
  auto line = [](int f, const framefield::Vec3& u, const framefield::Vec3& v) {
    std::ostringstream o;
    o.precision(17);
    o << f << ' ' << u(0) << ' ' << u(1) << ' ' << u(2) << ' ' << v(0) << ' ' << v(1) << ' ' << v(2)
      << '\n';
    return o.str();
  };
  const std::string normal = unique_name("normal.txt"), parallel = unique_name("parallel.txt");
  std::ofstream(normal) << line(1, m.B1.row(1), m.B2.row(1)) << line(0, t, n);
  std::ofstream(parallel) << line(0, t, t + 1e-5 * b);
  Outcome r = framequad(kMeshes + "/bumpy_cube.off -c " + normal + " --field-only");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(normal + ":2: face 0: field 'v2' lies along the normal"), std::string::npos)
      << r.err;
  r = framequad(kMeshes + "/bumpy_cube.off -c " + parallel + " --field-only");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(parallel + ":1: face 0: fields 'v1' and 'v2' are parallel"),
            std::string::npos)
      << r.err;
}

TEST(Framequad, HostilePolygonFacesAndPathsGetTheRealMessage) {
  // A folder named like a face number too large for an int, holding meshes whose faces are
  // a self-intersecting 1000-gon and an inconsistent orientation.
  const fs::path dir = fs::path(unique_name("face 99999999999"));
  fs::create_directories(dir);
  {
    std::ofstream o(dir / "random.obj");
    unsigned x = 7;
    auto next = [&] { return (x = x * 1103515245u + 12345u) / 4294967296.0; };
    for (int i = 0; i < 1000; ++i) o << "v " << next() << ' ' << next() << " 0\n";
    o << "f";
    for (int i = 1; i <= 1000; ++i) o << ' ' << i;
    o << "\n";
  }
  fs::copy_file(kBad + "/inconsistent_orientation.off", dir / "orient.off",
                fs::copy_options::overwrite_existing);
  Outcome r = framequad("'" + (dir / "random.obj").string() + "' --curvature --field-only");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("random.obj:1001: face 0 is a self-intersecting 1000-gon"),
            std::string::npos)
      << r.err;
  r = framequad("'" + (dir / "orient.off").string() + "' --curvature --field-only");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("orient.off: face 0 (line 7) and face 1 (line 8) are inconsistently"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("stoi"), std::string::npos) << r.err;
}

TEST(Framequad, AnEightThousandCornerFaceIsTriangulated) {
  const std::string obj = unique_name("disc8000.obj");
  {
    // A wavy disc (not convex) plus a ring of triangles around it, so the mesh is curved
    // nowhere but still valid; --uv-jacobian is not needed, curvature finds nothing, so
    // the run stops with the source's message after the mesh was read.
    std::ofstream o(obj);
    const double pi = 3.14159265358979323846;
    for (int i = 0; i < 8000; ++i) {
      const double a = 2 * pi * i / 8000, r = 1.0 + 0.2 * std::sin(40 * a);
      o << "v " << r * std::cos(a) << ' ' << r * std::sin(a) << " 0\n";
    }
    o << "f";
    for (int i = 1; i <= 8000; ++i) o << ' ' << i;
    o << "\n";
  }
  const Outcome r = framequad(obj + " --curvature --field-only");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(obj + ": --curvature found no face curved and anisotropic enough"),
            std::string::npos)
      << r.err;
}
