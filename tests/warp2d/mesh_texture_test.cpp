// Drawing a warped planar mesh textured by its vt (warp2d/mesh_texture.h): the unwarped
// mesh reproduces its texture, an identity warp draws what the unwarped mesh draws, a
// 1.5x disk enlarges the texture's disk, and meshes without vt are refused by name.

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "framefield/core/error.h"
#include "framefield/warp2d/mesh_texture.h"
#include "framefield/warp2d/mesh_warp.h"
#include "plate_mesh.h"

namespace ff = framefield;
using framefield::test::add_position_texture;
using framefield::test::disk_json;
using framefield::test::grid_plate;

namespace {

/// A 200 x 200 RGB texture: a smooth colour pattern with a red disk of radius `r` px
/// at pixel (cx, cy) (pixel centres at + 0.5).
ff::Image pattern_texture(double cx = 100.0, double cy = 100.0, double r = 30.0) {
  ff::Image t(200, 200, 3, ff::PixelType::u8);
  for (std::int64_t y = 0; y < t.height; ++y)
    for (std::int64_t x = 0; x < t.width; ++x) {
      std::uint8_t* p = &t.data[(y * t.width + x) * 3];
      const double dx = x + 0.5 - cx, dy = y + 0.5 - cy;
      if (dx * dx + dy * dy <= r * r) {
        p[0] = 255, p[1] = 0, p[2] = 0;
      } else {
        p[0] = static_cast<std::uint8_t>((x * 7 + y * 3) % 200);
        p[1] = static_cast<std::uint8_t>(40 + (x * 5) % 180);
        p[2] = static_cast<std::uint8_t>(30 + (y * 11) % 190);
      }
    }
  return t;
}

/// Pixels of an RGBA u8 picture that are red (the disk) and opaque.
int red_pixels(const ff::Image& im) {
  int n = 0;
  for (std::size_t i = 0; i < im.pixel_count(); ++i) {
    const std::uint8_t* p = &im.data[i * im.channels];
    if (p[0] > 200 && p[1] < 60 && p[2] < 60 && (im.channels < 4 || p[3] > 128)) ++n;
  }
  return n;
}

TEST(MeshTexture, UnwarpedPlateReproducesItsTextureExactly) {
  ff::PlanarMesh m = grid_plate(20, 100.0, true);
  add_position_texture(m);
  const ff::Image tex = pattern_texture();
  const double scale = ff::texel_scale(m, tex.width, tex.height);
  EXPECT_NEAR(scale, 2.0, 1e-12);  // 200 px over 100 mesh units
  const ff::TextureView view = ff::texture_view(m, scale);
  EXPECT_EQ(view.width, 200);
  EXPECT_EQ(view.height, 200);
  const ff::Image out = ff::render_textured_mesh(m, tex, view);
  ASSERT_EQ(out.channels, 4);
  ASSERT_EQ(out.type, ff::PixelType::u8);
  for (std::size_t i = 0; i < out.pixel_count(); ++i) {
    ASSERT_EQ(out.data[i * 4 + 3], 255) << "pixel " << i;
    for (int c = 0; c < 3; ++c) ASSERT_EQ(out.data[i * 4 + c], tex.data[i * 3 + c]) << "pixel " << i;
  }
}

TEST(MeshTexture, IdentityConstraintsDrawWhatTheUnwarpedMeshDraws) {
  const double hole[4] = {60.0, 60.0, 80.0, 80.0};
  ff::PlanarMesh m = grid_plate(20, 100.0, true, 0.0, 0.0, hole);
  add_position_texture(m);
  const ff::Image tex = pattern_texture();
  const ff::ConstraintSet c = ff::parse_mesh_constraints(disk_json(40, 40, 15, 1.0, "identity"),
                                                         "id.json", ff::mesh_domain(m));
  const ff::MeshWarpSolution s = ff::solve_mesh_warp(m, c);
  const double scale = ff::texel_scale(m, tex.width, tex.height);
  const ff::TextureView before = ff::texture_view(m, scale);
  const ff::TextureView after = ff::texture_view(s.deformed, scale);
  ASSERT_EQ(after.width, before.width);
  ASSERT_EQ(after.height, before.height);
  const ff::Image a = ff::render_textured_mesh(m, tex, before);
  const ff::Image b = ff::render_textured_mesh(s.deformed, tex, after);
  ASSERT_EQ(a.data.size(), b.data.size());
  int worst = 0;
  for (std::size_t i = 0; i < a.data.size(); ++i) worst = std::max(worst, std::abs(a.data[i] - b.data[i]));
  EXPECT_LE(worst, 1);
  // The hole is transparent: 20 x 20 mesh units = 40 x 40 px.
  int clear = 0;
  for (std::size_t i = 0; i < b.pixel_count(); ++i) clear += b.data[i * 4 + 3] == 0;
  EXPECT_EQ(clear, 40 * 40);
}

TEST(MeshTexture, ADiskMagnifiedOneAndAHalfTimesEnlargesTheTexturedDisk) {
  ff::PlanarMesh m = grid_plate(40, 100.0, false);
  add_position_texture(m);
  // The texture's red disk covers the constrained disk: radius 15 mesh units = 30 px.
  const ff::Image tex = pattern_texture(100.0, 100.0, 30.0);
  const ff::ConstraintSet c = ff::parse_mesh_constraints(disk_json(50, 50, 18, 1.5, "identity"),
                                                         "c.json", ff::mesh_domain(m));
  const ff::MeshWarpSolution s = ff::solve_mesh_warp(m, c);
  const double scale = ff::texel_scale(m, tex.width, tex.height);
  const ff::Image before = ff::render_textured_mesh(m, tex, ff::texture_view(m, scale));
  const ff::Image after = ff::render_textured_mesh(s.deformed, tex, ff::texture_view(s.deformed, scale));
  const double ratio = static_cast<double>(red_pixels(after)) / red_pixels(before);
  std::printf("red pixels: %d before, %d after, ratio %.3f\n", red_pixels(before), red_pixels(after),
              ratio);
  // Area grows with the square of the stretch: 2.25 within the 6% stretch promise.
  EXPECT_GT(ratio, 1.5 * 1.5 * 0.94 * 0.94) << ratio;
  EXPECT_LT(ratio, 1.5 * 1.5 * 1.06 * 1.06) << ratio;
}

TEST(MeshTexture, AMeshWithoutTextureCoordinatesIsRefusedByName) {
  ff::PlanarMesh m = grid_plate(4, 10.0, false);
  m.source = "plain.obj";
  const ff::Image tex = pattern_texture();
  try {
    ff::texel_scale(m, tex.width, tex.height);
    FAIL() << "a mesh without vt was accepted";
  } catch (const ff::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("plain.obj"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no texture coordinates (vt)"), std::string::npos)
        << e.what();
  }
  add_position_texture(m);
  m.face_tc[3].clear();  // one face without them
  try {
    ff::render_textured_mesh(m, tex, ff::TextureView{0.0, 10.0, 1.0, 10, 10});
    FAIL() << "a face without vt was accepted";
  } catch (const ff::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("plain.obj: face 3"), std::string::npos) << e.what();
  }
  add_position_texture(m);
  m.face_tc[1][2] = 999;
  EXPECT_THROW(ff::check_texture_coordinates(m), ff::InvalidInput);
  // Every corner at one texture point: the texture has no scale on the mesh.
  add_position_texture(m);
  m.TC.setConstant(0.5);
  EXPECT_THROW(ff::texel_scale(m, tex.width, tex.height), ff::InvalidInput);
  EXPECT_THROW(ff::texel_scale(m, 0, 10), ff::InvalidInput);
  EXPECT_THROW(ff::texture_view(m, 0.0), ff::InvalidInput);
  EXPECT_THROW(ff::texture_view(m, 1e300), ff::InvalidInput);
}

}  // namespace
