// framewarp on planar meshes: the kind from the extension, the output format from
// -o's, the mesh kept, and clean refusals (exit 1 for usage, 2 for bad input).

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "app_runner.h"
#include "framefield/imageio/image_io.h"
#include "framefield/warp2d/mesh_warp.h"

namespace ff = framefield;
namespace ft = framefield::test;
using ft::run_app;
using ft::unique_name;

namespace {

const std::string kImages = FRAMEFIELD_SOURCE_DIR "/images";

const char* kDisk =
    R"({"version": 1, "border": "identity", "pins": [[55, 5]],
        "constraints": [{"point": [22, 24], "radius": 12, "scale": [1.5, 1.5]}]})";

TEST(FramewarpMesh, QuadObjInQuadOffOutSameFacesAndStats) {
  const std::string c = ft::write_text_file(unique_name("c.json"), kDisk);
  const std::string out = unique_name("plate.off"), stats = unique_name("s.json");
  const ft::Outcome r = run_app("framewarp", kImages + "/plate.obj -c " + c + " -o " + out +
                                                 " --stats " + stats + " -q");
  ASSERT_EQ(r.code, 0) << r.err;
  const ff::PlanarMesh in = ff::read_planar_mesh(kImages + "/plate.obj");
  const ff::PlanarMesh got = ff::read_planar_mesh(out);
  EXPECT_EQ(got.faces, in.faces);
  EXPECT_EQ(got.V.rows(), in.V.rows());
  const auto j = nlohmann::json::parse(ft::read_text_file(stats));
  EXPECT_EQ(j["flipped_faces"].get<int>(), 0);
  EXPECT_EQ(j["boundary_loops"].get<int>(), 2);
  EXPECT_LT(j["constraints"][0]["direction_error"].get<double>(), 0.06);
  // (55, 5) lies in the middle of a 2 x 2 cell: sqrt(2) from its corners.
  EXPECT_NEAR(j["pins"][0]["snap_distance"].get<double>(), std::sqrt(2.0), 1e-9);
}

TEST(FramewarpMesh, ObjOutKeepsTextureCoordinates) {
  const std::string c = ft::write_text_file(unique_name("c.json"), kDisk);
  const std::string out = unique_name("plate.obj");
  const ft::Outcome r = run_app("framewarp", kImages + "/plate.obj -c " + c + " -o " + out + " -q");
  ASSERT_EQ(r.code, 0) << r.err;
  const ff::PlanarMesh in = ff::read_planar_mesh(kImages + "/plate.obj");
  const ff::PlanarMesh got = ff::read_planar_mesh(out);
  EXPECT_TRUE(got.TC.isApprox(in.TC));
  EXPECT_EQ(got.face_tc, in.face_tc);
}

TEST(FramewarpMesh, CleanRefusals) {
  const std::string c = ft::write_text_file(unique_name("c.json"), kDisk);
  const std::string curved = ft::write_text_file(
      unique_name("curved.obj"), "v 0 0 0\nv 1 0 0\nv 1 1 0.5\nv 0 1 0\nf 1 2 3\nf 1 3 4\n");
  ft::Outcome r = run_app("framewarp", curved + " -c " + c + " -o " + unique_name("o.obj"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("framequad"), std::string::npos) << r.err;
  // A constraint outside the mesh's bounding box.
  const std::string far = ft::write_text_file(
      unique_name("far.json"),
      R"({"version": 1, "constraints": [{"point": [500, 24], "radius": 2, "scale": [2, 2]}]})");
  r = run_app("framewarp", kImages + "/plate.obj -c " + far + " -o " + unique_name("o.obj"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bounding box"), std::string::npos) << r.err;
  // A mesh written as an image, a mesh in batch mode, an image-only flag.
  r = run_app("framewarp", kImages + "/plate.obj -c " + c + " -o " + unique_name("o.png"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(".obj, .off or .ply"), std::string::npos) << r.err;
  r = run_app("framewarp", kImages + "/plate.obj " + kImages + "/plate.obj -c " + c + " -o " +
                               unique_name("{stem}.obj"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("batch mode takes images only"), std::string::npos) << r.err;
  r = run_app("framewarp", kImages + "/plate.obj -c " + c + " -o " + unique_name("o.obj") +
                               " --map-out " + unique_name("m.exr"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("is for images"), std::string::npos) << r.err;
  // A mesh's output is its own vertices: no canvas to choose.
  r = run_app("framewarp",
              kImages + "/plate.obj -c " + c + " -o " + unique_name("o.obj") + " --canvas source");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--canvas"), std::string::npos) << r.err;
}

TEST(FramewarpMesh, TextureRenderDrawsTheWarpedMesh) {
  const std::string c = ft::write_text_file(unique_name("c.json"), kDisk);
  const std::string out = unique_name("plate.obj"), pic = unique_name("render.png");
  const ft::Outcome r = run_app("framewarp", kImages + "/plate.obj -c " + c + " -o " + out +
                                                 " --texture " + kImages + "/astronaut.png" +
                                                 " --render " + pic + " -q");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::is_regular_file(out));
  EXPECT_GT(std::filesystem::file_size(pic), 1000u);
}

TEST(FramewarpMesh, TextureRenderRefusals) {
  const std::string c = ft::write_text_file(unique_name("c.json"), kDisk);
  const std::string plate = kImages + "/plate.obj", tex = kImages + "/astronaut.png";
  const std::string o = " -o " + unique_name("o.obj");
  // --render without --texture, --texture without --render: usage errors.
  ft::Outcome r = run_app("framewarp", plate + " -c " + c + o + " --render " + unique_name("r.png"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--render"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--texture"), std::string::npos) << r.err;
  r = run_app("framewarp", plate + " -c " + c + o + " --texture " + tex);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--texture"), std::string::npos) << r.err;
  // An image input: the flags are for meshes.
  r = run_app("framewarp", tex + " -c " + c + " -o " + unique_name("w.png") + " --texture " + tex +
                               " --render " + unique_name("r.png"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("is for mesh inputs"), std::string::npos) << r.err;
  // A texture that does not exist, or is not an image.
  const std::string missing = unique_name("missing.png");
  const std::string pic = unique_name("r.png");
  r = run_app("framewarp", plate + " -c " + c + o + " --texture " + missing + " --render " + pic);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--texture"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(missing), std::string::npos) << r.err;
  const std::string junk = ft::write_text_file(unique_name("junk.png"), "not a png");
  r = run_app("framewarp", plate + " -c " + c + o + " --texture " + junk + " --render " + pic);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(junk), std::string::npos) << r.err;
  // A mesh without vt.
  const std::string plain = ft::write_text_file(
      unique_name("plain.obj"), "v 0 0 0\nv 60 0 0\nv 60 60 0\nv 0 60 0\nf 1 2 3\nf 1 3 4\n");
  r = run_app("framewarp", plain + " -c " + c + o + " --texture " + tex + " --render " + pic);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(plain), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no texture coordinates (vt)"), std::string::npos) << r.err;
  // A picture name that no codec writes; nothing is written.
  r = run_app("framewarp", plate + " -c " + c + o + " --texture " + tex + " --render " +
                               unique_name("r.xyz"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--render"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(pic));
  // Above --max-pixels: the texture (512 x 512), or the picture of the warped plate (the
  // 1.6x disk of plate_face.json grows it to about 612 x 609).
  r = run_app("framewarp", plate + " -c " + c + o + " --texture " + tex + " --render " + pic +
                               " --max-pixels 100000");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--texture"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--max-pixels"), std::string::npos) << r.err;
  r = run_app("framewarp", plate + " -c " + kImages + "/plate_face.json" + o + " --texture " + tex +
                               " --render " + pic + " --max-pixels 300000");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--render: the picture would be"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(pic));
}

/// Fraction of the pixels of an RGB(A) u8 picture in the square of side 2 * half about
/// (x, y) that are dark (the coarse black layer of the hatching).
double ink(const ff::Image& im, int x, int y, int half) {
  int n = 0, dark = 0;
  for (int j = y - half; j < y + half; ++j)
    for (int i = x - half; i < x + half; ++i, ++n) {
      const std::uint8_t* p = &im.data[(static_cast<std::size_t>(j) * im.width + i) * im.channels];
      dark += p[0] < 100 && p[1] < 100 && p[2] < 100;
    }
  return static_cast<double>(dark) / n;
}

TEST(FramewarpMesh, HatchDrawsTheFieldOverTheMeshAndTheWarpedMesh) {
  const std::string c = ft::write_text_file(unique_name("c.json"), kDisk);
  const std::string hatch = unique_name("field.png");
  const std::string warped = hatch.substr(0, hatch.size() - 4) + "_warped.png";
  ft::Outcome r = run_app("framewarp", kImages + "/plate.obj -c " + c + " -o " +
                                           unique_name("o.obj") + " --hatch " + hatch + " -q");
  ASSERT_EQ(r.code, 0) << r.err;
  // The 60 x 60 plate at 900 px on its longer side (15 px per unit), y up.
  const ff::Image field = ff::read_image(hatch);
  ASSERT_EQ(field.width, 900);
  ASSERT_EQ(field.height, 900);
  // The hole (38..50 x 38..50) gets no line; the 1.5x disk about (22, 24) asks smaller cells,
  // so more ink than the unconstrained corner about (52, 8).
  EXPECT_EQ(ink(field, 44 * 15, 900 - 44 * 15, 60), 0.0);
  const double disk = ink(field, 22 * 15, 900 - 24 * 15, 60);
  const double corner = ink(field, 52 * 15, 900 - 8 * 15, 60);
  EXPECT_GT(disk, 1.2 * corner) << disk << " vs " << corner;
  // Over the warped mesh: the grown disk pushed the border out (identity border).
  const ff::Image moved = ff::read_image(warped);
  EXPECT_GT(moved.width, 900);
  EXPECT_GT(moved.height, 900);
  // With --texture, at the texture's resolution (512 px over the plate) over the pictures.
  const std::string pic = unique_name("render.png"), textured = unique_name("tfield.png");
  r = run_app("framewarp", kImages + "/plate.obj -c " + c + " -o " + unique_name("o.obj") +
                               " --texture " + kImages + "/astronaut.png --render " + pic +
                               " --hatch " + textured + " -q");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(ff::read_image(textured).width, 512);
  const ff::Image rendered = ff::read_image(pic);
  const ff::Image over = ff::read_image(textured.substr(0, textured.size() - 4) + "_warped.png");
  EXPECT_EQ(over.width, rendered.width);
  EXPECT_EQ(over.height, rendered.height);
  // A hatch name no codec writes: refused before the solve.
  r = run_app("framewarp", kImages + "/plate.obj -c " + c + " -o " + unique_name("o.obj") +
                               " --hatch " + unique_name("field.xyz"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--hatch"), std::string::npos) << r.err;
}

TEST(FramewarpMesh, RefineSolvesOnARefinedCopyAndKeepsTheFaces) {
  const std::string c = ft::write_text_file(unique_name("c.json"), kDisk);
  const std::string out = unique_name("plate.ply"), stats = unique_name("s.json");
  ft::Outcome r = run_app("framewarp", kImages + "/plate.obj -c " + c + " -o " + out + " --stats " +
                                           stats + " --refine --triangles 4000 -q");
  ASSERT_EQ(r.code, 0) << r.err;
  const ff::PlanarMesh in = ff::read_planar_mesh(kImages + "/plate.obj");
  const ff::PlanarMesh got = ff::read_planar_mesh(out);
  EXPECT_EQ(got.faces, in.faces);
  const auto j = nlohmann::json::parse(ft::read_text_file(stats));
  EXPECT_GT(j["triangles"].get<int>(), 2 * 864);  // more than the plate's own triangles
  EXPECT_EQ(j["flipped_faces"].get<int>(), 0);
  EXPECT_LT(j["constraints"][0]["direction_error"].get<double>(), 0.06);
  // The pin (55, 5) lies inside a face: a vertex of the refinement, not snapped.
  EXPECT_EQ(j["pins"][0]["vertex"].get<int>(), -1);
  EXPECT_LT(j["pins"][0]["snap_distance"].get<double>(), 1e-9);
}

TEST(FramewarpMesh, RefineRefusals) {
  const std::string c = ft::write_text_file(unique_name("c.json"), kDisk);
  const std::string o = " -o " + unique_name("o.obj");
  // Sizing flags without --refine would be ignored; --refine is for meshes.
  ft::Outcome r = run_app("framewarp", kImages + "/plate.obj -c " + c + o + " --triangles 5000");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--refine"), std::string::npos) << r.err;
  r = run_app("framewarp", kImages + "/astronaut.png -c " + c + " -o " + unique_name("w.png") +
                               " --refine");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--refine"), std::string::npos) << r.err;
  // A vertex on no face has no place in the refinement.
  const std::string loose = ft::write_text_file(
      unique_name("loose.obj"),
      "v 0 0 0\nv 60 0 0\nv 60 60 0\nv 0 60 0\nv 30 30 0\nf 1 2 3\nf 1 3 4\n");
  r = run_app("framewarp", loose + " -c " + c + o + " --refine");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(loose), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("vertex 4 is used by no face"), std::string::npos) << r.err;
}

}  // namespace
