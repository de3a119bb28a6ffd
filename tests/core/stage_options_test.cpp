// The validate() of the options of the render, field sources, mesh and image readers,
// parametrisation, quad extraction and remeshing stages: each field refused out of its
// range with a message naming it, and each library entry calling validate() first.
#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <limits>
#include <string>

#include "framefield/core/error.h"
#include "framefield/core/mesh_io.h"
#include "framefield/core/primitives.h"
#include "framefield/field/constraint_sources.h"
#include "framefield/field/curvature_field.h"
#include "framefield/field/deformed_cross_field.h"
#include "framefield/imageio/image_io.h"
#include "framefield/param/integer_grid_map.h"
#include "framefield/param/uv_untangle.h"
#include "framefield/quad/extract_quads.h"
#include "framefield/render/hatch.h"
#include "framefield/render/hatch_render.h"
#include "framefield/render/stroke_texture.h"
#include "framefield/surface/quad_metrics.h"
#include "framefield/surface/surface_pipeline.h"
#include "framefield/surface/surface_remesh.h"
#include "option_test_util.h"

using namespace framefield;
using test::refused;
using test::refused_field;

namespace {

const double kNan = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

}  // namespace

TEST(StageOptions, HatchOptionsRanges) {
  const HatchOptions h;
  EXPECT_NO_THROW(h.validate());
  EXPECT_NO_THROW(default_surface_hatch_options().validate());
  using O = HatchOptions;
  EXPECT_EQ(refused(h, [](O& o) { o.spacing = 0.0; }), "spacing");
  EXPECT_EQ(refused(h, [](O& o) { o.spacing = kInf; }), "spacing");
  EXPECT_EQ(refused(h, [](O& o) { o.fine_ratio = 1.0; }), "(none)");
  EXPECT_EQ(refused(h, [](O& o) { o.fine_ratio = 0.0; }), "fine_ratio");
  EXPECT_EQ(refused(h, [](O& o) { o.fine_ratio = 1.01; }), "fine_ratio");
  EXPECT_EQ(refused(h, [](O& o) { o.thick_width = -1.0; }), "thick_width");
  EXPECT_EQ(refused(h, [](O& o) { o.thin_width = kNan; }), "thin_width");
  EXPECT_EQ(refused(h, [](O& o) { o.style = static_cast<HatchStyle>(2); }), "style");
  EXPECT_EQ(refused(h, [](O& o) { o.stroke_length = 8.0; }), "(none)");
  EXPECT_EQ(refused(h, [](O& o) { o.stroke_length = 8.01; }), "stroke_length");
  EXPECT_EQ(refused(h, [](O& o) { o.stroke_length = 0.0; }), "stroke_length");
  EXPECT_EQ(refused(h, [](O& o) { o.threads = 0; }), "(none)");
  EXPECT_EQ(refused(h, [](O& o) { o.threads = -1; }), "threads");
}

TEST(StageOptions, HatchRenderOptionsRangesAndTheNestedHatch) {
  const HatchRenderOptions r;
  EXPECT_NO_THROW(r.validate());
  using O = HatchRenderOptions;
  EXPECT_EQ(refused(r, [](O& o) { o.width = 16; }), "(none)");
  EXPECT_EQ(refused(r, [](O& o) { o.width = 15; }), "width");
  EXPECT_EQ(refused(r, [](O& o) { o.width = 16385; }), "width");
  EXPECT_EQ(refused(r, [](O& o) { o.yaw_deg = 400.0; }), "(none)");
  EXPECT_EQ(refused(r, [](O& o) { o.yaw_deg = kInf; }), "yaw_deg");
  EXPECT_EQ(refused(r, [](O& o) { o.pitch_deg = 89.9; }), "(none)");
  EXPECT_EQ(refused(r, [](O& o) { o.pitch_deg = -90.0; }), "pitch_deg");
  EXPECT_EQ(refused(r, [](O& o) { o.distance = 0.0; }), "(none)");
  EXPECT_EQ(refused(r, [](O& o) { o.distance = -1.0; }), "distance");
  EXPECT_EQ(refused(r, [](O& o) { o.fov_deg = 0.5; }), "fov_deg");
  EXPECT_EQ(refused(r, [](O& o) { o.fov_deg = 121.0; }), "fov_deg");
  EXPECT_EQ(refused(r, [](O& o) { o.margin = 0.41; }), "margin");
  EXPECT_EQ(refused(r, [](O& o) { o.supersampling = 9; }), "supersampling");
  EXPECT_EQ(refused(r, [](O& o) { o.light = {0.0, 0.0, 0.0}; }), "light");
  EXPECT_EQ(refused(r, [](O& o) { o.light = {kNan, 1.0, 0.0}; }), "light");
  EXPECT_EQ(refused(r, [](O& o) { o.ambient = 1.5; }), "ambient");
  EXPECT_EQ(refused(r, [](O& o) { o.hatch.spacing = 0.0; }), "hatch.spacing");
  EXPECT_EQ(refused(r, [](O& o) { o.hatch.threads = -2; }), "hatch.threads");
}

TEST(StageOptions, StrokeTextureOptionsRanges) {
  const StrokeTextureOptions t;
  EXPECT_NO_THROW(t.validate());
  using O = StrokeTextureOptions;
  EXPECT_EQ(refused(t, [](O& o) { o.tile = 0; }), "tile");
  EXPECT_EQ(refused(t, [](O& o) { o.tile = 257; }), "tile");
  EXPECT_EQ(refused(t, [](O& o) { o.length = 16.0; }), "(none)");
  EXPECT_EQ(refused(t, [](O& o) { o.length = 16.5; }), "length");  // > tile
  EXPECT_EQ(refused(t, [](O& o) { o.length = 0.0; }), "length");
  EXPECT_EQ(refused(t, [](O& o) { o.length_jitter = 0.0; }), "(none)");
  EXPECT_EQ(refused(t, [](O& o) { o.length_jitter = 1.0; }), "length_jitter");
  EXPECT_EQ(refused(t, [](O& o) { o.angle_jitter_deg = 46.0; }), "angle_jitter_deg");
  EXPECT_EQ(refused(t, [](O& o) { o.max_failures = 0; }), "max_failures");
}

TEST(StageOptions, ConstraintSourceOptionsRanges) {
  const CurvatureConstraintOptions c;
  EXPECT_NO_THROW(c.validate());
  using C = CurvatureConstraintOptions;
  EXPECT_EQ(refused(c, [](C& o) { o.anisotropy = 1.0; }), "(none)");
  EXPECT_EQ(refused(c, [](C& o) { o.anisotropy = 1.1; }), "anisotropy");
  EXPECT_EQ(refused(c, [](C& o) { o.anisotropy = kNan; }), "anisotropy");
  EXPECT_EQ(refused(c, [](C& o) { o.min_curvature = -1.0; }), "min_curvature");
  EXPECT_EQ(refused(c, [](C& o) { o.min_length = 0.0; }), "min_length");
  EXPECT_EQ(refused(c, [](C& o) { o.max_length = o.min_length; }), "(none)");
  EXPECT_EQ(refused(c, [](C& o) { o.max_length = 0.5 * o.min_length; }), "max_length");
  EXPECT_EQ(refused(c, [](C& o) { o.max_length = kInf; }), "max_length");
  EXPECT_EQ(refused(c, [](C& o) { o.smoothing = -1; }), "smoothing");
  EXPECT_EQ(refused(c, [](C& o) { o.curvature_radius = 1.5; }), "curvature_radius");
  EXPECT_EQ(refused(c, [](C& o) { o.alignment_length = 0.0; }), "alignment_length");
  EXPECT_EQ(refused(c, [](C& o) { o.confident_anisotropy = 0.0; }), "confident_anisotropy");

  const QuadConstraintOptions q;
  EXPECT_NO_THROW(q.validate());
  using Q = QuadConstraintOptions;
  EXPECT_EQ(refused(q, [](Q& o) { o.max_distance = 0.0; }), "max_distance");
  EXPECT_EQ(refused(q, [](Q& o) { o.max_distance = kNan; }), "max_distance");
  EXPECT_EQ(refused(q, [](Q& o) { o.min_normal_dot = -1.0; }), "(none)");
  EXPECT_EQ(refused(q, [](Q& o) { o.min_normal_dot = 1.0; }), "min_normal_dot");
}

TEST(StageOptions, ReaderOptionsRanges) {
  const MeshReadOptions m;
  EXPECT_NO_THROW(m.validate());
  EXPECT_EQ(refused(m, [](MeshReadOptions& o) { o.polygons = static_cast<PolygonMode>(2); }),
            "polygons");
  EXPECT_EQ(refused(m, [](MeshReadOptions& o) { o.components = static_cast<ComponentMode>(3); }),
            "components");

  const ImageReadOptions i;
  EXPECT_NO_THROW(i.validate());
  using I = ImageReadOptions;
  EXPECT_EQ(refused(i, [](I& o) { o.max_pixels = 1; }), "(none)");
  EXPECT_EQ(refused(i, [](I& o) { o.max_pixels = std::numeric_limits<std::int64_t>::max(); }),
            "(none)");
  EXPECT_EQ(refused(i, [](I& o) { o.max_pixels = 0; }), "max_pixels");
  EXPECT_EQ(refused(i, [](I& o) { o.max_pixels = -1; }), "max_pixels");
}

TEST(StageOptions, QuadStageOptionsRanges) {
  const IntegerGridOptions g;
  EXPECT_NO_THROW(g.validate());
  using G = IntegerGridOptions;
  EXPECT_EQ(refused(g, [](G& o) { o.stiffening_rounds = 100; }), "(none)");
  EXPECT_EQ(refused(g, [](G& o) { o.stiffening_rounds = 101; }), "stiffening_rounds");
  EXPECT_EQ(refused(g, [](G& o) { o.stiffening_threshold = 0.0; }), "stiffening_threshold");
  EXPECT_EQ(refused(g, [](G& o) { o.stiffening_threshold = 2e6; }), "stiffening_threshold");
  EXPECT_EQ(refused(g, [](G& o) { o.singular_fan_weight = 1.0; }), "(none)");
  EXPECT_EQ(refused(g, [](G& o) { o.singular_fan_weight = 0.5; }), "singular_fan_weight");

  const QuadExtractionOptions x;
  EXPECT_NO_THROW(x.validate());
  using X = QuadExtractionOptions;
  EXPECT_EQ(refused(x, [](X& o) { o.seam_tolerance = 0.0; }), "seam_tolerance");
  EXPECT_EQ(refused(x, [](X& o) { o.seam_tolerance = 0.25; }), "seam_tolerance");
  EXPECT_EQ(refused(x, [](X& o) { o.boundary_corner_degrees = 180.0; }), "(none)");
  EXPECT_EQ(refused(x, [](X& o) { o.boundary_corner_degrees = -1.0; }), "boundary_corner_degrees");
  EXPECT_EQ(refused(x, [](X& o) { o.max_grid_points = 0; }), "max_grid_points");

  const RemeshOptions r;
  EXPECT_NO_THROW(r.validate());
  using R = RemeshOptions;
  EXPECT_EQ(refused(r, [](R& o) { o.target_quads = 1.0; }), "(none)");
  EXPECT_EQ(refused(r, [](R& o) { o.target_quads = 0.5; }), "target_quads");
  EXPECT_EQ(refused(r, [](R& o) { o.target_quads = 2e8; }), "target_quads");
  EXPECT_EQ(refused(r, [](R& o) { o.target_quads = kNan; }), "target_quads");
  EXPECT_EQ(refused(r, [](R& o) { o.edge_length = -1.0; }), "edge_length");
  EXPECT_EQ(refused(r,
                    [](R& o) {
                      o.target_quads = 100.0;
                      o.edge_length = 0.1;
                    }),
            "edge_length");
  EXPECT_EQ(refused(r, [](R& o) { o.cross.weights = static_cast<FaceWeights>(2); }),
            "cross.weights");
  EXPECT_EQ(refused(r, [](R& o) { o.grid.stiffening_rounds = -1; }), "grid.stiffening_rounds");
  EXPECT_EQ(refused(r, [](R& o) { o.extraction.seam_tolerance = 1.0; }),
            "extraction.seam_tolerance");
}

TEST(StageOptions, TheLibraryValidatesAtEntry) {
  const TriMesh m = make_grid(3, 3, 8.0, 8.0);
  const FrameField field = identity_frame_field(m.num_faces());

  HatchOptions h;
  h.thin_width = 0.0;
  const Image background(8, 8, 3, PixelType::u8);
  EXPECT_EQ(refused_field([&] { hatch_image(background, m, field, h); }), "thin_width");
  StrokeTextureOptions t;
  t.tile = 0;
  EXPECT_EQ(refused_field([&] { StrokeTexture{t}; }), "tile");

  HatchRenderOptions r;
  r.supersampling = 0;
  EXPECT_EQ(refused_field([&] { render_hatched_mesh(m, field, r); }), "supersampling");
  r = HatchRenderOptions();
  r.hatch.fine_ratio = 2.0;
  EXPECT_EQ(refused_field([&] { make_render_camera(m, r); }), "hatch.fine_ratio");

  SurfaceOptions s;
  s.render.width = 8;
  FrameConstraints one;
  one.faces = {0};
  one.frames = {Mat2::Identity()};
  EXPECT_EQ(refused_field([&] { solve_surface(m, one, s); }), "render.width");

  CurvatureConstraintOptions c;
  c.smoothing = -1;
  EXPECT_EQ(refused_field([&] { curvature_constraints(m, c); }), "smoothing");
  EXPECT_EQ(refused_field([&] { curvature_frame_field(m, c); }), "smoothing");
  QuadConstraintOptions q;
  q.min_normal_dot = 2.0;
  EXPECT_EQ(refused_field([&] { quad_constraints(m, {}, q); }), "min_normal_dot");

  MeshReadOptions mo;
  mo.components = static_cast<ComponentMode>(9);
  // Refused before the file is opened: the path does not exist.
  EXPECT_EQ(refused_field([&] { read_mesh("no_such_mesh.obj", mo); }), "components");
  EXPECT_EQ(refused_field([&] { read_mesh_data("no_such_mesh.obj", mo); }), "components");
  ImageReadOptions io;
  io.max_pixels = 0;
  EXPECT_EQ(refused_field([&] { read_image("no_such_image.png", io); }), "max_pixels");
  EXPECT_EQ(refused_field([&] { read_warp_map("no_such_map.exr", io); }), "max_pixels");

  MatXd dir(m.num_faces(), 3);
  dir.rowwise() = Vec3(1.0, 0.0, 0.0).transpose();
  IntegerGridOptions g;
  g.singular_fan_weight = kNan;
  EXPECT_EQ(refused_field([&] { integer_grid_map(m, dir, 1.0, g); }), "singular_fan_weight");
  QuadExtractionOptions x;
  x.max_grid_points = 0;
  EXPECT_EQ(refused_field([&] { extract_quads(m, MatXd::Zero(3 * m.num_faces(), 2), x); }),
            "max_grid_points");
  RemeshOptions rm;
  rm.extraction.boundary_corner_degrees = 200.0;
  EXPECT_EQ(refused_field([&] { remesh_surface(SurfaceSolution{}, rm); }),
            "extraction.boundary_corner_degrees");
}

TEST(StageOptions, DeformedCrossUntangleAndQuadMetricOptionsRanges) {
  EXPECT_NO_THROW(DeformedCrossOptions{}.validate());
  EXPECT_EQ(refused(DeformedCrossOptions{},
                    [](DeformedCrossOptions& o) { o.weights = static_cast<FaceWeights>(7); }),
            "weights");
  const UntangleOptions u;
  EXPECT_NO_THROW(u.validate());
  using U = UntangleOptions;
  EXPECT_EQ(refused(u, [](U& o) { o.rings = 0; }), "rings");
  EXPECT_EQ(refused(u, [](U& o) { o.rings = 8; }), "(none)");  // = max_rings
  EXPECT_EQ(refused(u, [](U& o) { o.max_rings = 1; }), "max_rings");  // below rings
  EXPECT_EQ(refused(u, [](U& o) { o.max_eps_steps = 0; }), "max_eps_steps");
  EXPECT_EQ(refused(u, [](U& o) { o.sweeps = 0; }), "sweeps");
  EXPECT_EQ(refused(u, [](U& o) { o.fit = 0.0; }), "fit");
  EXPECT_EQ(refused(u, [](U& o) { o.fit = kNan; }), "fit");
  EXPECT_EQ(refused(u, [](U& o) { o.min_det = 1.0; }), "(none)");
  EXPECT_EQ(refused(u, [](U& o) { o.min_det = 0.0; }), "min_det");
  EXPECT_EQ(refused(u, [](U& o) { o.min_det = kInf; }), "min_det");
  using Q = QuadMetricOptions;
  EXPECT_EQ(refused(Q{}, [](Q& o) { o.hausdorff_samples = 1; }), "(none)");
  EXPECT_EQ(refused(Q{}, [](Q& o) { o.hausdorff_samples = 0; }), "hausdorff_samples");
}
