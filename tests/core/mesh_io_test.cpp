#include "framefield/core/mesh_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <iterator>
#include <string>

#include "framefield/core/error.h"
#include "framefield/core/polygon_triangulation.h"

using namespace framefield;

namespace {

std::string data(const std::string& name) {
  return std::string(FRAMEFIELD_SOURCE_DIR) + "/tests/data/mesh/" + name;
}

// Runs `fn`, expects an exception of type E whose message contains every one of `parts`.
template <class E>
void expect_error(const std::function<void()>& fn, std::initializer_list<std::string> parts) {
  try {
    fn();
    ADD_FAILURE() << "no exception; expected one mentioning " << *parts.begin();
  } catch (const E& e) {
    const std::string msg = e.what();
    for (const std::string& p : parts)
      EXPECT_NE(msg.find(p), std::string::npos) << "message: " << msg << "\nmissing: " << p;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
  }
}

void expect_read_error_io(const std::string& file, std::initializer_list<std::string> parts,
                          const MeshReadOptions& opt = {}) {
  expect_error<IoError>([&] { read_mesh(data(file), opt); }, parts);
}

void expect_read_error_invalid(const std::string& file, std::initializer_list<std::string> parts,
                               const MeshReadOptions& opt = {}) {
  expect_error<InvalidInput>([&] { read_mesh(data(file), opt); }, parts);
}

// The unit cube every `cube*` file holds.
MatXd cube_vertices() {
  MatXd V(8, 3);
  V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1;
  return V;
}

MatXi cube_triangles() {
  const int quads[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                           {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  MatXi F(12, 3);
  for (int q = 0; q < 6; ++q) {
    F.row(2 * q) << quads[q][0], quads[q][1], quads[q][2];
    F.row(2 * q + 1) << quads[q][0], quads[q][2], quads[q][3];
  }
  return F;
}

}  // namespace

TEST(MeshIo, ReadsTheBundledSampleMeshes) {
  const TriMesh m = read_mesh(std::string(FRAMEFIELD_SOURCE_DIR) + "/meshes/bunny_npm.off");
  EXPECT_EQ(m.num_vertices(), 1839);
  EXPECT_EQ(m.num_faces(), 3674);
  EXPECT_EQ(euler_characteristic(m), 2);
}

TEST(MeshIo, ObjRoundTripWithTextureCoordinates) {
  MatXd V(3, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  MatXi F(1, 3);
  F << 0, 1, 2;
  MatXd TC(3, 2);
  TC << 0, 0, 1, 0, 0, 1;
  const std::string path = "roundtrip.obj";
  write_obj(path, V, F, TC, "roundtrip.mtl", "image");
  const MeshData d = read_mesh_data(path);
  EXPECT_EQ(d.V.rows(), 3);
  EXPECT_EQ(d.F.rows(), 1);
  EXPECT_NEAR((d.V - V).norm(), 0.0, 1e-12);
  EXPECT_NEAR((d.TC - TC).norm(), 0.0, 1e-12);
  EXPECT_EQ(d.FTC.rows(), 1);
}

TEST(MeshIo, MalformedFilesNameTheFileAndItem) {
  {
    std::ofstream o("bad.off");
    o << "OFF\n3 1 0\n0 0 0\n1 0 zz\n0 1 0\n3 0 1 2\n";
  }
  expect_error<IoError>([] { read_mesh_data("bad.off"); }, {"bad.off:4:", "vertex 1", "'zz'"});
  expect_error<IoError>([] { read_mesh_data("does_not_exist.off"); },
                        {"does_not_exist.off", "cannot open"});
  {
    std::ofstream o("bad.obj");
    o << "v 0 0 0\nv 1 0 0\nf 1 2\n";
  }
  expect_error<IoError>([] { read_mesh_data("bad.obj"); }, {"bad.obj:3:", "face 0", "2 vertices"});
  expect_error<IoError>([] { read_mesh_data("mesh.stl"); }, {"mesh.stl", "unsupported"});
}

// Every format variant of the cube gives exactly the same vertices and triangles.
TEST(MeshIo, EveryFormatVariantReadsTheSameCube) {
  const MatXd V = cube_vertices();
  const MatXi F = cube_triangles();
  const char* files[] = {
      "cube.off",           "cube_colour.off",         "cube_binary.off", "cube_quads.off",
      "cube.obj",           "cube_quads.obj",          "cube_ascii.ply",  "cube_binary_le.ply",
      "cube_binary_be.ply", "cube_quads_binary_le.ply"};
  for (const char* f : files) {
    SCOPED_TRACE(f);
    MeshReport rep;
    const TriMesh m = read_mesh(data(f), {}, &rep);
    ASSERT_EQ(m.V.rows(), 8);
    ASSERT_EQ(m.F.rows(), 12);
    EXPECT_EQ(m.V, V);
    EXPECT_EQ(m.F, F);
    EXPECT_EQ(euler_characteristic(m), 2);
    EXPECT_EQ(count_boundary_loops(m), 0);
    EXPECT_EQ(rep.num_unused_vertices_removed, 0);
    EXPECT_EQ(rep.num_components, 1);
    EXPECT_EQ(rep.num_file_vertices, 8);
    const bool quads = std::string(f).find("quads") != std::string::npos;
    EXPECT_EQ(rep.num_file_faces, quads ? 6 : 12);
    EXPECT_EQ(rep.num_polygons_split, quads ? 6 : 0);
    EXPECT_EQ(rep.face_source.size(), 12);
    EXPECT_EQ(rep.face_source(11), quads ? 5 : 11);
  }
}

TEST(MeshIo, FormatNamesAreReported) {
  MeshReport rep;
  read_mesh(data("cube_binary_be.ply"), {}, &rep);
  EXPECT_EQ(rep.format, "PLY binary_big_endian");
  read_mesh(data("cube_binary_le.ply"), {}, &rep);
  EXPECT_EQ(rep.format, "PLY binary_little_endian");
  read_mesh(data("cube_ascii.ply"), {}, &rep);
  EXPECT_EQ(rep.format, "PLY ascii");
  read_mesh(data("cube_binary.off"), {}, &rep);
  EXPECT_EQ(rep.format, "OFF binary");
  read_mesh(data("cube.obj"), {}, &rep);
  EXPECT_EQ(rep.format, "OBJ");
}

TEST(MeshIo, TextureCoordinatesOfObjPlyAndStOff) {
  MatXd expected(8, 2);
  const MatXd V = cube_vertices();
  for (int i = 0; i < 8; ++i) expected.row(i) << 0.5 * V(i, 0), 0.25 * V(i, 1);
  for (const char* f : {"cube.obj", "cube_ascii.ply", "cube_binary_le.ply", "cube_binary_be.ply"}) {
    SCOPED_TRACE(f);
    const MeshData d = read_mesh_data(data(f));
    ASSERT_EQ(d.TC.rows(), 8);
    EXPECT_NEAR((d.TC - expected).norm(), 0.0, 1e-7);
    // Corner texture ids equal the vertex ids in these files.
    ASSERT_EQ(d.FTC.rows(), 12);
    EXPECT_EQ(d.FTC, d.F);
  }
  EXPECT_EQ(read_mesh_data(data("cube.off")).TC.rows(), 0);
  const MeshData st = read_mesh_data(data("triangle_st.off"));
  ASSERT_EQ(st.TC.rows(), 3);
  EXPECT_DOUBLE_EQ(st.TC(0, 0), 0.25);
  EXPECT_DOUBLE_EQ(st.TC(0, 1), 0.5);
  EXPECT_DOUBLE_EQ(st.TC(2, 1), 1.0);
}

TEST(MeshIo, QuadsAreTriangulatedOrRefused) {
  MeshReadOptions refuse;
  refuse.polygons = PolygonMode::refuse;
  expect_read_error_io("cube_quads.off", {"cube_quads.off:11:", "face 0", "4 vertices"}, refuse);
  expect_read_error_io("cube_quads.obj", {"cube_quads.obj:10:", "face 0", "4 vertices"}, refuse);
  expect_read_error_io("cube_quads_binary_le.ply",
                       {"cube_quads_binary_le.ply", "face 0", "4 vertices"}, refuse);
  // Triangles pass with PolygonMode::refuse.
  EXPECT_EQ(read_mesh(data("cube.off"), refuse).num_faces(), 12);
}

TEST(MeshIo, ConcavePolygonIsEarClippedInItsPlane) {
  MeshReport rep;
  const TriMesh m = read_mesh(data("concave_hexagon.obj"), {}, &rep);
  ASSERT_EQ(m.num_faces(), 4);
  EXPECT_EQ(rep.num_polygons_split, 1);
  // The L shape covers 3 unit squares in (x, y); the plane z = x + 2y scales areas by sqrt(6).
  EXPECT_NEAR(m.total_area(), 3.0 * std::sqrt(6.0), 1e-12);
  const Vec3 n = Vec3(-1, -2, 1).normalized();
  for (int f = 0; f < m.num_faces(); ++f) EXPECT_NEAR(m.N.row(f).dot(n), 1.0, 1e-12) << f;
  EXPECT_EQ(count_boundary_loops(m), 1);
  EXPECT_EQ(euler_characteristic(m), 1);
}

// One OBJ face through the given corners (x, y, z = 0), one `v` line each.
void write_polygon_obj(const std::string& path, const std::vector<Vec2>& corners) {
  std::ofstream o(path);
  o << "# one polygon\n";
  for (const Vec2& c : corners) o << "v " << c(0) << ' ' << c(1) << " 0\n";
  o << "f";
  for (size_t i = 0; i < corners.size(); ++i) o << ' ' << i + 1;
  o << "\n";
}

TEST(MeshIo, LargePolygonFacesAreTriangulatedOrRefusedByName) {
  const double pi = 3.14159265358979323846;
  // 8000 corners, star-shaped with varying radius: not convex, so ear-clipped.
  std::vector<Vec2> star;
  for (int i = 0; i < 8000; ++i) {
    const double a = 2 * pi * i / 8000, r = 1.0 + 0.3 * std::sin(37 * a) * std::cos(5 * a);
    star.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  write_polygon_obj("star8000.obj", star);
  MeshReport rep;
  const TriMesh m = read_mesh("star8000.obj", {}, &rep);
  EXPECT_EQ(m.num_faces(), 7998);
  EXPECT_EQ(rep.num_polygons_split, 1);
  EXPECT_EQ(count_boundary_loops(m), 1);
  // 1000 corners in random order cross themselves: said so, not "zero area".
  std::vector<Vec2> random;
  unsigned x = 12345;
  auto next = [&] { return (x = x * 1103515245u + 12345u) / 4294967296.0; };
  for (int i = 0; i < 1000; ++i) random.emplace_back(next(), next());
  write_polygon_obj("random1000.obj", random);
  expect_error<IoError>([] { read_mesh("random1000.obj"); },
                        {"random1000.obj:1002:", "face 0", "self-intersecting 1000-gon",
                         "crosses the edge from corner"});
  // Past the corner limit.
  std::vector<Vec2> huge;
  for (int i = 0; i <= kMaxPolygonCorners; ++i)
    huge.emplace_back(std::cos(2 * pi * i / (kMaxPolygonCorners + 1)),
                      std::sin(2 * pi * i / (kMaxPolygonCorners + 1)));
  write_polygon_obj("huge_polygon.obj", huge);
  expect_error<IoError>([] { read_mesh("huge_polygon.obj"); },
                        {"huge_polygon.obj:", "face 0", "100001 corners", "more than 100000"});
}

TEST(MeshIo, PolygonCrowdedAtOnePointIsRefusedAsTooIntricate) {
  const double pi = 3.14159265358979323846;
  std::vector<Vec2> sun;
  for (int i = 0; i < 10000; ++i) {
    const double a = 2 * pi * i / 10000;
    sun.emplace_back(1e-3 * std::cos(a), 1e-3 * std::sin(a));
    sun.emplace_back(std::cos(a + pi / 10000), std::sin(a + pi / 10000));
  }
  write_polygon_obj("sun.obj", sun);
  expect_error<IoError>([] { read_mesh("sun.obj"); },
                        {"sun.obj:20002:", "face 0", "20000-gon", "too intricate"});
}

TEST(MeshIo, MessagesNeverParseNumbersOutOfThePath) {
  // A folder whose name looks like a face number (too large for an int): the message
  // names the file and the real offender, and nothing is parsed from the path.
  namespace fs = std::filesystem;
  const fs::path dir = fs::path("face 99999999999 and 3");
  fs::create_directories(dir);
  fs::copy_file(data("inconsistent_orientation.off"), dir / "mesh.off",
                fs::copy_options::overwrite_existing);
  fs::copy_file(data("nonmanifold_edge.off"), dir / "edge.off",
                fs::copy_options::overwrite_existing);
  expect_error<InvalidInput>(
      [&] { read_mesh((dir / "mesh.off").string()); },
      {"face 99999999999 and 3/mesh.off: face 0 (line 7) and face 1 (line 8)",
       "inconsistently oriented"});
  expect_error<InvalidInput>([&] { read_mesh((dir / "edge.off").string()); },
                             {"face 99999999999 and 3/edge.off: non-manifold edge (0, 1)"});
  // A split polygon is named as a triangle of its file face.
  {
    std::ofstream o(dir / "quads.obj");
    o << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\n"
         "f 1 2 3 4\nf 2 3 6 5\n";  // the second quad runs against the first
  }
  expect_error<InvalidInput>([&] { read_mesh((dir / "quads.obj").string()); },
                             {"quads.obj: triangle", "(file face 0 (line 7))",
                              "(file face 1 (line 8))", "inconsistently oriented"});
}

TEST(MeshIo, DegeneratePolygonIsRefused) {
  expect_read_error_io("degenerate_polygon.off", {"degenerate_polygon.off:7:", "face 0", "4-gon"});
}

TEST(MeshIo, NonManifoldEdgeNamesTheEdgeAndFace) {
  expect_read_error_invalid("nonmanifold_edge.off",
                            {"nonmanifold_edge.off", "non-manifold edge (0, 1)", "3 faces"});
}

TEST(MeshIo, NonManifoldVertexNamesTheVertex) {
  expect_read_error_invalid("nonmanifold_vertex.off",
                            {"nonmanifold_vertex.off", "non-manifold vertex 0"});
}

TEST(MeshIo, InconsistentOrientationNamesTheFaces) {
  expect_read_error_invalid(
      "inconsistent_orientation.off",
      {"inconsistent_orientation.off", "face 0 (line 7) and face 1 (line 8)", "(1, 2)"});
}

TEST(MeshIo, ZeroAreaFaceNamesTheFaceAndLine) {
  expect_read_error_invalid("zero_area.off", {"zero_area.off", "face 1 (line 9)", "zero area"});
}

TEST(MeshIo, FaceRepeatingAVertexIsRefused) {
  expect_read_error_invalid("repeated_vertex.off",
                            {"repeated_vertex.off", "face 1 (line 8)", "repeats vertex 3"});
}

TEST(MeshIo, UnusedVerticesAreRemovedAndCounted) {
  MeshReport rep;
  const TriMesh m = read_mesh(data("unused_vertex.off"), {}, &rep);
  EXPECT_EQ(rep.num_file_vertices, 6);
  EXPECT_EQ(rep.num_unused_vertices_removed, 2);
  ASSERT_EQ(m.num_vertices(), 4);
  ASSERT_EQ(rep.vertex_source.size(), 4);
  EXPECT_EQ(rep.vertex_source, (VecXi(4) << 0, 1, 3, 4).finished());
  for (int v = 0; v < 4; ++v) EXPECT_LT(m.V.row(v).norm(), 2.0);  // 9 9 9 and 7 7 7 are gone
  EXPECT_EQ(m.F, (MatXi(2, 3) << 0, 1, 2, 1, 3, 2).finished());
  // Refused with a message naming the first unused vertex when the repair is off.
  MeshReadOptions strict;
  strict.remove_unused_vertices = false;
  expect_read_error_invalid("unused_vertex.off",
                            {"unused_vertex.off", "vertex 2 (line 6)", "not used", "2 unused"},
                            strict);
}

TEST(MeshIo, SeveralComponentsAreRefusedOrTheLargestKept) {
  expect_read_error_invalid("two_components.off", {"two_components.off", "2 connected components",
                                                   "2, 1", "face 2 (line 12)", "keep_largest"});
  MeshReadOptions largest;
  largest.components = ComponentMode::keep_largest;
  MeshReport rep;
  const TriMesh m = read_mesh(data("two_components.off"), largest, &rep);
  EXPECT_EQ(m.num_faces(), 2);
  EXPECT_EQ(m.num_vertices(), 4);
  EXPECT_EQ(rep.num_components, 2);
  EXPECT_EQ(rep.component_sizes, (std::vector<int>{2, 1}));
  EXPECT_EQ(rep.num_components_dropped, 1);
  EXPECT_EQ(rep.num_faces_dropped, 1);
  EXPECT_EQ(rep.num_vertices_dropped, 3);
  EXPECT_EQ(rep.num_unused_vertices_removed, 0);
  EXPECT_EQ(rep.face_source, (VecXi(2) << 0, 1).finished());
  MeshReadOptions all;
  all.components = ComponentMode::keep_all;
  const TriMesh both = read_mesh(data("two_components.off"), all);
  EXPECT_EQ(both.num_faces(), 3);
  EXPECT_EQ(count_components(both), 2);
}

TEST(MeshIo, NanCoordinateNamesTheVertexAndLine) {
  expect_read_error_invalid("nan_coordinate.off",
                            {"nan_coordinate.off", "vertex 2 (line 5)", "non-finite", "z"});
  expect_read_error_invalid("nan_coordinate.obj",
                            {"nan_coordinate.obj", "vertex 3 (line 4)", "non-finite", "z"});
  // read_mesh_data keeps the raw value for inspection.
  EXPECT_TRUE(std::isnan(read_mesh_data(data("nan_coordinate.off")).V(2, 2)));
}

TEST(MeshIo, TruncatedFilesAreRefused) {
  expect_read_error_io("truncated.off", {"truncated.off", "truncated", "2 of 4 faces"});
  expect_read_error_io("truncated_vertex.off", {"truncated_vertex.off:5:", "vertex 2", "needs 3"});
  expect_read_error_io("truncated_ascii.ply", {"truncated_ascii.ply:13:", "element 'face' 0",
                                               "'vertex_indices'", "truncated"});
  expect_read_error_io("truncated_binary.ply", {"truncated_binary.ply", "element 'face' 11",
                                                "'vertex_indices'", "truncated"});
}

TEST(MeshIo, CountsBeyondTheDataAreRefusedWithoutAllocating) {
  expect_read_error_io("huge_count_binary.ply",
                       {"huge_count_binary.ply", "element 'vertex'", "100000000", "exceeds"});
  {
    std::ofstream o("huge_count.off");
    o << "OFF\n200000000 1 0\n0 0 0\n";
  }
  expect_error<IoError>([] { read_mesh("huge_count.off"); },
                        {"huge_count.off", "truncated", "1 of 200000000 vertices"});
  {
    std::ofstream o("huge_list.ply", std::ios::binary);
    o << "ply\nformat binary_little_endian 1.0\nelement vertex 0\nproperty float x\n"
         "property float y\nproperty float z\nelement face 1\n"
         "property list int int vertex_indices\nend_header\n";
    const unsigned char n[4] = {0xff, 0xff, 0xff, 0x7f};
    o.write(reinterpret_cast<const char*>(n), 4);
  }
  expect_error<IoError>([] { read_mesh("huge_list.ply"); }, {"huge_list.ply", "element 'face' 0",
                                                             "list count 2147483647", "truncated"});
}

// Hostile counts: each is refused from the header and the file size alone.
TEST(MeshIo, HostileHeaderCountsAreCheckedAgainstTheFileSize) {
  auto write = [](const std::string& name, const std::string& bytes) {
    std::ofstream(name, std::ios::binary) << bytes;
  };
  // Binary OFF claiming 2^31 - 1 vertices and faces in 12 bytes of data.
  write("hostile_binary.off",
        std::string("OFF BINARY\n") + "\x7f\xff\xff\xff\x7f\xff\xff\xff" + std::string(4, '\0'));
  expect_error<IoError>([] { read_mesh("hostile_binary.off"); },
                        {"hostile_binary.off", "2147483647 vertices", "holds at most 0"});
  write("hostile_negative.off", "OFF\n-1 5 0\n");
  expect_error<IoError>([] { read_mesh("hostile_negative.off"); },
                        {"hostile_negative.off:2:", "out of range"});
  write("hostile_int64.off", "OFF\n99999999999999999999 1 0\n");
  expect_error<IoError>([] { read_mesh("hostile_int64.off"); },
                        {"hostile_int64.off:2:", "bad vertex count"});
  const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
  write("hostile_count.ply", "ply\nformat ascii 1.0\nelement vertex 9223372036854775807\n" + xyz +
                                 "element face 1\nproperty list uchar int vertex_indices\n"
                                 "end_header\n0 0 0\n");
  expect_error<IoError>([] { read_mesh("hostile_count.ply"); },
                        {"hostile_count.ply", "element count too large"});
  // An element we skip, with a count whose size in bytes would wrap around 2^64.
  write("hostile_other.ply",
        "ply\nformat binary_little_endian 1.0\nelement junk "
        "4611686018427387904\nproperty double a\nproperty double b\n"
        "element vertex 0\n" +
            xyz +
            "element face 0\nproperty list uchar int vertex_indices\n"
            "end_header\n" +
            std::string(16, '\0'));
  expect_error<IoError>(
      [] { read_mesh("hostile_other.ply"); },
      {"hostile_other.ply", "element 'junk' count 4611686018427387904", "exceeds the data"});
  // Binary faces whose list count claims 2^32 - 1 indices.
  write("hostile_list.ply",
        "ply\nformat binary_little_endian 1.0\nelement vertex 3\n" + xyz +
            "element face 1\nproperty list uint int vertex_indices\nend_header\n" +
            std::string(36, '\0') + "\xff\xff\xff\xff");
  expect_error<IoError>([] { read_mesh("hostile_list.ply"); },
                        {"hostile_list.ply", "list count 4294967295", "truncated"});
}

TEST(MeshIo, BadHeadersAreRefused) {
  expect_read_error_io("bad_header.off", {"bad_header.off:1:", "not an OFF file", "'OFX'"});
  expect_read_error_io("unsupported_4off.off",
                       {"unsupported_4off.off:1:", "4OFF", "not supported"});
  expect_read_error_io("bad_header.ply",
                       {"bad_header.ply:7:", "unknown PLY header keyword", "'proprety'"});
  expect_read_error_io("bad_format.ply", {"bad_format.ply:2:", "'binary_middle_endian'"});
  expect_read_error_io("missing_z.ply", {"missing_z.ply:3:", "'z'"});
}

TEST(MeshIo, IndicesOutOfRangeAreRefused) {
  expect_read_error_io("index_out_of_range.off", {"index_out_of_range.off:6:", "face 0", "corner 2",
                                                  "3 out of range [0, 3)"});
  expect_read_error_io("index_out_of_range.obj",
                       {"index_out_of_range.obj:5:", "face 1", "corner 2", "'-4'", "out of range"});
  expect_read_error_io("index_zero.obj", {"index_zero.obj:4:", "face 0", "'0'", "out of range"});
  expect_read_error_io("index_out_of_range.ply", {"index_out_of_range.ply:14:", "element 'face' 1",
                                                  "vertex index 7", "[0, 3)"});
}

TEST(MeshIo, OtherParseErrorsNameTheLineAndField) {
  expect_read_error_io("bad_number.obj", {"bad_number.obj:2:", "vertex 1", "coordinate z", "'zz'"});
  expect_read_error_io("face_two_corners.obj", {"face_two_corners.obj:4:", "face 0", "2 vertices"});
  expect_error<InvalidInput>(
      [] {
        std::ofstream("no_faces.obj") << "v 0 0 0\n";
        read_mesh("no_faces.obj");
      },
      {"no_faces.obj", "no faces"});
}

TEST(MeshIo, OffAndPlyRoundTripsAreExact) {
  MatXd V(4, 3);
  V << 0.1, 0.2, 0.3, 1.0 / 3.0, 0.0, 0.0, 0.0, std::sqrt(2.0), -1e-7, 1e300, 2e-300, 5.0;
  MatXi F(2, 3);
  F << 0, 1, 2, 0, 2, 3;
  MatXd TC(4, 2);
  TC << 0, 0, 1, 0, 0.3, 0.7, 1.0 / 7.0, 1;
  write_off("rt.off", V, F);
  write_ply("rt.ply", V, F, TC);
  for (const char* f : {"rt.off", "rt.ply"}) {
    SCOPED_TRACE(f);
    const MeshData d = read_mesh_data(f);
    EXPECT_EQ(d.V, V);
    EXPECT_EQ(d.F, F);
  }
  EXPECT_EQ(read_mesh_data("rt.ply").TC, TC);
  // Polygons (quads) round-trip too.
  MatXi Q(1, 4);
  Q << 0, 1, 2, 3;
  MatXd P(4, 3);
  P << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  write_ply("quad.ply", P, Q);
  write_off("quad.off", P, Q);
  for (const char* f : {"quad.off", "quad.ply"}) {
    const TriMesh m = read_mesh(f);
    EXPECT_EQ(m.num_faces(), 2);
    EXPECT_DOUBLE_EQ(m.total_area(), 1.0);
  }
  // No temporary file is left behind (they are hidden siblings: ".rt.tmp-<pid>-<n>.ply").
  for (const auto& e : std::filesystem::directory_iterator("."))
    EXPECT_EQ(e.path().filename().string().rfind(".rt.tmp-", 0), std::string::npos) << e.path();
}

TEST(MeshIo, WritersValidateTheirInput) {
  MatXd V(3, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  MatXi F(1, 3);
  F << 0, 1, 3;
  expect_error<InvalidInput>([&] { write_ply("w.ply", V, F); }, {"w.ply", "face 0", "vertex 3"});
  expect_error<InvalidInput>([&] { write_off("w.off", V, F); }, {"w.off", "face 0", "vertex 3"});
  expect_error<InvalidInput>([&] { write_obj("w.obj", V, F); }, {"w.obj", "face 0", "vertex 3"});
  F << 0, 1, 2;
  expect_error<InvalidInput>([&] { write_ply("w.ply", V, F, MatXd(2, 2)); },
                             {"w.ply", "texture coordinates", "2 x 2"});
  expect_error<IoError>([&] { write_off("/nonexistent_dir/w.off", V, F); },
                        {"/nonexistent_dir/w.off", "cannot open"});
}

// Every prefix of every cube file either reads or fails with a framefield::Error: no crash,
// no other exception, no huge allocation.
TEST(MeshIo, EveryTruncationOfAFileFailsCleanly) {
  for (const char* f : {"cube.off", "cube_binary.off", "cube.obj", "cube_ascii.ply",
                        "cube_binary_le.ply", "cube_binary_be.ply"}) {
    SCOPED_TRACE(f);
    std::ifstream in(data(f), std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_GT(bytes.size(), 100u);
    const std::string name = std::string(f);
    const std::string tmp = "prefix" + name.substr(name.find('.'));
    int failures = 0;
    for (size_t n = 0; n < bytes.size(); ++n) {
      std::remove(tmp.c_str());  // truncating a file in place can force a flush (ext4): slow
      std::ofstream(tmp, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(n));
      try {
        read_mesh(tmp);
      } catch (const Error& e) {
        ++failures;
        EXPECT_NE(std::string(e.what()).find(tmp), std::string::npos) << e.what();
      }
    }
    // Only a prefix that cuts trailing bytes nothing depends on may read; OBJ has no counts,
    // so any prefix ending after a face reads as a smaller mesh.
    if (name.find(".obj") == std::string::npos) {
      EXPECT_GE(failures, static_cast<int>(bytes.size()) - 40);
    }
  }
}

// The real meshes copied into the repo: each reads, is one closed or bounded surface, and
// survives a binary PLY and an OFF round trip exactly.
TEST(MeshIo, ReadsEveryRepoMeshAndRoundTripsIt) {
  const char* files[] = {"3holes.off",    "bumpy_cube.off", "bunny_npm.off", "decimated_knight.off",
                         "fertility.off", "hand.off",       "rocker_arm.off"};
  for (const char* f : files) {
    SCOPED_TRACE(f);
    const std::string path = std::string(FRAMEFIELD_SOURCE_DIR) + "/meshes/" + f;
    MeshReport rep;
    const TriMesh m = read_mesh(path, {}, &rep);
    EXPECT_GT(m.num_faces(), 900);
    EXPECT_EQ(rep.num_components, 1);
    EXPECT_EQ(rep.num_file_faces, m.num_faces());
    EXPECT_EQ(rep.num_file_vertices, m.num_vertices() + rep.num_unused_vertices_removed);
    write_ply("real_rt.ply", m.V, m.F);
    const TriMesh back = read_mesh("real_rt.ply");
    EXPECT_EQ(back.V, m.V);
    EXPECT_EQ(back.F, m.F);
    write_off("real_rt.off", m.V, m.F);
    EXPECT_EQ(read_mesh_data("real_rt.off").V, m.V);
  }
}

TEST(MeshIo, ReadsNormalsAndVertexColours) {
  // COFF of floats: r g b a in [0, 1] as written.
  const MeshData off = read_mesh_data(data("cube_colour.off"));
  ASSERT_EQ(off.VC.rows(), 8);
  ASSERT_EQ(off.VC.cols(), 4);
  EXPECT_DOUBLE_EQ(off.VC(0, 0), 0.5);
  EXPECT_DOUBLE_EQ(off.VC(0, 3), 1.0);
  // OBJ: v x y z r g b, vn, v//n corners.
  {
    std::ofstream("colours_rt.obj") << "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 0.25\n"
                                      "vn 0 0 1\nf 1//1 2//1 3//1\n";
  }
  const MeshData obj = read_mesh_data("colours_rt.obj");
  ASSERT_EQ(obj.VC.rows(), 3);
  ASSERT_EQ(obj.VC.cols(), 3);
  EXPECT_DOUBLE_EQ(obj.VC(2, 2), 0.25);
  ASSERT_EQ(obj.N.rows(), 1);
  EXPECT_EQ(obj.polygon_n[0], (std::vector<int>{0, 0, 0}));
  EXPECT_TRUE(obj.polygon_tc[0].empty());
  // A vertex without colour: none are kept.
  { std::ofstream("colours_some.obj") << "v 0 0 0 1 0 0\nv 1 0 0\nv 0 1 0 0 0 1\nf 1 2 3\n"; }
  EXPECT_EQ(read_mesh_data("colours_some.obj").VC.rows(), 0);
  // PLY: uchar colours over 255, normals per vertex.
  {
    std::ofstream("colours_rt.ply")
        << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
           "property float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
           "property uchar red\nproperty uchar green\nproperty uchar blue\nelement face 1\n"
           "property list uchar int vertex_indices\nend_header\n0 0 0 0 0 1 255 0 51\n"
           "1 0 0 0 0 1 0 255 0\n0 1 0 0 0 1 0 0 255\n3 0 1 2\n";
  }
  const MeshData ply = read_mesh_data("colours_rt.ply");
  ASSERT_EQ(ply.VC.cols(), 3);
  EXPECT_DOUBLE_EQ(ply.VC(0, 2), 51.0 / 255.0);
  ASSERT_EQ(ply.N.rows(), 3);
  EXPECT_EQ(ply.N(1, 2), 1.0);
  EXPECT_EQ(ply.polygon_n[0], (std::vector<int>{0, 1, 2}));
  // A normal index out of range names the corner.
  { std::ofstream("normal_range.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//2 3//1\n"; }
  expect_error<IoError>([] { read_mesh_data("normal_range.obj"); },
                        {"normal_range.obj:5", "corner 1", "normal index 2 out of range"});
}
