#include "framefield/field/constraint_sources.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>

#include "field_test_util.h"
#include "framefield/core/error.h"
#include "framefield/core/mesh_io.h"
#include "framefield/core/primitives.h"
#include "framefield/field/singularities.h"

using namespace framefield;
using namespace framefield::test;

namespace {

/// A file in the working directory, private to the running test (ctest runs tests in parallel).
std::string temp_path(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return std::string("field_test_") + info->test_suite_name() + "_" + info->name() + "_" + name;
}

std::string write_text(const std::string& name, const std::string& text) {
  const std::string p = temp_path(name);
  std::ofstream(p) << text;
  return p;
}

}  // namespace

TEST(ConstraintText, ReadsTheReferenceFileAndInterpolates) {
  const TriMesh m = read_mesh(mesh_path("bumpy_cube.off"));
  const FrameConstraints c =
      read_face_constraints_text(mesh_path("bumpy_cube_frame_constraints.txt"), m);
  ASSERT_EQ(c.faces.size(), 22224u);
  EXPECT_EQ(c.faces[0], 4);
  // First line: 4 0.9934 -0.0694236 0.0912915 0.0467934 0.97241 0.228544
  const Vec3 u(0.9934, -0.0694236, 0.0912915);
  const Vec3 n = m.N.row(4);
  EXPECT_LT((m.to_world(4, c.frames[0].col(0)) - (u - u.dot(n) * n)).norm(), 1e-12);
  const FrameField field = interpolate_frame_field(m, c);
  for (size_t i = 0; i < c.faces.size(); i += 97) {
    const CrossTensor ct = decompose_frame(c.frames[i]);
    EXPECT_LT((field.tensor(c.faces[i]) - ct.W).norm(), 1e-12);
  }
  for (int f = 0; f < m.num_faces(); ++f) ASSERT_TRUE(is_spd(field.tensor(f))) << f;
  const Singularities s = cross_field_singularities(m, field.theta);
  EXPECT_NEAR(s.index_sum, 2.0, 1e-9);
}

TEST(ConstraintText, ErrorsNameFileLineAndField) {
  const TriMesh m = make_grid(2, 2);  // 8 faces
  expect_error<IoError>([&] { read_face_constraints_text(temp_path("missing.txt"), m); },
                        {"missing.txt", "cannot open"});
  const std::string good = "# comment\n\n1 1 0 0 0 1 0\n";
  EXPECT_EQ(read_face_constraints_text(write_text("good.txt", good), m).faces.size(), 1u);
  struct Case {
    std::string text, file, line, field;
    bool io;
  };
  const std::vector<Case> cases = {
      {good + "2 1 0 0 0 1\n", "short.txt", ":4:", "'v2z'", true},
      {good + "2 1 0 0 0 1 0 7\n", "long.txt", ":4:", "extra field", true},
      {good + "x 1 0 0 0 1 0\n", "noint.txt", ":4:", "'face'", true},
      {good + "2 1 0 zz 0 1 0\n", "nonum.txt", ":4:", "'v1z'", true},
      {good + "8 1 0 0 0 1 0\n", "range.txt", ":4:", "out of range", false},
      {good + "-1 1 0 0 0 1 0\n", "neg.txt", ":4:", "out of range", false},
      {good + "2 1 0 0 nan 1 0\n", "nan.txt", ":4:", "'v2x'", false},
      {good + "2 1 0 0 2 0 0\n", "par.txt", ":4:", "parallel", false},
      {good + "2 0 0 1 0 0 2\n", "normal.txt", ":4:", "'v1' lies along the normal", false},
      {good + "2 1 0 0 0 0 0\n", "zero.txt", ":4:", "'v2' is the zero vector", false},
      {good + "1 1 0 0 0 1 0\n", "dup.txt", ":4:", "line 3", false},
  };
  for (const auto& c : cases) {
    const std::string p = write_text(c.file, c.text);
    if (c.io)
      expect_error<IoError>([&] { read_face_constraints_text(p, m); }, {c.file, c.line, c.field});
    else
      expect_error<InvalidInput>([&] { read_face_constraints_text(p, m); },
                                 {c.file, c.line, c.field});
  }
}

// The grid lies in z = 0 (normal +z): the checks work on the tangent parts, relative to
// the vectors' own lengths, and name the file, the line and the face.
TEST(ConstraintText, VectorsAreProjectedAndCheckedRelativeToTheirLengths) {
  const TriMesh m = make_grid(2, 2);
  auto read = [&](const std::string& name, const std::string& line) {
    return read_face_constraints_text(write_text(name, "# c\n" + line + "\n"), m);
  };
  // A second vector along the normal, or mostly along it.
  expect_error<InvalidInput>([&] { read("n1.txt", "3 1 0 0 0 0 1"); },
                             {"n1.txt:2:", "face 3", "'v2' lies along the normal", "0%"});
  expect_error<InvalidInput>([&] { read("n2.txt", "3 1 0 0 0 0.1 1"); },
                             {"n2.txt:2:", "face 3", "'v2'", "9.95%", "at least 50%"});
  // 45 degrees out of the plane is kept, and projected.
  FrameConstraints c = read("n3.txt", "3 1 0 0 0 1 1");
  ASSERT_EQ(c.faces, std::vector<int>{3});
  EXPECT_LT((m.to_world(3, c.frames[0].col(1)) - Vec3(0, 1, 0)).norm(), 1e-14);
  // Nearly parallel after projection: 1e-4 rad apart is refused, 1e-2 kept.
  expect_error<InvalidInput>([&] { read("p1.txt", "5 1 0 0 1 1e-4 0"); },
                             {"p1.txt:2:", "face 5", "'v1' and 'v2' are parallel", "0.00573"});
  expect_error<InvalidInput>([&] { read("p2.txt", "5 1 0 0 2 0 1"); },  // parallel once projected
                             {"p2.txt:2:", "face 5", "parallel"});
  EXPECT_EQ(read("p3.txt", "5 1 0 0 1 1e-2 0").faces.size(), 1u);
  // Scale: the same pair at 1e-100 and 1e100 gives the same frame, scaled; lengths whose
  // products overflow are refused by value, never as "zero".
  const Mat2 unit = read("s0.txt", "2 1 0.5 0.2 -0.3 2 0.1").frames[0];
  for (double scale : {1e-100, 1e100}) {
    char line[200];
    std::snprintf(line, sizeof line, "2 %.17g %.17g %.17g %.17g %.17g %.17g", scale, 0.5 * scale,
                  0.2 * scale, -0.3 * scale, 2 * scale, 0.1 * scale);
    const Mat2 f = read("s1.txt", line).frames[0];
    EXPECT_LT((f / scale - unit).norm(), 1e-14 * unit.norm()) << scale;
  }
  expect_error<InvalidInput>([&] { read("s2.txt", "2 1e200 0 0 0 1e200 0"); },
                             {"s2.txt:2:", "face 2", "'v1' has tangent length 1e+200", "overflow"});
  expect_error<InvalidInput>([&] { read("s3.txt", "2 1 0 0 0 1e-200 0"); },
                             {"s3.txt:2:", "face 2", "'v2' has tangent length 1e-200"});
}

TEST(ConstraintText, NegatesSecondVectorOfLeftHandedPairs) {
  const TriMesh m = make_grid(2, 2);
  const FrameConstraints c =
      read_face_constraints_text(write_text("left.txt", "0 1 0 0 0 -2 0\n"), m);
  ASSERT_EQ(c.faces.size(), 1u);
  EXPECT_GT(c.frames[0].determinant(), 0.0);
  EXPECT_NEAR(m.to_world(0, c.frames[0].col(1))(1), 2.0, 1e-12);
}

TEST(ConstraintJson, RoundTripsAndMatchesTextOnRealMesh) {
  const TriMesh m = read_mesh(mesh_path("fertility.off"));
  const FrameConstraints c = random_constraints(m, 20, 4);
  const std::string p = temp_path("roundtrip.json");
  write_face_constraints_json(p, m, c);
  const FrameConstraints r = read_face_constraints_json(p, m);
  ASSERT_EQ(r.faces, c.faces);
  for (size_t i = 0; i < c.faces.size(); ++i) EXPECT_LT((r.frames[i] - c.frames[i]).norm(), 1e-12);
}

TEST(ConstraintJson, ErrorsNameItemAndField) {
  const TriMesh m = make_grid(2, 2);
  auto parse = [&](const std::string& t) { return parse_face_constraints_json(t, m, "c.json"); };
  EXPECT_EQ(parse(R"({"version":1,"faces":[{"face":3,"u":[1,0,0],"v":[0,1,0]}]})").faces,
            std::vector<int>{3});
  expect_error<InvalidInput>([&] { parse("{\"version\":1,"); }, {"c.json", "malformed"});
  expect_error<InvalidInput>([&] { parse("[1]"); }, {"c.json", "object"});
  expect_error<InvalidInput>([&] { parse(R"({"faces":[]})"); }, {"'version'"});
  expect_error<InvalidInput>([&] { parse(R"({"version":2,"faces":[]})"); }, {"unsupported"});
  expect_error<InvalidInput>([&] { parse(R"({"version":1})"); }, {"'faces'", "'quads'"});
  expect_error<InvalidInput>([&] { parse(R"({"version":1,"faces":[],"colour":1})"); },
                             {"c.json", "unknown field 'colour'"});
  expect_error<InvalidInput>(
      [&] { parse(R"({"version":1,"faces":[{"face":1,"u":[1,0,0],"v":[0,1,0],"w":2}]})"); },
      {"faces[0]", "unknown field 'w'"});
  expect_error<InvalidInput>([&] { parse(R"({"version":1,"quads":[{"corners":[[0,0,0]]}]})"); },
                             {"quads[0]", "'corners'"});
  expect_error<InvalidInput>(
      [&] { parse(R"({"version":1,"quads":[{"corners":[[0,0,0],[1,0,0],[1,1,0],[0,1,"x"]]}]})"); },
      {"quads[0]", "'corners'[3][2]"});
  const std::string ok = R"({"face":1,"u":[1,0,0],"v":[0,1,0]},)";
  auto items = [&](const std::string& bad) {
    return R"({"version":1,"faces":[)" + ok + bad + "]}";
  };
  expect_error<InvalidInput>([&] { parse(items("3")); }, {"faces[1]", "not an object"});
  expect_error<InvalidInput>([&] { parse(items(R"({"u":[1,0,0],"v":[0,1,0]})")); },
                             {"faces[1]", "'face'"});
  expect_error<InvalidInput>([&] { parse(items(R"({"face":8,"u":[1,0,0],"v":[0,1,0]})")); },
                             {"faces[1]", "out of range"});
  expect_error<InvalidInput>([&] { parse(items(R"({"face":2,"u":[1,0],"v":[0,1,0]})")); },
                             {"faces[1]", "'u'"});
  expect_error<InvalidInput>([&] { parse(items(R"({"face":2,"u":[1,0,0],"v":[0,"a",0]})")); },
                             {"faces[1]", "'v'[1]"});
  expect_error<InvalidInput>([&] { parse(items(R"({"face":2,"u":[1,0,0],"v":[0,1e999,0]})")); },
                             {"c.json", "faces[1].v[1]", "1e999"});
  // Vector checks on face 2 (normal +z), each with the part of the message that says why.
  const std::pair<const char*, const char*> vector_cases[] = {
      {R"("u":[1,0,0],"v":[3,0,0])", "fields 'u' and 'v' are parallel"},
      {R"("u":[1,0,0],"v":[0,0,1])", "field 'v' lies along the normal"},
      {R"("u":[1,0,0],"v":[1,1e-5,0])", "parallel"},
      {R"("u":[0,0,0],"v":[0,1,0])", "'u' is the zero vector"},
      {R"("u":[1e200,0,0],"v":[0,1e200,0])", "'u' has tangent length 1e+200"},
  };
  for (const auto& [vectors, why] : vector_cases)
    expect_error<InvalidInput>(
        [&] { parse(items(std::string(R"({"face":2,)") + vectors + "}")); },
        {"faces[1] (face 2)", why});
  EXPECT_EQ(parse(items(R"({"face":2,"u":[1e100,0,0],"v":[0,1e100,1e100]})")).faces,
            (std::vector<int>{1, 2}));
  expect_error<InvalidInput>([&] { parse(items(R"({"face":1,"u":[1,0,0],"v":[0,1,0]})")); },
                             {"faces[1]", "repeats faces[0]"});
  expect_error<IoError>([&] { read_face_constraints_json(temp_path("nope.json"), m); },
                        {"nope.json"});
  FrameConstraints bad;
  bad.faces = {9};
  bad.frames = {Mat2::Identity()};
  expect_error<InvalidInput>([&] { write_face_constraints_json(temp_path("w.json"), m, bad); },
                             {"constraints.faces[0]"});
  bad.frames.clear();
  expect_error<InvalidInput>([&] { write_face_constraints_json(temp_path("w.json"), m, bad); },
                             {"size"});
}

TEST(CurvatureConstraints, CylinderGivesCircumferentialMaxCurvature) {
  // Open cylinder of radius r along z: k1 = 1/r around, k2 = 0 along the axis.
  const double r = 0.5;
  const TriMesh m = make_cylinder(48, 20, r);
  const FaceCurvature k = face_curvature(m, 0);
  CurvatureConstraintOptions o;
  o.max_length = 10.0;  // no clamping of 1/k2 beyond ~ 2.2 * 10
  const FrameConstraints c = curvature_constraints(m, o);
  ASSERT_GT(c.faces.size(), 0.8 * m.num_faces());
  int checked = 0;
  for (size_t i = 0; i < c.faces.size(); ++i) {
    const int f = c.faces[i];
    Vec3 ctr = Vec3::Zero();
    for (int q = 0; q < 3; ++q) ctr += m.V.row(m.F(f, q)).transpose() / 3.0;
    if (ctr(2) < 0.3 || ctr(2) > 1.7) continue;  // away from the open rims
    ++checked;
    EXPECT_NEAR(k.k1(f), 1.0 / r, 0.05 / r) << f;
    EXPECT_LT(std::abs(k.k2(f)), 0.05 / r) << f;
    const Vec3 d1 = m.to_world(f, c.frames[i].col(0)).normalized();
    EXPECT_LT(std::abs(d1(2)), 0.05) << f;  // circumferential
    EXPECT_NEAR(c.frames[i].col(0).norm(), r, 0.05 * r);
  }
  EXPECT_GT(checked, 100);
}

TEST(CurvatureConstraints, SphereIsIsotropicSoUnconstrained) {
  const TriMesh m = make_icosphere(3);
  const FaceCurvature k = face_curvature(m);
  // The vertex-normal estimate on this coarse, irregular sphere is within 10%.
  for (int f = 0; f < m.num_faces(); ++f) EXPECT_NEAR(k.k1(f), 1.0, 0.1);
  EXPECT_TRUE(curvature_constraints(m).faces.empty());
}

TEST(CurvatureConstraints, RunsOnEveryClosedRealMesh) {
  for (const char* name : {"3holes.off", "bumpy_cube.off", "bunny_npm.off", "decimated_knight.off",
                           "fertility.off", "hand.off", "rocker_arm.off"}) {
    const TriMesh m = read_mesh(mesh_path(name));
    const FrameConstraints c = curvature_constraints(m);
    EXPECT_GT(c.faces.size(), 0u) << name;
    const double lo = 0.005 * m.bbox_diagonal() * (1 - 1e-12),
                 hi = 0.05 * m.bbox_diagonal() * (1 + 1e-12);
    for (const Mat2& fr : c.frames) {
      ASSERT_GT(fr.determinant(), 0.0) << name;
      ASSERT_GE(fr.col(0).norm(), lo);
      ASSERT_LE(fr.col(1).norm(), hi);
      ASSERT_LE(fr.col(0).norm(), fr.col(1).norm() * (1 + 1e-12));
    }
    const FrameField field = interpolate_frame_field(m, c);
    EXPECT_NEAR(cross_field_singularities(m, field.theta).index_sum, euler_characteristic(m), 1e-9)
        << name;
  }
}

TEST(CurvatureConstraints, RejectsBadOptions) {
  const TriMesh m = make_icosphere(1);
  CurvatureConstraintOptions o;
  o.anisotropy = 1.5;
  expect_error<InvalidInput>([&] { curvature_constraints(m, o); }, {"anisotropy"});
  o = {};
  o.min_curvature = -1;
  expect_error<InvalidInput>([&] { curvature_constraints(m, o); }, {"min_curvature"});
  o = {};
  o.min_length = 0.1;
  o.max_length = 0.01;
  expect_error<InvalidInput>([&] { curvature_constraints(m, o); }, {"min_length"});
  o = {};
  o.smoothing = -1;
  expect_error<InvalidInput>([&] { curvature_constraints(m, o); }, {"smoothing"});
  expect_error<InvalidInput>([&] { face_curvature(m, -2); }, {"face_curvature"});
}

TEST(UvJacobianConstraints, CubeMapOnRealMeshThroughObj) {
  // Per-face charts by dominant normal axis (a cube map): uv = the two other coordinates.
  // Vertices shared by two charts are seams; elsewhere dp/du projects to axis a, dp/dv to b.
  const TriMesh src = read_mesh(mesh_path("bunny_npm.off"));
  const std::string p = temp_path("cubemap.obj");
  std::map<std::pair<int, int>, int> vt;
  std::vector<int> axis(src.num_faces());
  {
    std::ofstream out(p);
    for (int v = 0; v < src.num_vertices(); ++v)
      out << "v " << src.V(v, 0) << " " << src.V(v, 1) << " " << src.V(v, 2) << "\n";
    std::vector<std::string> lines;
    for (int f = 0; f < src.num_faces(); ++f) {
      Eigen::Index ax;
      src.N.row(f).cwiseAbs().maxCoeff(&ax);
      axis[f] = static_cast<int>(ax);
    }
    int count = 0;
    for (int f = 0; f < src.num_faces(); ++f)
      for (int i = 0; i < 3; ++i) {
        const auto key = std::make_pair(src.F(f, i), axis[f]);
        if (vt.count(key)) continue;
        vt[key] = ++count;
        const int a = (axis[f] + 1) % 3, b = (axis[f] + 2) % 3;
        out << "vt " << src.V(src.F(f, i), a) << " " << src.V(src.F(f, i), b) << "\n";
      }
    for (int f = 0; f < src.num_faces(); ++f) {
      out << "f";
      for (int i = 0; i < 3; ++i)
        out << " " << src.F(f, i) + 1 << "/" << vt[std::make_pair(src.F(f, i), axis[f])];
      out << "\n";
    }
  }
  const MeshData d = read_mesh_data(p);
  ASSERT_EQ(d.FTC.rows(), src.num_faces());
  const TriMesh m = make_tri_mesh(d.V, d.F, p);
  const FrameConstraints c = uv_jacobian_constraints(m, d.TC, d.FTC, 2.0);
  ASSERT_GT(c.faces.size(), 0.3 * m.num_faces());
  ASSERT_LT(c.faces.size(), static_cast<size_t>(m.num_faces()));
  std::vector<char> seam(m.num_vertices(), 0);
  std::vector<int> first(m.num_vertices(), -1);
  for (int f = 0; f < m.num_faces(); ++f)
    for (int i = 0; i < 3; ++i) {
      int& a = first[m.F(f, i)];
      if (a < 0) a = axis[f];
      if (a != axis[f]) seam[m.F(f, i)] = 1;
    }
  for (size_t i = 0; i < c.faces.size(); ++i) {
    const int f = c.faces[i];
    for (int q = 0; q < 3; ++q) ASSERT_FALSE(seam[m.F(f, q)]) << f;
    const int a = (axis[f] + 1) % 3, b = (axis[f] + 2) % 3;
    const Vec3 du = m.to_world(f, c.frames[i].col(0)), dv = m.to_world(f, c.frames[i].col(1));
    EXPECT_NEAR(du(a), 2.0, 1e-6);
    EXPECT_NEAR(du(b), 0.0, 1e-6);
    EXPECT_NEAR(std::abs(dv(b)), 2.0, 1e-6);  // sign flipped on mirrored charts
    EXPECT_NEAR(dv(a), 0.0, 1e-6);
    EXPECT_GT(c.frames[i].determinant(), 0.0);
  }
  EXPECT_NO_THROW(interpolate_frame_field(m, c));
}

TEST(UvJacobianConstraints, RejectsBadInput) {
  const TriMesh m = make_grid(1, 1);
  MatXd TC(4, 2);
  TC << 0, 0, 1, 0, 1, 1, 0, 1;
  MatXi FTC = m.F;
  EXPECT_EQ(uv_jacobian_constraints(m, TC, FTC).faces.size(), 2u);
  expect_error<InvalidInput>([&] { uv_jacobian_constraints(m, MatXd(4, 3), FTC); }, {"TC must"});
  expect_error<InvalidInput>([&] { uv_jacobian_constraints(m, TC, MatXi(1, 3)); }, {"FTC must"});
  expect_error<InvalidInput>([&] { uv_jacobian_constraints(m, TC, FTC, 0.0); }, {"scale"});
  MatXi bad = FTC;
  bad(1, 2) = 4;
  expect_error<InvalidInput>([&] { uv_jacobian_constraints(m, TC, bad); }, {"FTC(1, 2)"});
  MatXd nan = TC;
  nan(3, 0) = std::nan("");
  expect_error<InvalidInput>([&] { uv_jacobian_constraints(m, nan, FTC); }, {"TC row 3"});
  MatXd flat = TC;
  flat.col(1).setZero();  // degenerate UV triangles are skipped
  EXPECT_TRUE(uv_jacobian_constraints(m, flat, FTC).faces.empty());
}

TEST(QuadConstraints, TrapezoidOnGridGivesBilinearFrames) {
  const TriMesh m = make_grid(20, 20);
  ConstraintQuad q;
  q.corners = {Vec3(0.1, 0.1, 0.0), Vec3(0.9, 0.1, 0.0), Vec3(0.7, 0.9, 0.0), Vec3(0.3, 0.9, 0.0)};
  const FrameConstraints c = quad_constraints(m, {q});
  ASSERT_GT(c.faces.size(), 100u);
  std::vector<char> in(m.num_faces(), 0);
  for (size_t i = 0; i < c.faces.size(); ++i) {
    const int f = c.faces[i];
    in[f] = 1;
    Vec3 ctr = Vec3::Zero();
    for (int k = 0; k < 3; ++k) ctr += m.V.row(m.F(f, k)).transpose() / 3.0;
    const double t = (ctr(1) - 0.1) / 0.8;
    const Vec3 du = (1 - t) * (q.corners[1] - q.corners[0]) + t * (q.corners[2] - q.corners[3]);
    const double half = 0.4 - 0.2 * t;  // half-width of the trapezoid at height t
    const double s = (ctr(0) - (0.5 - half)) / (2 * half);
    const Vec3 dv = (1 - s) * (q.corners[3] - q.corners[0]) + s * (q.corners[2] - q.corners[1]);
    EXPECT_LT((m.to_world(f, c.frames[i].col(0)) - du).norm(), 1e-9) << f;
    EXPECT_LT((m.to_world(f, c.frames[i].col(1)) - dv).norm(), 1e-9) << f;
  }
  // Faces well inside are covered, faces well outside are not.
  for (int f = 0; f < m.num_faces(); ++f) {
    Vec3 ctr = Vec3::Zero();
    for (int k = 0; k < 3; ++k) ctr += m.V.row(m.F(f, k)).transpose() / 3.0;
    const double t = (ctr(1) - 0.1) / 0.8, half = 0.4 - 0.2 * t;
    const bool inside = t > 0.02 && t < 0.98 && std::abs(ctr(0) - 0.5) < half - 0.02;
    const bool outside = t < -0.02 || t > 1.02 || std::abs(ctr(0) - 0.5) > half + 0.02;
    if (inside) {
      EXPECT_TRUE(in[f]) << f;
    }
    if (outside) {
      EXPECT_FALSE(in[f]) << f;
    }
  }
}

TEST(QuadConstraints, ParallelogramOnRealMesh) {
  const TriMesh m = read_mesh(mesh_path("bunny_npm.off"));
  const int f0 = 1000;
  Vec3 ctr = Vec3::Zero();
  for (int k = 0; k < 3; ++k) ctr += m.V.row(m.F(f0, k)).transpose() / 3.0;
  const double h = 0.02 * m.bbox_diagonal();
  const Vec3 a = h * m.B1.row(f0).transpose();
  const Vec3 b = h * (0.5 * m.B1.row(f0) + m.B2.row(f0)).transpose();  // non-orthogonal
  ConstraintQuad q;
  q.corners = {ctr - a - b, ctr + a - b, ctr + a + b, ctr - a + b};
  const FrameConstraints c = quad_constraints(m, {q});
  ASSERT_GT(c.faces.size(), 1u);
  bool found = false;
  for (size_t i = 0; i < c.faces.size(); ++i) {
    const int f = c.faces[i];
    EXPECT_GT(m.N.row(f).dot(m.N.row(f0)), 0.0);
    const Vec2 ea = m.to_local(f, 2 * a), eb = m.to_local(f, 2 * b);
    EXPECT_LT((c.frames[i].col(0) - ea).norm(), 1e-9 * h);
    EXPECT_LT((c.frames[i].col(1) - eb).norm(), 1e-9 * h);
    if (f == f0) found = true;
  }
  EXPECT_TRUE(found);
  EXPECT_NO_THROW(interpolate_frame_field(m, c));
}

TEST(QuadConstraints, FromJsonMatchTheLibraryAndYieldToFaceItems) {
  const TriMesh m = make_grid(8, 8, 8.0, 8.0);
  const std::string quad = R"({"corners":[[1,1,0],[7,1,0],[6,7,0],[2,7,0]]})";
  const FrameConstraints j =
      parse_face_constraints_json(R"({"version":1,"quads":[)" + quad + "]}", m, "q.json");
  ConstraintQuad q;
  q.corners = {Vec3(1, 1, 0), Vec3(7, 1, 0), Vec3(6, 7, 0), Vec3(2, 7, 0)};
  const FrameConstraints lib = quad_constraints(m, {q});
  ASSERT_FALSE(lib.faces.empty());
  ASSERT_EQ(j.faces, lib.faces);
  for (size_t i = 0; i < lib.faces.size(); ++i)
    EXPECT_LT((j.frames[i] - lib.frames[i]).norm(), 1e-12);
  // An explicit face item wins over the quad on its face.
  const int f = lib.faces[0];
  const FrameConstraints both =
      parse_face_constraints_json(R"({"version":1,"faces":[{"face":)" + std::to_string(f) +
                                      R"(,"u":[2,0,0],"v":[0,2,0]}],"quads":[)" + quad + "]}",
                                  m, "q.json");
  EXPECT_EQ(both.faces.size(), lib.faces.size());
  EXPECT_EQ(both.faces[0], f);
  EXPECT_NEAR(both.frames[0].determinant(), 4.0, 1e-12);
}

TEST(QuadConstraints, RejectsBadInput) {
  const TriMesh m = make_grid(4, 4);
  ConstraintQuad q;
  q.corners = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)};
  ConstraintQuad folded = q;
  std::swap(folded.corners[2], folded.corners[3]);  // a bow tie
  ConstraintQuad nan = q;
  nan.corners[1](2) = std::nan("");
  ConstraintQuad flat = q;
  flat.corners = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(3, 0, 0)};
  EXPECT_EQ(quad_constraints(m, {q}).faces.size(), 32u);
  expect_error<InvalidInput>(
      [&] {
        quad_constraints(m, {q, folded});
      },
      {"quads[1]", "degenerate or folded"});
  expect_error<InvalidInput>([&] { quad_constraints(m, {nan}); }, {"quads[0] corner 1"});
  expect_error<InvalidInput>([&] { quad_constraints(m, {flat}); }, {"quads[0]"});
  QuadConstraintOptions o;
  o.max_distance = 0;
  expect_error<InvalidInput>([&] { quad_constraints(m, {q}, o); }, {"max_distance"});
  o = {};
  o.min_normal_dot = 1.0;
  expect_error<InvalidInput>([&] { quad_constraints(m, {q}, o); }, {"min_normal_dot"});
}
