// The quad stages of the surface pipeline on bumpy_cube with its reference constraints
// (issue 8, "What it must show"): a valid closed pure-quad mesh on the input surface,
// irregular vertices only at singularities of the field, the requested size ratio between
// the two constrained halves, the fit to the field recorded; and the refusals.

#include "framefield/surface/surface_remesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "framefield/core/error.h"
#include "framefield/core/mesh_io.h"
#include "framefield/core/primitives.h"
#include "framefield/field/constraint_sources.h"
#include "framefield/surface/surface_distance.h"
#include "test_checks.h"

using namespace framefield;

namespace {

const std::string kMeshes = std::string(FRAMEFIELD_SOURCE_DIR) + "/meshes";

struct Cube {
  SurfaceSolution surface;
  RemeshSolution remesh;
  test::StageRecorder stages;
};

const Cube& cube() {
  static const Cube* c = [] {
    auto* c = new Cube;
    const TriMesh mesh = read_mesh(kMeshes + "/bumpy_cube.off");
    const FrameConstraints constraints =
        read_face_constraints_text(kMeshes + "/bumpy_cube_frame_constraints.txt", mesh);
    c->surface = solve_surface(mesh, constraints);
    RemeshOptions o;
    o.target_quads = 3000;
    o.cross_margin = 4.0;  // as framequad -c
    o.progress = &test::StageRecorder::callback;
    o.progress_user = &c->stages;
    c->remesh = remesh_surface(c->surface, o);
    return c;
  }();
  return *c;
}

double mean_edge(const QuadMesh& q, const std::array<int, 4>& quad) {
  double sum = 0.0;
  for (int k = 0; k < 4; ++k) sum += (q.V.row(quad[k]) - q.V.row(quad[(k + 1) % 4])).norm();
  return sum / 4.0;
}

TEST(SurfaceRemesh, BumpyCubeGivesAClosedValidPureQuadMesh) {
  const RemeshSolution& r = cube().remesh;
  const QuadMeshCheck check = check_quad_mesh(r.quads);
  EXPECT_TRUE(check.valid()) << check.first_problem;
  EXPECT_EQ(check.non_quads, 0);
  EXPECT_EQ(check.boundary_edges, 0);  // every edge shared by two faces
  EXPECT_EQ(check.interior_edges, 2 * check.quads);
  EXPECT_EQ(r.extraction.flipped_uv_triangles, 0);
  EXPECT_TRUE(r.map.flipped_faces.empty());
  EXPECT_EQ(r.extraction.broken_edge_traces, 0);
  // A closed genus-0 surface: V - E + F = 2.
  EXPECT_EQ(r.quads.num_vertices() - check.interior_edges + check.quads, 2);
  EXPECT_GT(check.quads, 1500);
  EXPECT_LT(check.quads, 6000);
  RecordProperty("quads", check.quads);
}

TEST(SurfaceRemesh, QuadVerticesLieOnTheInputSurface) {
  const Cube& c = cube();
  const TriangleLocator on_input(c.surface.mesh.V, c.surface.mesh.F);
  const double tolerance = 1e-9 * c.surface.mesh.bbox_diagonal();
  for (int v = 0; v < c.remesh.quads.num_vertices(); ++v)
    ASSERT_LE(on_input.nearest(c.remesh.quads.V.row(v).transpose()).distance, tolerance) << v;
  // ... and not on the deformed one: the deformation moved the surface.
  const TriangleLocator on_deformed(c.remesh.param_mesh.V, c.remesh.param_mesh.F);
  double far = 0.0;
  for (int v = 0; v < c.remesh.quads.num_vertices(); ++v)
    far = std::max(far, on_deformed.nearest(c.remesh.quads.V.row(v).transpose()).distance);
  EXPECT_GT(far, 1e-3 * c.surface.mesh.bbox_diagonal());
}

TEST(SurfaceRemesh, IrregularVerticesLieOnlyOnSingularitiesOfTheField) {
  const RemeshSolution& r = cube().remesh;
  const std::set<int> singular(r.map.singular_vertices.begin(), r.map.singular_vertices.end());
  const MatXi& F = r.param_mesh.F;
  // Valence of every quad vertex.
  std::vector<int> valence(r.quads.num_vertices(), 0);
  for (const auto& q : r.quads.quads)
    for (int v : q) ++valence[v];
  int irregular = 0;
  for (int v = 0; v < r.quads.num_vertices(); ++v) {
    if (valence[v] == 4) continue;
    ++irregular;
    const SurfacePoint& p = r.quads.location[v];
    int corner = 0;
    p.bary.maxCoeff(&corner);
    EXPECT_GT(p.bary(corner), 1.0 - 1e-9) << "irregular quad vertex " << v << " inside a face";
    EXPECT_TRUE(singular.count(F(p.face, corner)))
        << "irregular quad vertex " << v << " on mesh vertex " << F(p.face, corner)
        << ", which is not singular";
  }
  EXPECT_EQ(irregular, count_irregular_vertices(r.quads));
  EXPECT_GT(irregular, 0);  // a sphere needs some
  RecordProperty("irregular_vertices", irregular);
}

TEST(SurfaceRemesh, QuadsFollowTheRequestedSizes) {
  // The reference constraints ask for frames 3x larger on x > 1.3 than on x < -1.3, and
  // the deformation gives them (the mean sqrt area ratio of the faces there is 2.98); the
  // seamless map spreads what the band between does not resolve over both sides (2.49x
  // with cross_margin 0, 2.65x with 4; README, framequad).
  const QuadMesh& q = cube().remesh.quads;
  double big = 0.0, small = 0.0;
  int nb = 0, ns = 0;
  for (const auto& quad : q.quads) {
    double x = 0.0;
    for (int v : quad) x += q.V(v, 0) / 4.0;
    if (x > 1.3) big += mean_edge(q, quad), ++nb;
    if (x < -1.3) small += mean_edge(q, quad), ++ns;
  }
  ASSERT_GT(nb, 50);
  ASSERT_GT(ns, 50);
  const double ratio = (big / nb) / (small / ns);
  RecordProperty("edge_length_ratio", std::to_string(ratio));
  EXPECT_GT(ratio, 2.55);
  EXPECT_LT(ratio, 3.5);
}

TEST(SurfaceRemesh, FitToTheFieldIsMeasured) {
  const Cube& c = cube();
  const QuadMetrics m = measure_quad_mesh(c.remesh.quads, c.surface.mesh, c.surface.field);
  RecordProperty("frame_fit_error", std::to_string(m.frame_fit_error));
  RecordProperty("edge_alignment_deg", std::to_string(m.edge_alignment_deg));
  RecordProperty("hausdorff_max_percent", std::to_string(m.hausdorff_max_percent));
  // Issue 8: E_q <= 0.30 and edges within 4 degrees of the frame directions on average.
  EXPECT_LE(m.frame_fit_error, 0.30);
  EXPECT_LE(m.edge_alignment_deg, 4.0);
  EXPECT_LT(m.hausdorff_max_percent, 2.0);
  EXPECT_GT(m.min_angle_deg, 10.0);
}

TEST(SurfaceRemesh, StagesAreReportedInOrder) {
  std::vector<std::string> starts;
  for (const auto& [stage, fraction] : cube().stages.calls)
    if (fraction == 0.0 && (starts.empty() || starts.back() != stage)) starts.push_back(stage);
  EXPECT_EQ(starts, (std::vector<std::string>{"cross", "parametrize", "extract"}));
  EXPECT_EQ(cube().stages.calls.back().second, 1.0);
  EXPECT_GT(cube().remesh.timings.parametrize, 0.0);
}

TEST(SurfaceRemesh, SkipDeformLeavesTheMeshAsItIs) {
  const TriMesh m = make_grid(4, 4);
  FrameConstraints c;
  c.faces = {0};
  c.frames = {Mat2::Identity()};
  SurfaceOptions o;
  o.skip_deform = true;
  const SurfaceSolution s = solve_surface(m, c, o);
  EXPECT_EQ(s.deformation.V, m.V);
  EXPECT_EQ(s.timings.deform, 0.0);
}

TEST(SurfaceRemesh, BadOptionsAreRefused) {
  RemeshOptions o;
  o.target_quads = -1;
  test::expect_invalid([&] { o.validate(); }, "target_quads");
  o.target_quads = 0.5;
  test::expect_invalid([&] { o.validate(); }, "target_quads");
  o.target_quads = std::nan("");
  test::expect_invalid([&] { o.validate(); }, "target_quads");
  o.target_quads = 100;
  o.edge_length = 0.1;
  test::expect_invalid([&] { o.validate(); }, "not both");
  o.target_quads = 0;
  o.edge_length = std::numeric_limits<double>::infinity();
  test::expect_invalid([&] { o.validate(); }, "edge_length");
  o.edge_length = 0.0;
  for (double margin : {-1.0, 1001.0, std::nan("")}) {
    o.cross_margin = margin;
    test::expect_invalid([&] { o.validate(); }, "cross_margin");
  }
  o.cross_margin = 0.0;
  SurfaceSolution none;  // no deformation
  none.mesh = make_grid(2, 2);
  none.field = identity_frame_field(none.mesh.num_faces());
  test::expect_invalid([&] { remesh_surface(none); }, "no deformation");
}

TEST(SurfaceRemesh, AnImpossibleMapIsASolverErrorNamingTheFaces) {
  const Cube& c = cube();
  RemeshOptions o;
  o.target_quads = 3000;
  o.grid.stiffening_rounds = 0;
  o.grid.singular_fan_weight = 1.0;
  o.grid.untangle = false;
  try {
    remesh_surface(c.surface, o);
    ADD_FAILURE() << "no SolverError";
  } catch (const SolverError& e) {
    EXPECT_NE(std::string(e.what()).find("faces"), std::string::npos) << e.what();
  }
}

}  // namespace
