// The surface pipeline as a library call: it is the composition of the stages it runs
// (bit for bit), reproduces framequad's figures on bumpy_cube, reports its stages in
// order, writes its files and --stats, and refuses bad input with one clear error.

#include "framefield/surface/surface_pipeline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "framefield/core/error.h"
#include "framefield/core/primitives.h"
#include "framefield/field/constraint_sources.h"
#include "framefield/render/deformed_hatch.h"
#include "test_checks.h"
#include "test_files.h"

using namespace framefield;
using test::expect_invalid;
using StageRecord = test::StageRecorder;

namespace {

const std::string kMeshes = std::string(FRAMEFIELD_SOURCE_DIR) + "/meshes";

/// An ellipsoid-like closed mesh (a stretched icosphere) with a few anisotropic and
/// skewed constraints far apart, so the field turns and the deformation has work to do.
TriMesh test_mesh() {
  TriMesh m = make_icosphere(3);
  m.V.col(0) *= 1.6;
  update_geometry(m);
  return m;
}

FrameConstraints test_constraints(const TriMesh& m) {
  FrameConstraints c;
  const int n = m.num_faces();
  for (int k = 0; k < 4; ++k) {
    const double a = 0.4 * k;
    Mat2 frame;
    frame << (1.0 + 0.5 * k) * std::cos(a), -0.3 * std::sin(a), (1.0 + 0.5 * k) * std::sin(a),
        0.8 * std::cos(a) + 0.2;
    c.faces.push_back(k * n / 4);
    c.frames.push_back(0.05 * frame);
  }
  return c;
}

SurfaceOptions quick_options() {
  SurfaceOptions o;
  o.deform.max_iterations = 30;
  o.render.width = 64;
  o.render.supersampling = 1;
  return o;
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

}  // namespace

TEST(SolveSurface, IsTheCompositionOfItsStagesBitForBit) {
  const TriMesh m = test_mesh();
  const FrameConstraints c = test_constraints(m);
  const SurfaceOptions o = quick_options();
  const SurfaceSolution s = solve_surface(m, c, o);

  const FrameField field = interpolate_frame_field(m, c, o.interpolation);
  const DeformResult d = deform_to_frame_field(m, field, c.faces, {}, o.deform);
  EXPECT_EQ(s.field.theta, field.theta);
  EXPECT_EQ(s.field.W, field.W);
  EXPECT_EQ(s.deformation.V, d.V);
  EXPECT_EQ(s.deformation.E_d, d.E_d);
  EXPECT_EQ(s.deformation.iterations, d.iterations);
  EXPECT_EQ(s.deformation.flipped_triangles, d.flipped_triangles);
  EXPECT_EQ(s.mesh.F, m.F);
  EXPECT_EQ(s.mesh.V, m.V);
  EXPECT_EQ(s.constraints.faces, c.faces);

  const Singularities sing = cross_field_singularities(m, field.theta);
  EXPECT_EQ(s.singularities.index, sing.index);
  EXPECT_EQ(s.euler_characteristic, 2);
  EXPECT_EQ(s.boundary_loops, 0);
  EXPECT_DOUBLE_EQ(s.singularities.index_sum, 2.0);  // closed genus-0 mesh
  EXPECT_GT(s.deformation.E_d, 0.0);                  // the field is not a cross field
  EXPECT_GT(s.timings.interpolate, 0.0);
  EXPECT_GT(s.timings.deform, 0.0);
  EXPECT_EQ(s.timings.hatch, 0.0);  // no picture drawn yet
}

TEST(SolveSurface, ReproducesFramequadOnBumpyCube) {
  // framequad --field-only with the reference constraints, before the pipeline moved
  // into the library: E_d 0.022514289600578503, 0 flipped, 24 + 16 singularities.
  MeshReport report;
  const TriMesh m = read_mesh(kMeshes + "/bumpy_cube.off", {}, &report);
  const FrameConstraints c =
      read_face_constraints_text(kMeshes + "/bumpy_cube_frame_constraints.txt", m);
  const SurfaceSolution s = solve_surface(m, c);
  EXPECT_EQ(m.num_faces(), 39936);
  EXPECT_EQ(s.constraints.faces.size(), 22224u);
  EXPECT_NEAR(s.deformation.E_d, 0.022514289600578503, 1e-9);
  EXPECT_EQ(s.deformation.flipped_triangles, 0);
  EXPECT_EQ(s.deformation.folded_edges, 0);
  EXPECT_EQ(s.deformation.status, DeformStatus::converged);
  EXPECT_EQ(s.singularities.positive, 24);
  EXPECT_EQ(s.singularities.negative, 16);
  EXPECT_EQ(s.singularities.index_sum, 2.0);
  EXPECT_EQ(s.euler_characteristic, 2);
}

TEST(SolveSurface, ReportsItsStagesInOrder) {
  const TriMesh m = test_mesh();
  StageRecord log;
  SurfaceOptions o = quick_options();
  o.progress = &StageRecord::callback;
  o.progress_user = &log;
  SurfaceSolution s = solve_surface(m, test_constraints(m), o);
  render_surface_hatching(s, o.render, o.progress, o.progress_user);

  // Stage boundaries: every stage opens with 0 and closes with 1, in pipeline order.
  std::vector<std::pair<std::string, double>> bounds;
  int deform_steps = 0;
  for (const auto& call : log.calls) {
    if (call.second == 0.0 || call.second == 1.0)
      bounds.push_back(call);
    else {
      EXPECT_EQ(call.first, "deform");
      EXPECT_GT(call.second, 0.0);
      EXPECT_LT(call.second, 1.0);
      ++deform_steps;
    }
  }
  const std::vector<std::pair<std::string, double>> want = {
      {"interpolate", 0.0}, {"interpolate", 1.0}, {"deform", 0.0},
      {"deform", 1.0},      {"hatch", 0.0},       {"hatch", 1.0}};
  EXPECT_EQ(bounds, want);
  EXPECT_GT(deform_steps, 0);  // the deformation reports its iterations through it
  // Fractions within the deformation never go back.
  double last = 0.0;
  for (const auto& call : log.calls)
    if (call.first == "deform") {
      EXPECT_GE(call.second, last);
      last = call.second;
    }

  // A callback of the deformation's own takes its iterations; the stages stay here.
  StageRecord own;
  o.deform.progress = &StageRecord::callback;
  o.deform.progress_user = &own;
  log.calls.clear();
  solve_surface(m, test_constraints(m), o);
  EXPECT_EQ(log.calls.size(), 4u);
  EXPECT_FALSE(own.calls.empty());
  for (const auto& call : own.calls) EXPECT_EQ(call.first, "deform");
}

TEST(SolveSurface, PicturesAreTheHatchingOfTheFieldAndOfTheDeformation) {
  const TriMesh m = test_mesh();
  SurfaceOptions o = quick_options();
  SurfaceSolution s = solve_surface(m, test_constraints(m), o);
  const SurfacePictures p = render_surface_hatching(s, o.render);
  EXPECT_GT(s.timings.hatch, 0.0);
  const Image field = render_hatched_mesh(m, s.field, o.render);
  const Image deformed = render_hatched_deformation(m, s.deformation.V, s.field, o.render);
  ASSERT_EQ(p.field.width, 64);
  EXPECT_EQ(p.field.data, field.data);
  EXPECT_EQ(p.deformed.data, deformed.data);
  EXPECT_NE(p.field.data, p.deformed.data);
}

TEST(SolveSurface, StatsHoldTheSolutionsFigures) {
  const TriMesh m = test_mesh();
  SurfaceSolution s = solve_surface(m, test_constraints(m), quick_options());
  s.timings.hatch = 0.25;
  MeshReport report;
  report.num_unused_vertices_removed = 3;
  report.num_polygons_split = 5;
  report.num_components_dropped = 1;
  const std::string path = (test::scratch_folder() / "stats.json").string();
  write_surface_stats(path, s, report);
  const nlohmann::json j = read_json(path);
  EXPECT_EQ(j["faces"], m.num_faces());
  EXPECT_EQ(j["vertices"], m.num_vertices());
  EXPECT_EQ(j["constrained_faces"], 4);
  EXPECT_EQ(j["E_d"].get<double>(), s.deformation.E_d);
  EXPECT_EQ(j["flipped_triangles"], s.deformation.flipped_triangles);
  EXPECT_EQ(j["iterations"], s.deformation.iterations);
  EXPECT_EQ(j["converged"], s.deformation.converged);
  EXPECT_EQ(j["status"], to_string(s.deformation.status));
  EXPECT_EQ(j["folded_edges"], s.deformation.folded_edges);
  EXPECT_EQ(j["refactorisations"], s.deformation.refactorisations);
  EXPECT_EQ(j["singularities"]["positive"], s.singularities.positive);
  EXPECT_EQ(j["singularities"]["negative"], s.singularities.negative);
  EXPECT_EQ(j["singularities"]["index_sum"].get<double>(), 2.0);
  EXPECT_EQ(j["euler_characteristic"], 2);
  EXPECT_EQ(j["boundary_loops"], 0);
  EXPECT_EQ(j["repairs"]["unused_vertices_removed"], 3);
  EXPECT_EQ(j["repairs"]["polygons_split"], 5);
  EXPECT_EQ(j["repairs"]["components_dropped"], 1);
  EXPECT_EQ(j["timings"]["interpolate"].get<double>(), s.timings.interpolate);
  EXPECT_EQ(j["timings"]["deform"].get<double>(), s.timings.deform);
  EXPECT_EQ(j["timings"]["hatch"].get<double>(), 0.25);
  EXPECT_TRUE(j["fold_repair"].is_null());  // the paper's iteration folded nothing here
  EXPECT_EQ(j.size(), 16u) << j.dump();  // nothing else
  EXPECT_EQ(j["timings"].size(), 3u);
}

TEST(SolveSurface, WritesTheDeformedMeshInTheFormatOfItsNameAndTheFieldPerFace) {
  const TriMesh m = test_mesh();
  const SurfaceSolution s = solve_surface(m, test_constraints(m), quick_options());
  const auto dir = test::scratch_folder();
  for (const char* name : {"d.off", "d.ply", "d.obj"}) {
    const std::string path = (dir / name).string();
    write_surface_deformed_mesh(path, s);
    const MeshData back = read_mesh_data(path);
    EXPECT_EQ(back.F, m.F) << name;
    EXPECT_LE((back.V - s.deformation.V).cwiseAbs().maxCoeff(), 1e-6) << name;
  }
  EXPECT_EQ(test::file_bytes((dir / "d.off").string()).rfind("OFF", 0), 0u);
  EXPECT_EQ(test::file_bytes((dir / "d.ply").string()).rfind("ply", 0), 0u);

  const std::string field = (dir / "field.txt").string();
  write_surface_field(field, s);
  MatXd U, V;
  frame_field_to_vectors(m, s.field, U, V);
  std::ifstream in(field);
  int f = 0;
  for (std::string line; std::getline(in, line); ++f) {
    std::istringstream row(line);
    double x[6];
    for (double& v : x) ASSERT_TRUE(row >> v) << "line " << f + 1;
    ASSERT_LT(f, m.num_faces());
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(x[k], U(f, k), 1e-8 * (1.0 + std::abs(U(f, k))));
      EXPECT_NEAR(x[3 + k], V(f, k), 1e-8 * (1.0 + std::abs(V(f, k))));
    }
  }
  EXPECT_EQ(f, m.num_faces());
}

TEST(SolveSurface, RefusesBadConstraints) {
  const TriMesh m = test_mesh();
  const SurfaceOptions o = quick_options();
  expect_invalid([&] { solve_surface(m, FrameConstraints{}, o); }, "no constrained face");
  FrameConstraints c = test_constraints(m);
  c.frames.pop_back();
  expect_invalid([&] { solve_surface(m, c, o); }, "constraints.frames");
  c = test_constraints(m);
  c.faces[1] = m.num_faces();
  expect_invalid([&] { solve_surface(m, c, o); }, std::to_string(m.num_faces()));
  c = test_constraints(m);
  c.frames[2](0, 1) = std::nan("");
  expect_invalid([&] { solve_surface(m, c, o); }, "constraint 2");
  c = test_constraints(m);
  c.frames[3].col(1) = 2.0 * c.frames[3].col(0);  // parallel vectors
  expect_invalid([&] { solve_surface(m, c, o); }, "constraint 3");
  c = test_constraints(m);
  c.faces[3] = c.faces[0];
  expect_invalid([&] { solve_surface(m, c, o); }, std::to_string(c.faces[0]));
}

TEST(SolveSurface, RefusesBadOptionsBeforeAnyWork) {
  const TriMesh m = test_mesh();
  const FrameConstraints c = test_constraints(m);
  StageRecord log;
  SurfaceOptions o = quick_options();
  o.progress = &StageRecord::callback;
  o.progress_user = &log;
  o.render.width = 8;
  expect_invalid([&] { o.validate(); }, "options.render.width");
  expect_invalid([&] { solve_surface(m, c, o); }, "options.render.width");
  EXPECT_TRUE(log.calls.empty());  // refused before the first stage
  o.render = HatchRenderOptions{};
  o.render.hatch.fine_ratio = 0.0;
  expect_invalid([&] { o.validate(); }, "fine_ratio");
  o.render = HatchRenderOptions{};
  o.render.light = {0.0, 0.0, 0.0};
  expect_invalid([&] { o.validate(); }, "options.render.light");
  o.render = HatchRenderOptions{};
  o.interpolation.weights = static_cast<FaceWeights>(7);
  expect_invalid([&] { o.validate(); }, "options.weights");
  o.interpolation = InterpolationOptions{};
  EXPECT_NO_THROW(o.validate());
  // The deformation's options are checked up front too, before the first stage.
  o.deform.lambda = -1.0;
  expect_invalid([&] { o.validate(); }, "lambda");
  log.calls.clear();
  expect_invalid([&] { solve_surface(m, c, o); }, "lambda");
  EXPECT_TRUE(log.calls.empty());
}

TEST(SolveSurface, OutputErrorsAreIoErrors) {
  const TriMesh m = test_mesh();
  SurfaceSolution s = solve_surface(m, test_constraints(m), quick_options());
  const std::string missing = (test::scratch_folder() / "no_such_dir" / "x").string();
  EXPECT_THROW(write_surface_stats(missing + ".json", s, MeshReport{}), IoError);
  EXPECT_THROW(write_surface_field(missing + ".txt", s), IoError);
  EXPECT_THROW(write_surface_deformed_mesh(missing + ".obj", s), IoError);
  HatchRenderOptions bad;
  bad.supersampling = 0;
  expect_invalid([&] { render_surface_hatching(s, bad); }, "supersampling");
  EXPECT_EQ(s.timings.hatch, 0.0);
}
