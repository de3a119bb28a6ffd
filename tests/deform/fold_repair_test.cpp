// repair_folds_locally (deform/fold_repair.h): a surface deformation that folds a few
// faces is repaired fold-free where it folds and kept exactly everywhere else.

#include "framefield/deform/fold_repair.h"

#include <gtest/gtest.h>

#include <limits>

#include "framefield/core/error.h"
#include "framefield/core/primitives.h"

using namespace framefield;

namespace {

/// A deformation of the sphere `s` that is its rest shape except for vertex 0, dragged
/// along the sphere past a neighbour so that the faces about it fold over.
DeformResult dragged_vertex(const TriMesh& s, const FrameField& field) {
  int nb = -1;
  for (int f = 0; f < s.num_faces() && nb < 0; ++f)
    for (int i = 0; i < 3; ++i)
      if (s.F(f, i) == 0) nb = s.F(f, (i + 1) % 3);
  DeformResult r;
  r.V = s.V;
  r.V.row(0) = (s.V.row(0) + 2.0 * (s.V.row(nb) - s.V.row(0))).normalized();
  r.status = DeformStatus::converged;
  r.converged = true;
  r.E_d = deformation_error(s, r.V, field);
  r.flipped_triangles = count_flipped_triangles(s, r.V);
  r.folded_edges = count_folded_edges(s, r.V);
  return r;
}

}  // namespace

TEST(FoldRepair, RepairsTheFoldsAndKeepsEverythingElse) {
  const TriMesh s = make_icosphere(3);
  const FrameField field = identity_frame_field(s.num_faces());
  const DeformResult folded = dragged_vertex(s, field);
  ASSERT_GT(folded.flipped_triangles, 0);
  const std::vector<int> bad = folded_faces(s, folded.V);
  ASSERT_FALSE(bad.empty());
  EXPECT_LT(static_cast<int>(bad.size()), 30);

  LocalRepairReport rep;
  const DeformResult r = repair_folds_locally(s, field, {}, DeformOptions{}, folded, &rep);
  ASSERT_TRUE(rep.repaired);
  EXPECT_GE(rep.attempts, 1);
  EXPECT_GE(rep.rings, 2);
  EXPECT_GT(rep.free_vertices, 0);
  EXPECT_LT(4 * rep.region_faces, s.num_faces());
  // Counted afresh from the positions.
  EXPECT_EQ(count_flipped_triangles(s, r.V), 0);
  EXPECT_EQ(count_folded_edges(s, r.V), 0);
  EXPECT_EQ(r.flipped_triangles, 0);
  EXPECT_EQ(r.folded_edges, 0);
  EXPECT_TRUE(folded_faces(s, r.V).empty());
  // The identity field asks for the rest shape: the repair brings the error down.
  EXPECT_LT(r.E_d, 0.2 * folded.E_d);
  EXPECT_NEAR(r.E_d, deformation_error(s, r.V, field), 1e-12);
  EXPECT_EQ(r.status, DeformStatus::converged);
  // Only the free vertices moved, and none far from the fold.
  int moved = 0;
  for (int v = 0; v < s.num_vertices(); ++v) {
    if (r.V.row(v) == folded.V.row(v)) continue;
    ++moved;
    EXPECT_LT((s.V.row(v) - s.V.row(0)).norm(), 1.0) << "vertex " << v;
  }
  EXPECT_GT(moved, 0);
  EXPECT_LE(moved, rep.free_vertices);
}

TEST(FoldRepair, LeavesAResultWithoutFoldsAlone) {
  const TriMesh s = make_icosphere(2);
  const FrameField field = identity_frame_field(s.num_faces());
  DeformResult rest;
  rest.V = 2.0 * s.V;
  rest.iterations = 7;
  LocalRepairReport rep;
  const DeformResult r = repair_folds_locally(s, field, {}, DeformOptions{}, rest, &rep);
  EXPECT_TRUE(rep.repaired);
  EXPECT_EQ(rep.attempts, 0);
  EXPECT_EQ(r.V, rest.V);
  EXPECT_EQ(r.iterations, 7);
  EXPECT_TRUE(folded_faces(s, rest.V).empty());
}

TEST(FoldRepair, RejectsBadInput) {
  const TriMesh s = make_icosphere(2);
  const FrameField field = identity_frame_field(s.num_faces());
  DeformResult d;
  d.V = s.V.topRows(5);
  EXPECT_THROW(repair_folds_locally(s, field, {}, DeformOptions{}, d), InvalidInput);
  EXPECT_THROW(folded_faces(s, d.V), InvalidInput);
  d.V = s.V;
  EXPECT_THROW(repair_folds_locally(s, field, {-1}, DeformOptions{}, d), InvalidInput);
  EXPECT_THROW(repair_folds_locally(s, field, {s.num_faces()}, DeformOptions{}, d),
               InvalidInput);
  EXPECT_THROW(repair_folds_locally(s, identity_frame_field(3), {}, DeformOptions{}, d),
               InvalidInput);
  DeformOptions bad;
  bad.lambda = -1.0;
  EXPECT_THROW(repair_folds_locally(s, field, {}, bad, d), InvalidInput);
  d.V(3, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(repair_folds_locally(s, field, {}, DeformOptions{}, d), InvalidInput);
}
