// The fold-free deformation of framequad's curvature fields (issue 6 §1) on shared meshes
// that the paper's local/global iteration folds: with DeformOptions::prevent_flips
// (framequad --prevent-flips) no triangle is flipped, no edge below 90 degrees at rest is bent
// past 90 degrees, E_d stays within a few percent of the unlimited iteration's and the
// status is honest. Skipped, naming the directory, when the shared data set is absent.

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "framefield/core/mesh_io.h"
#include "framefield/field/curvature_field.h"
#include "framefield/surface/surface_pipeline.h"

using namespace framefield;

namespace {

std::string shared_mesh(const std::string& name) {
  const char* env = std::getenv("FRAMEFIELD_SHARED_DATA");
  const std::string p = std::string(env ? env : FRAMEFIELD_SHARED_DATA_DIR) + "/meshes/" + name;
  return std::ifstream(p).good() ? p : std::string();
}

// The paper's local/global iteration as it is (framequad --allow-flips), or fold-free from
// the start (--prevent-flips).
SurfaceSolution solve(const TriMesh& mesh, const FrameConstraints& c, bool prevent_flips) {
  SurfaceOptions o;
  o.deform.prevent_flips = prevent_flips;
  o.repair_folds = false;
  return solve_surface(mesh, c, o);
}

}  // namespace

TEST(SurfaceFolds, CurvatureFieldsDeformWithoutFlipsOrFolds) {
  int tested = 0, folded_by_local_global = 0;
  for (const char* name : {"decimated_knight.off", "hand.off", "three_peaks.off"}) {
    const std::string path = shared_mesh(name);
    if (path.empty()) continue;
    SCOPED_TRACE(name);
    const TriMesh mesh = read_mesh(path);
    const FrameConstraints c = curvature_constraints(mesh);
    const DeformResult paper = solve(mesh, c, false).deformation;
    const DeformResult r = solve(mesh, c, true).deformation;
    // Counted afresh from the positions, not only as the solver reports them.
    EXPECT_EQ(count_flipped_triangles(mesh, r.V), 0);
    EXPECT_EQ(count_folded_edges(mesh, r.V), 0);
    EXPECT_EQ(r.flipped_triangles, 0);
    EXPECT_EQ(r.folded_edges, 0);
    EXPECT_LE(r.E_d, 1.05 * paper.E_d) << "local/global: " << paper.E_d;
    EXPECT_EQ(r.status, DeformStatus::converged);
    EXPECT_EQ(r.converged, true);
    if (paper.flipped_triangles + paper.folded_edges > 0) ++folded_by_local_global;
    ++tested;
  }
  if (tested == 0)
    GTEST_SKIP() << "no mesh of the shared data set (" FRAMEFIELD_SHARED_DATA_DIR ")";
  // The meshes are ones the unlimited iteration folds, so the test has something to show.
  EXPECT_EQ(folded_by_local_global, tested);
}

TEST(SurfaceFolds, TheDefaultRepairsWhatThePapersIterationFoldsAndNothingElse) {
  int tested = 0, repaired_locally = 0;
  for (const char* name : {"decimated_knight.off", "hand.off", "bunny_npm.off"}) {
    const std::string path = shared_mesh(name);
    if (path.empty()) continue;
    SCOPED_TRACE(name);
    const TriMesh mesh = read_mesh(path);
    const FrameConstraints c = curvature_constraints(mesh);
    const SurfaceSolution paper = solve(mesh, c, false);
    const SurfaceSolution s = solve_surface(mesh, c, SurfaceOptions{});  // framequad's default
    const bool folded =
        paper.deformation.flipped_triangles + paper.deformation.folded_edges > 0;
    EXPECT_EQ(s.fold_repair.ran, folded);
    EXPECT_EQ(count_flipped_triangles(mesh, s.deformation.V), 0);
    EXPECT_EQ(count_folded_edges(mesh, s.deformation.V), 0);
    if (folded) {
      EXPECT_TRUE(s.fold_repair.error.empty()) << s.fold_repair.error;
      EXPECT_EQ(s.fold_repair.flipped_triangles, paper.deformation.flipped_triangles);
      EXPECT_EQ(s.fold_repair.folded_edges, paper.deformation.folded_edges);
      EXPECT_EQ(s.fold_repair.iterations, paper.deformation.iterations);
      if (s.fold_repair.local) {
        // The paper's result outside a small region about the folds, and its E_d.
        ++repaired_locally;
        int moved = 0;
        for (int v = 0; v < mesh.num_vertices(); ++v)
          moved += s.deformation.V.row(v) != paper.deformation.V.row(v);
        EXPECT_GT(moved, 0);
        EXPECT_LT(10 * moved, mesh.num_vertices());
        EXPECT_GT(s.fold_repair.region_faces, 0);
        EXPECT_LT(10 * s.fold_repair.region_faces, mesh.num_faces());
        EXPECT_LE(s.deformation.E_d, 1.001 * paper.deformation.E_d);
        EXPECT_EQ(s.deformation.status, paper.deformation.status);
      } else {
        EXPECT_EQ(s.deformation.V, solve(mesh, c, true).deformation.V);  // fold-free throughout
      }
    } else {
      EXPECT_EQ(s.deformation.V, paper.deformation.V);  // nothing to repair: the paper's result
    }
    ++tested;
  }
  if (tested == 0)
    GTEST_SKIP() << "no mesh of the shared data set (" FRAMEFIELD_SHARED_DATA_DIR ")";
  EXPECT_GT(repaired_locally, 0);  // the hand's three flips are repaired in place
}
