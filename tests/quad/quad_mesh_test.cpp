#include "framefield/quad/quad_mesh.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "framefield/core/error.h"
#include "framefield/core/mesh_io.h"
#include "framefield/quad/extract_quads.h"
#include "quad_test_util.h"

using namespace framefield;
using namespace framefield::test;

namespace {

// Two unit quads side by side: 0-1-4-3 and 1-2-5-4.
QuadMesh two_quads() {
  QuadMesh q;
  q.V.resize(6, 3);
  q.V << 0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 1, 0, 1, 1, 0, 2, 1, 0;
  q.quads = {{0, 1, 4, 3}, {1, 2, 5, 4}};
  q.location.assign(6, SurfacePoint{});
  return q;
}

}  // namespace

TEST(QuadMesh, CheckAcceptsAValidMeshAndNamesProblems) {
  QuadMesh q = two_quads();
  QuadMeshCheck c = check_quad_mesh(q);
  EXPECT_TRUE(c.valid()) << c.first_problem;
  EXPECT_EQ(c.interior_edges, 1);
  EXPECT_EQ(c.boundary_edges, 6);

  QuadMesh flipped = q;  // the second quad reversed: edge 1-4 used twice in one direction
  flipped.quads[1] = {4, 5, 2, 1};
  c = check_quad_mesh(flipped);
  EXPECT_FALSE(c.valid());
  EXPECT_EQ(c.non_manifold_edges, 1);
  EXPECT_NE(c.first_problem.find("1-4"), std::string::npos) << c.first_problem;

  QuadMesh poly = q;
  poly.polygons.push_back({2, 5, 1});
  EXPECT_EQ(check_quad_mesh(poly).non_quads, 1);
  EXPECT_FALSE(check_quad_mesh(poly).valid());

  QuadMesh repeated = q;
  repeated.quads[1] = {1, 2, 2, 4};
  EXPECT_EQ(check_quad_mesh(repeated).degenerate_faces, 1);

  QuadMesh unused = q;
  unused.V.conservativeResize(7, 3);
  unused.V.row(6).setZero();
  EXPECT_EQ(check_quad_mesh(unused).unreferenced_vertices, 1);
  EXPECT_FALSE(check_quad_mesh(unused).valid());
}

TEST(QuadMesh, IrregularVerticesOfTheTorusGridAreNone) {
  // A 4 x 4 grid on a torus: every vertex has valence 4.
  QuadMesh q;
  const int n = 4;
  q.V = MatXd::Zero(n * n, 3);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      q.quads.push_back(
          {j * n + i, j * n + (i + 1) % n, ((j + 1) % n) * n + (i + 1) % n, ((j + 1) % n) * n + i});
  EXPECT_EQ(count_irregular_vertices(q), 0);
  EXPECT_TRUE(check_quad_mesh(q).valid());
  const MappedMesh c = cube(1, 2);
  EXPECT_EQ(count_irregular_vertices(extract_quads(c.mesh, c.corner_uv).mesh), 8);
}

TEST(QuadMesh, ObjRoundTripAndErrors) {
  const MappedMesh m = cylinder(10, 2, 1.0, 6, 2);
  QuadMesh q = extract_quads(m.mesh, m.corner_uv).mesh;
  q.polygons.push_back({0, 1, 2, 3, 4});  // a polygon is written too
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "quad_mesh_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "q.obj").string();
  write_quad_obj(path, q);
  std::ifstream in(path);
  std::string line;
  int v = 0, quads = 0, pentagons = 0;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string tag;
    s >> tag;
    int idx, n = 0;
    if (tag == "v") ++v;
    if (tag == "f")
      while (s >> idx) ++n;
    quads += n == 4;
    pentagons += n == 5;
  }
  EXPECT_EQ(v, q.num_vertices());
  EXPECT_EQ(quads, int(q.quads.size()));
  EXPECT_EQ(pentagons, 1);
  const MeshData data = read_mesh_data(path);
  EXPECT_LT((data.V - q.V).cwiseAbs().maxCoeff(), 1e-15);  // 17 digits round-trip
  EXPECT_EQ(data.num_file_faces, int(q.quads.size()) + 1);
  std::filesystem::remove_all(dir);

  EXPECT_THROW(write_quad_obj((dir / "missing" / "q.obj").string(), q), IoError);
  QuadMesh bad = q;
  bad.quads[0][2] = 1000;
  EXPECT_THROW(write_quad_obj(path, bad), InvalidInput);
  bad = q;
  bad.V(0, 0) = std::nan("");
  EXPECT_THROW(write_quad_obj(path, bad), InvalidInput);
}

TEST(QuadMesh, MapToMeshChecksItsArguments) {
  const MappedMesh m = mapped_grid(2, 2, 2, 2, Mat2::Identity());
  const QuadMesh q = extract_quads(m.mesh, m.corner_uv).mesh;
  EXPECT_LT((map_to_mesh(q, m.mesh.V, m.mesh.F) - q.V).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_THROW(map_to_mesh(q, m.mesh.V, m.mesh.F.topRows(1)), InvalidInput);
  EXPECT_THROW(map_to_mesh(q, m.mesh.V.topRows(2), m.mesh.F), InvalidInput);
  EXPECT_THROW(map_to_mesh(q, MatXd::Zero(9, 4), m.mesh.F), InvalidInput);
}
