#include "framefield/render/hatch_render.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>

#include "framefield/core/error.h"
#include "framefield/core/primitives.h"
#ifdef FRAMEFIELD_HAVE_IMAGEIO
#include "framefield/imageio/png_io.h"
#endif
#include "test_checks.h"

using namespace framefield;
using test::expect_invalid;

namespace {

const std::uint8_t* rgb_at(const Image& img, int x, int y) {
  return img.pixels<std::uint8_t>() + (static_cast<size_t>(y) * img.width + x) * 3;
}

bool is_background(const Image& img, int x, int y, const HatchRenderOptions& o) {
  const std::uint8_t* p = rgb_at(img, x, y);
  return p[0] == o.background[0] && p[1] == o.background[1] && p[2] == o.background[2];
}

/// Writes a picture for a person to look at (build/tests/render_pictures), where the codecs are built.
void save(const Image& img, const std::string& name) {
#ifdef FRAMEFIELD_HAVE_IMAGEIO
  std::filesystem::create_directories("render_pictures");
  write_png("render_pictures/" + name, img);
#else
  (void)img;
  (void)name;
#endif
}

// A box [0, 3] x [0, 1] x [0, 2] moved away from the origin, as a closed mesh
// (an icosphere squashed and shifted).
TriMesh off_centre_box() {
  TriMesh m = make_icosphere(3);
  for (int v = 0; v < m.num_vertices(); ++v) {
    m.V(v, 0) = 10.0 + 3.0 * m.V(v, 0);
    m.V(v, 1) = -4.0 + 1.0 * m.V(v, 1);
    m.V(v, 2) = 2.0 + 2.0 * m.V(v, 2);
  }
  update_geometry(m);
  return m;
}

}  // namespace

TEST(HatchRender, DefaultCameraFramesTheModel) {
  const TriMesh mesh = off_centre_box();
  for (double yaw : {0.0, 30.0, 135.0, -80.0})
    for (double pitch : {-60.0, 0.0, 20.0, 85.0}) {
      HatchRenderOptions o;
      o.width = 200;
      o.yaw_deg = yaw;
      o.pitch_deg = pitch;
      const RenderCamera cam = make_render_camera(mesh, o);
      double xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
      for (int v = 0; v < mesh.num_vertices(); ++v) {
        double depth;
        const Vec2 p = cam.project(mesh.V.row(v).transpose(), &depth);
        EXPECT_GT(depth, 0.0);
        xmin = std::min(xmin, p(0));
        xmax = std::max(xmax, p(0));
        ymin = std::min(ymin, p(1));
        ymax = std::max(ymax, p(1));
      }
      // Inside the picture, and not a speck in its middle.
      EXPECT_GE(xmin, 0.0) << yaw << " " << pitch;
      EXPECT_GE(ymin, 0.0) << yaw << " " << pitch;
      EXPECT_LE(xmax, o.width) << yaw << " " << pitch;
      EXPECT_LE(ymax, o.width) << yaw << " " << pitch;
      EXPECT_GT(std::max(xmax - xmin, ymax - ymin), 0.5 * o.width) << yaw << " " << pitch;
      // The bounding-box centre projects to the picture centre.
      const Vec2 c = cam.project(Vec3(10.0, -4.0, 2.0));
      EXPECT_NEAR(c(0), 100.0, 1e-9);
      EXPECT_NEAR(c(1), 100.0, 1e-9);
    }
}

TEST(HatchRender, SilhouetteCoversTheModelAndLeavesTheBorderEmpty) {
  const TriMesh mesh = off_centre_box();
  HatchRenderOptions o;
  o.width = 160;
  const Image img = render_hatched_mesh(mesh, identity_frame_field(mesh.num_faces()), o);
  ASSERT_EQ(img.width, 160);
  ASSERT_EQ(img.height, 160);
  ASSERT_EQ(img.channels, 3);
  ASSERT_EQ(img.type, PixelType::u8);
  int covered = 0;
  for (int y = 0; y < 160; ++y)
    for (int x = 0; x < 160; ++x) {
      const bool bg = is_background(img, x, y, o);
      covered += bg ? 0 : 1;
      if (x == 0 || y == 0 || x == 159 || y == 159) {
        EXPECT_TRUE(bg) << x << " " << y;
      }
    }
  const double fraction = covered / (160.0 * 160.0);
  EXPECT_GT(fraction, 0.2);
  EXPECT_LT(fraction, 0.9);
  save(img, "render_box.png");
}

TEST(HatchRender, SphereShowsInkOnItsFacesAndBackgroundElsewhere) {
  const TriMesh mesh = make_icosphere(4);
  const FrameField field = identity_frame_field(mesh.num_faces());
  HatchRenderOptions o;
  o.width = 240;
  o.yaw_deg = 0.0;
  o.pitch_deg = 0.0;
  o.background = {40, 60, 200};
  const Image img = render_hatched_mesh(mesh, field, o);
  HatchRenderOptions plain = o;
  plain.draw_hatch = false;
  const Image shaded = render_hatched_mesh(mesh, field, plain);
  save(img, "render_sphere.png");
  save(shaded, "render_sphere_shaded.png");

  // The unit sphere seen from distance d covers a disc of radius focal * tan(asin(1 / d)).
  const RenderCamera cam = make_render_camera(mesh, o);
  const double d = (cam.eye).norm();
  const double r = cam.focal * std::tan(std::asin(1.0 / d));
  int inside = 0, inked = 0, blocks_with_ink = 0, blocks = 0;
  for (int by = 0; by < 12; ++by)
    for (int bx = 0; bx < 12; ++bx) {
      int block_inside = 0, block_ink = 0;
      for (int y = by * 20; y < by * 20 + 20; ++y)
        for (int x = bx * 20; x < bx * 20 + 20; ++x) {
          const double rho = std::hypot(x + 0.5 - 120.0, y + 0.5 - 120.0);
          if (rho > r + 1.5) {
            EXPECT_TRUE(is_background(img, x, y, o)) << "pixel " << x << " " << y;
            continue;
          }
          if (rho > r - 1.5) continue;  // silhouette pixels are blended
          EXPECT_FALSE(is_background(img, x, y, o)) << "pixel " << x << " " << y;
          ++inside;
          ++block_inside;
          // Ink: the colour differs from the shaded surface alone (black ink is darker,
          // the light-blue layer is brighter than the surface in its shadow).
          const std::uint8_t *p = rgb_at(img, x, y), *q = rgb_at(shaded, x, y);
          if (std::abs(p[0] - q[0]) + std::abs(p[1] - q[1]) + std::abs(p[2] - q[2]) > 30) {
            ++inked;
            ++block_ink;
          }
        }
      // Every block well inside the disc shows some hatching.
      if (block_inside == 400) {
        ++blocks;
        blocks_with_ink += block_ink > 0 ? 1 : 0;
      }
    }
  ASSERT_GT(blocks, 20);
  EXPECT_EQ(blocks_with_ink, blocks);
  const double fraction = static_cast<double>(inked) / inside;
  EXPECT_GT(fraction, 0.05);
  EXPECT_LT(fraction, 0.7);
  // Lambert: the lit side is brighter than the side away from the light.
  const std::uint8_t* lit =
      rgb_at(shaded, 120 - static_cast<int>(0.5 * r), 120 - static_cast<int>(0.5 * r));
  const std::uint8_t* dark =
      rgb_at(shaded, 120 + static_cast<int>(0.7 * r), 120 + static_cast<int>(0.7 * r));
  EXPECT_GT(lit[0], dark[0] + 40);
}

TEST(HatchRender, EqualInputGivesEqualPictures) {
  const TriMesh mesh = make_torus(24, 12);
  const FrameField field = identity_frame_field(mesh.num_faces());
  HatchRenderOptions o;
  o.width = 128;
  const Image a = render_hatched_mesh(mesh, field, o);
  const Image b = render_hatched_mesh(mesh, field, o);
  EXPECT_EQ(a.data, b.data);
  o.hatch.seed = 7;
  const Image c = render_hatched_mesh(mesh, field, o);
  EXPECT_NE(a.data, c.data);  // the seed reaches the strokes
}

TEST(HatchRender, BadInputThrowsNamingTheArgument) {
  const TriMesh mesh = make_icosphere(2);
  const FrameField field = identity_frame_field(mesh.num_faces());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto with = [&](auto change) {
    HatchRenderOptions o;
    o.width = 32;
    change(o);
    return [o, &mesh, &field] { render_hatched_mesh(mesh, field, o); };
  };
  expect_invalid(with([](HatchRenderOptions& o) { o.width = 8; }), "options.width");
  expect_invalid(with([](HatchRenderOptions& o) { o.width = 20000; }), "options.width");
  expect_invalid(with([&](HatchRenderOptions& o) { o.yaw_deg = nan; }), "options.yaw_deg");
  expect_invalid(with([](HatchRenderOptions& o) { o.pitch_deg = 90.0; }), "options.pitch_deg");
  expect_invalid(with([&](HatchRenderOptions& o) { o.pitch_deg = nan; }), "options.pitch_deg");
  expect_invalid(with([](HatchRenderOptions& o) { o.distance = -1.0; }), "options.distance");
  expect_invalid(with([](HatchRenderOptions& o) { o.distance = 0.5; }), "options.distance");
  expect_invalid(with([](HatchRenderOptions& o) { o.fov_deg = 0.0; }), "options.fov_deg");
  expect_invalid(with([](HatchRenderOptions& o) { o.margin = 0.5; }), "options.margin");
  expect_invalid(with([](HatchRenderOptions& o) { o.supersampling = 0; }), "options.supersampling");
  expect_invalid(with([](HatchRenderOptions& o) { o.light = {0.0, 0.0, 0.0}; }), "options.light");
  expect_invalid(with([&](HatchRenderOptions& o) { o.ambient = nan; }), "options.ambient");
  expect_invalid(with([](HatchRenderOptions& o) { o.hatch.spacing = 0.0; }), "spacing");
  expect_invalid(with([&](HatchRenderOptions& o) { o.hatch.thick_width = nan; }), "thick_width");

  HatchRenderOptions o;
  o.width = 32;
  expect_invalid([&] { render_hatched_mesh(mesh, identity_frame_field(5), o); }, "field");
  FrameField nan_field = field;
  nan_field.W(3, 0) = nan;
  expect_invalid([&] { render_hatched_mesh(mesh, nan_field, o); }, "face 3");
  FrameField not_spd = field;
  not_spd.W.row(4) << 1.0, 2.0, 1.0;
  expect_invalid([&] { render_hatched_mesh(mesh, not_spd, o); }, "face 4");
  TriMesh nan_mesh = mesh;
  nan_mesh.V(6, 1) = nan;
  expect_invalid([&] { render_hatched_mesh(nan_mesh, field, o); }, "vertex 6");
  TriMesh stale = mesh;
  stale.N.resize(3, 3);
  expect_invalid([&] { render_hatched_mesh(stale, field, o); }, "mesh");
  expect_invalid([&] { render_hatched_mesh(TriMesh(), FrameField(), o); }, "mesh");
}
