// The 2D warp on a user's planar mesh (warp2d/mesh_warp.h): the mesh is kept, the
// constraints are met, and bad meshes and constraint files get clean errors.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "framefield/core/error.h"
#include "framefield/core/file_io.h"
#include "framefield/warp2d/mesh_warp.h"
#include "plate_mesh.h"

namespace ff = framefield;

using framefield::test::disk_json;
using framefield::test::grid_plate;

namespace {

std::string temp_path(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "framefield_mesh_warp_test";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

void expect_same_faces(const ff::PlanarMesh& a, const ff::PlanarMesh& b) {
  ASSERT_EQ(a.faces.size(), b.faces.size());
  for (size_t f = 0; f < a.faces.size(); ++f) EXPECT_EQ(a.faces[f], b.faces[f]) << "face " << f;
  EXPECT_EQ(a.V.rows(), b.V.rows());
}

TEST(MeshWarp, TrianglePlateDiskStretchWithinSixPercent) {
  const ff::PlanarMesh m = grid_plate(40, 100.0, false);
  const ff::ConstraintSet c =
      ff::parse_mesh_constraints(disk_json(50, 50, 15, 1.5), "c.json", ff::mesh_domain(m));
  const ff::MeshWarpSolution s = ff::solve_mesh_warp(m, c);
  expect_same_faces(m, s.deformed);
  EXPECT_EQ(s.flipped_faces, 0);
  ASSERT_EQ(s.warp.reports.size(), 1u);
  EXPECT_GT(s.warp.reports[0].faces, 0);
  EXPECT_LT(s.warp.reports[0].direction_error, 0.06);
  // z is kept, and the disk grew: its area about 1.5^2 times.
  EXPECT_TRUE((s.deformed.V.col(2).array() == 2.5).all());
  EXPECT_NEAR(s.warp.reports[0].achieved(0, 0), 1.5, 0.09);
}

TEST(MeshWarp, QuadPlateWithHoleStaysQuadAndMeetsTheDisk) {
  const double hole[4] = {10.0, 80.0, 35.0, 105.0};  // absolute coordinates
  const ff::PlanarMesh m = grid_plate(40, 100.0, true, -50.0, 20.0, hole);
  EXPECT_TRUE(m.V.rows() > 0);
  // Constraint coordinates are the mesh's own: the disk centre at (-15, 55).
  const ff::ConstraintSet c =
      ff::parse_mesh_constraints(disk_json(-15, 55, 15, 1.5, "identity"), "c.json",
                                 ff::mesh_domain(m));
  const ff::MeshWarpSolution s = ff::solve_mesh_warp(m, c);
  EXPECT_EQ(s.boundary_loops, 2);
  EXPECT_EQ(s.flipped_faces, 0);
  EXPECT_LT(s.warp.reports[0].direction_error, 0.06);
  const std::string out = temp_path("quad_plate.obj");
  ff::write_planar_mesh(out, s.deformed);
  const ff::PlanarMesh back = ff::read_planar_mesh(out);
  expect_same_faces(m, back);
  for (const auto& f : back.faces) EXPECT_EQ(f.size(), 4u);
  EXPECT_TRUE(back.V.isApprox(s.deformed.V, 1e-12));
  for (const char* ext : {".off", ".ply"}) {
    const std::string p = temp_path(std::string("quad_plate") + ext);
    ff::write_planar_mesh(p, s.deformed);
    const ff::PlanarMesh r = ff::read_planar_mesh(p);
    expect_same_faces(m, r);
    EXPECT_TRUE(r.V.isApprox(s.deformed.V, 1e-9)) << ext;
  }
}

TEST(MeshWarp, ClockwiseFacesWarpAsWell) {
  ff::PlanarMesh m = grid_plate(30, 100.0, true);
  for (auto& f : m.faces) std::reverse(f.begin(), f.end());
  const ff::ConstraintSet c =
      ff::parse_mesh_constraints(disk_json(50, 50, 15, 1.5, "identity"), "c.json",
                                 ff::mesh_domain(m));
  const ff::MeshWarpSolution s = ff::solve_mesh_warp(m, c);
  expect_same_faces(m, s.deformed);
  EXPECT_EQ(s.flipped_faces, 0);
  EXPECT_LT(s.warp.reports[0].direction_error, 0.06);
}

TEST(MeshWarp, EveryBorderMode) {
  const ff::PlanarMesh m = grid_plate(24, 100.0, false);
  for (const char* mode : {"fixed", "identity", "free"}) {
    const ff::ConstraintSet c =
        ff::parse_mesh_constraints(disk_json(50, 50, 18, 1.3, mode), "c.json", ff::mesh_domain(m));
    const ff::MeshWarpSolution s = ff::solve_mesh_warp(m, c);
    EXPECT_EQ(s.flipped_faces, 0) << mode;
    if (std::string(mode) == "fixed") {
      EXPECT_LT(s.warp.border_motion_max, 1e-6);
    } else {
      EXPECT_GT(s.warp.border_motion_max, 1e-3) << mode;  // the grown disk pushes the border
    }
  }
}

TEST(MeshWarp, PinsSnapToTheNearestVertexAndStatsReportTheDistance) {
  const ff::PlanarMesh m = grid_plate(20, 100.0, false);  // vertices every 5 units
  const ff::ConstraintSet c = ff::parse_mesh_constraints(
      disk_json(50, 50, 12, 1.4, "free", ", \"pins\": [[11, 14], [90, 10]]"), "c.json",
      ff::mesh_domain(m));
  const ff::MeshWarpSolution s = ff::solve_mesh_warp(m, c);
  ASSERT_EQ(s.pin_vertex.size(), 2u);
  EXPECT_DOUBLE_EQ(m.V(s.pin_vertex[0], 0), 10.0);
  EXPECT_DOUBLE_EQ(m.V(s.pin_vertex[0], 1), 15.0);
  EXPECT_NEAR(s.pin_snap[0], std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(s.pin_snap[1], 0.0, 1e-12);
  for (double e : s.warp.pin_error) EXPECT_LT(e, 1e-6);
  const std::string stats = temp_path("pins_stats.json");
  ff::write_mesh_warp_stats(stats, s, 0.0);
  const auto j = nlohmann::json::parse(ff::read_file(stats, "stats"));
  EXPECT_NEAR(j["pins"][0]["snap_distance"].get<double>(), std::sqrt(2.0), 1e-12);
  EXPECT_EQ(j["pins"][0]["vertex"].get<int>(), s.pin_vertex[0]);
  EXPECT_EQ(j["faces"].get<int>(), 800);
  EXPECT_EQ(j["flipped_faces"].get<int>(), 0);
}

TEST(MeshWarp, TextureCoordinatesAreCarried) {
  const std::string in = temp_path("textured.obj");
  ff::write_file_atomically(in,
                            "v 0 0 0\nv 10 0 0\nv 10 10 0\nv 0 10 0\nv 5 5 0\n"
                            "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.5\n"
                            "f 1/1 2/2 5/5\nf 2/2 3/3 5/5\nf 3/3 4/4 5/5\nf 4/4 1/1 5/5\n");
  const ff::PlanarMesh m = ff::read_planar_mesh(in);
  const ff::ConstraintSet c =
      ff::parse_mesh_constraints(disk_json(5, 5, 3, 1.2, "free"), "c.json", ff::mesh_domain(m));
  const ff::MeshWarpSolution s = ff::solve_mesh_warp(m, c);
  const std::string out = temp_path("textured_warped.obj");
  ff::write_planar_mesh(out, s.deformed);
  const ff::PlanarMesh back = ff::read_planar_mesh(out);
  expect_same_faces(m, back);
  ASSERT_EQ(back.TC.rows(), 5);
  EXPECT_TRUE(back.TC.isApprox(m.TC));
  EXPECT_EQ(back.face_tc, m.face_tc);
}

TEST(MeshWarp, CurvedMeshIsRefusedPointingToFramequad) {
  const std::string in = temp_path("curved.obj");
  ff::write_file_atomically(in, "v 0 0 0\nv 1 0 0\nv 1 1 0.5\nv 0 1 0\nf 1 2 3\nf 1 3 4\n");
  try {
    ff::read_planar_mesh(in);
    FAIL() << "a curved mesh was accepted";
  } catch (const ff::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("not planar"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("framequad"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("curved.obj"), std::string::npos) << e.what();
  }
}

TEST(MeshWarp, DegenerateMeshIsRefused) {
  const std::string in = temp_path("line.obj");
  ff::write_file_atomically(in, "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
  EXPECT_THROW(ff::read_planar_mesh(in), ff::InvalidInput);
  const std::string flat = temp_path("zero_area.obj");
  ff::write_file_atomically(flat, "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nf 1 2 3\nf 1 2 4\n");
  EXPECT_THROW(ff::read_planar_mesh(flat), ff::Error);
}

TEST(MeshWarp, ConstraintOutsideTheBoundingBoxIsRefusedInMeshUnits) {
  const ff::PlanarMesh m = grid_plate(4, 10.0, true, 100.0, 200.0);
  const ff::MeshDomain d = ff::mesh_domain(m);
  EXPECT_DOUBLE_EQ(d.x0, 100.0);
  EXPECT_DOUBLE_EQ(d.height, 10.0);
  try {
    ff::parse_mesh_constraints(disk_json(5, 5, 1, 1.2), "c.json", d);  // image-like coordinates
    FAIL() << "a point outside the mesh was accepted";
  } catch (const ff::InvalidInput& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("c.json"), std::string::npos) << msg;
    EXPECT_NE(msg.find("bounding box [100, 110] x [200, 210]"), std::string::npos) << msg;
  }
  EXPECT_NO_THROW(ff::parse_mesh_constraints(disk_json(105, 205, 1, 1.2), "c.json", d));
}

/// The worst-direction error of `s`'s item 0, 1 (100%) when it owns no face.
double item_error(const ff::MeshWarpSolution& s) {
  return s.warp.reports[0].faces > 0 ? s.warp.reports[0].direction_error : 1.0;
}

TEST(MeshWarpRefined, ACoarsePlateMeetsASmallDiskBetterWhenRefined) {
  // 6 x 6 quads of 10 x 10; a disk of radius 9 covers about 2.5 quads, one of radius 6 one.
  const ff::PlanarMesh m = grid_plate(6, 60.0, true);
  for (const double r : {9.0, 6.0}) {
    const ff::ConstraintSet c = ff::parse_mesh_constraints(disk_json(31, 29, r, 1.5, "identity"),
                                                           "c.json", ff::mesh_domain(m));
    const ff::MeshWarpSolution coarse = ff::solve_mesh_warp(m, c);
    const ff::MeshWarpSolution fine = ff::solve_mesh_warp(m, c, {}, ff::MeshSolve::refined);
    expect_same_faces(m, fine.deformed);
    EXPECT_EQ(fine.flipped_faces, 0) << r;
    EXPECT_GT(fine.warp.mesh.num_faces(), 1000) << r;
    EXPECT_GT(fine.warp.reports[0].faces, 50) << r;
    EXPECT_LE(coarse.warp.reports[0].faces, 6) << r;
    std::printf("radius %g: on the mesh %d triangles %.4f, refined %d triangles %.4f\n", r,
                coarse.warp.reports[0].faces, item_error(coarse), fine.warp.reports[0].faces,
                item_error(fine));
    EXPECT_LT(item_error(fine), 0.06) << r;
    EXPECT_LT(item_error(fine), 0.6 * item_error(coarse)) << r;
  }
}

TEST(MeshWarpRefined, TheUsersVerticesMoveWithTheRefinement) {
  const ff::PlanarMesh m = grid_plate(6, 60.0, false, -30.0, 10.0);
  const ff::ConstraintSet c = ff::parse_mesh_constraints(
      disk_json(1, 39, 9, 1.5, "fixed", ", \"pins\": [[-20, 20], [-23, 17]]"), "c.json",
      ff::mesh_domain(m));
  const ff::MeshWarpSolution fine = ff::solve_mesh_warp(m, c, {}, ff::MeshSolve::refined);
  expect_same_faces(m, fine.deformed);
  EXPECT_EQ(fine.flipped_faces, 0);
  EXPECT_LT(fine.warp.border_motion_max, 1e-9);
  // A pin on a user vertex is that vertex; one inside a face is a new vertex, not snapped.
  ASSERT_EQ(fine.pin_vertex.size(), 2u);
  EXPECT_GE(fine.pin_vertex[0], 0);
  EXPECT_EQ(fine.pin_vertex[1], -1);
  EXPECT_EQ(fine.pin_snap[0], 0.0);
  EXPECT_LT(fine.pin_snap[1], 1e-9);
  for (double e : fine.warp.pin_error) EXPECT_LT(e, 1e-6);
  // The user's vertices are vertices of the refinement, at their places, and moved with it.
  ASSERT_EQ(fine.refined_vertex.size(), static_cast<size_t>(m.V.rows()));
  for (int v = 0; v < m.V.rows(); ++v) {
    const int r = fine.refined_vertex[v];
    EXPECT_EQ(fine.warp.mesh.V(r, 0) + fine.domain.x0, m.V(v, 0));
    EXPECT_EQ(fine.warp.mesh.V(r, 1) + fine.domain.y0, m.V(v, 1));
    EXPECT_EQ(fine.deformed.V(v, 0), fine.warp.deformation.V(r, 0) + fine.domain.x0);
    EXPECT_EQ(fine.deformed.V(v, 1), fine.warp.deformation.V(r, 1) + fine.domain.y0);
    EXPECT_EQ(fine.deformed.V(v, 2), 2.5);
  }
}

/// Warps the mesh in `text` (a file named `name`) and writes it in its own format.
ff::PlanarMesh warp_and_read_back(const std::string& name, const std::string& text,
                                  ff::PlanarMesh* input) {
  const std::string in = temp_path(name);
  ff::write_file_atomically(in, text);
  *input = ff::read_planar_mesh(in);
  const ff::ConstraintSet c = ff::parse_mesh_constraints(disk_json(5, 5, 5, 1.3, "free", ", \"pins\": [[5, 5]]"),
                                                         "c.json", ff::mesh_domain(*input));
  const ff::MeshWarpSolution s = ff::solve_mesh_warp(*input, c);
  const std::string out = temp_path("warped_" + name);
  ff::write_planar_mesh(out, s.deformed);
  ff::PlanarMesh back = ff::read_planar_mesh(out);
  expect_same_faces(*input, back);
  EXPECT_TRUE(back.V.isApprox(s.deformed.V, 1e-9)) << name;
  EXPECT_GT((back.V - input->V).norm(), 0.1) << name;  // it moved
  return back;
}

TEST(MeshWarpCarried, ObjNormalsAndVertexColours) {
  ff::PlanarMesh in;
  const ff::PlanarMesh back = warp_and_read_back(
      "colours.obj",
      "v 0 0 0 1 0 0\nv 10 0 0 0 1 0\nv 10 10 0 0 0 1\nv 0 10 0 1 1 0\nv 5 5 0 0.2 0.4 0.6\n"
      "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.5\nvn 0 0 1\nvn 0 0 0.5\n"
      "f 1/1/1 2/2/1 5/5/2\nf 2/2/1 3/3/1 5/5/2\nf 3//1 4//1 5//2\nf 4/4/1 1/1/1 5/5/2\n",
      &in);
  ASSERT_EQ(in.VC.rows(), 5);
  ASSERT_EQ(in.VC.cols(), 3);
  EXPECT_DOUBLE_EQ(in.VC(4, 1), 0.4);
  EXPECT_EQ(back.VC, in.VC);
  ASSERT_EQ(back.N.rows(), 2);
  EXPECT_EQ(back.N, in.N);
  EXPECT_EQ(back.face_n, in.face_n);
  EXPECT_EQ(back.face_n[2], (std::vector<int>{0, 0, 1}));
  EXPECT_TRUE(back.face_tc[2].empty());  // v//n: no texture coordinates there
  EXPECT_EQ(back.face_tc[0], in.face_tc[0]);
}

TEST(MeshWarpCarried, PlyColoursAndNormals) {
  ff::PlanarMesh in;
  const ff::PlanarMesh back = warp_and_read_back(
      "colours.ply",
      "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\n"
      "property float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha\n"
      "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0 0 0 1 255 0 0 255\n10 0 0 0 0 1 0 255 0 128\n10 10 0 0 0 1 0 0 255 0\n"
      "0 10 0 0 0 1 255 255 0 255\n5 5 0 0 0 1 51 102 153 255\n"
      "3 0 1 4\n3 1 2 4\n3 2 3 4\n3 3 0 4\n",
      &in);
  ASSERT_EQ(in.VC.rows(), 5);
  ASSERT_EQ(in.VC.cols(), 4);
  EXPECT_DOUBLE_EQ(in.VC(4, 2), 153.0 / 255.0);
  EXPECT_DOUBLE_EQ(in.VC(1, 3), 128.0 / 255.0);
  EXPECT_EQ(back.VC, in.VC);
  EXPECT_EQ(back.N, in.N);
  EXPECT_EQ(back.face_n, in.face_n);
  const std::string text = ff::read_file(temp_path("warped_colours.ply"), "ply");
  EXPECT_NE(text.find("property uchar red"), std::string::npos);
  EXPECT_NE(text.find("property uchar alpha"), std::string::npos);
}

TEST(MeshWarpCarried, OffVertexColours) {
  ff::PlanarMesh in;
  // COFF with integer r g b a, as MeshLab writes it.
  ff::PlanarMesh back = warp_and_read_back(
      "colours.off",
      "COFF\n5 4 0\n0 0 0 255 0 0 255\n10 0 0 0 255 0 255\n10 10 0 0 0 255 255\n"
      "0 10 0 255 255 0 255\n5 5 0 51 102 153 200\n3 0 1 4\n3 1 2 4\n3 2 3 4\n3 3 0 4\n",
      &in);
  ASSERT_EQ(in.VC.rows(), 5);
  ASSERT_EQ(in.VC.cols(), 4);
  EXPECT_DOUBLE_EQ(in.VC(4, 3), 200.0 / 255.0);
  EXPECT_EQ(back.VC, in.VC);
  EXPECT_EQ(ff::read_file(temp_path("warped_colours.off"), "off").rfind("COFF\n", 0), 0u);
  // Float colours (r g b in [0, 1]) stay numbers.
  back = warp_and_read_back("floats.off",
                            "COFF\n5 4 0\n0 0 0 1 0 0\n10 0 0 0 1 0\n10 10 0 0 0 1\n"
                            "0 10 0 1 1 0\n5 5 0 0.2 0.4 0.6\n3 0 1 4\n3 1 2 4\n3 2 3 4\n3 3 0 4\n",
                            &in);
  ASSERT_EQ(in.VC.cols(), 3);
  EXPECT_DOUBLE_EQ(in.VC(4, 2), 0.6);
  EXPECT_EQ(back.VC, in.VC);
}

TEST(MeshWarpCarried, ColoursCrossFormatsAndBadColoursAreRefused) {
  ff::PlanarMesh in;
  warp_and_read_back("cross.ply",
                     "ply\nformat ascii 1.0\nelement vertex 4\nproperty double x\n"
                     "property double y\nproperty double z\nproperty uchar red\n"
                     "property uchar green\nproperty uchar blue\nelement face 2\n"
                     "property list uchar int vertex_indices\nend_header\n"
                     "0 0 0 10 20 30\n10 0 0 40 50 60\n10 10 0 70 80 90\n0 10 0 1 2 3\n"
                     "3 0 1 2\n3 0 2 3\n",
                     &in);
  const std::string obj = temp_path("cross_out.obj");
  ff::write_planar_mesh(obj, in);
  const ff::PlanarMesh back = ff::read_planar_mesh(obj);
  EXPECT_TRUE(back.VC.isApprox(in.VC, 1e-15));
  // A COFF vertex with two colour numbers.
  const std::string bad = temp_path("bad_colour.off");
  ff::write_file_atomically(bad, "COFF\n3 1 0\n0 0 0 1 1\n1 0 0 1 1\n0 1 0 1 1\n3 0 1 2\n");
  try {
    ff::read_planar_mesh(bad);
    FAIL() << "a COFF vertex with two colour numbers was accepted";
  } catch (const ff::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("bad_colour.off:3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("colour"), std::string::npos) << e.what();
  }
  const std::string badobj = temp_path("bad_colour.obj");
  ff::write_file_atomically(badobj, "v 0 0 0 1 x 0\nv 1 0 0 1 1 1\nv 0 1 0 1 1 1\nf 1 2 3\n");
  EXPECT_THROW(ff::read_planar_mesh(badobj), ff::IoError);
  const std::string badn = temp_path("bad_normal.obj");
  ff::write_file_atomically(badn, "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//2 3//1\n");
  EXPECT_THROW(ff::read_planar_mesh(badn), ff::IoError);
  // Colours of the wrong size are refused by the writer.
  in.VC.conservativeResize(2, 3);
  EXPECT_THROW(ff::write_planar_mesh(temp_path("wrong.obj"), in), ff::InvalidInput);
}

}  // namespace
