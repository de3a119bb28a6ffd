// The live-editing object behind frameview (warp2d/live_warp.h): what it reuses, that a
// committed solve is framewarp's, that stale requests are dropped and failures reported.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>

#include "framefield/core/frame.h"
#include "framefield/field/frame_field_interpolation.h"
#include "framefield/warp2d/live_warp.h"
#include "frameview_scene.h"

namespace ff = framefield;

namespace {

constexpr double kW = 240.0, kH = 160.0;

ff::ConstraintSet disk(double x, double y, double r, double sx, double sy) {
  return ff::test::point_scene(x, y, r, sx, sy);
}

ff::LiveWarpOptions small_options() {
  ff::LiveWarpOptions o;
  o.warp.triangulate.target_triangles = 600;
  return o;
}

std::shared_ptr<const ff::LiveResult> solve(ff::LiveWarp& live, const ff::ConstraintSet& set,
                                            ff::LiveEdit edit) {
  const std::uint64_t rev = live.submit(set, edit);
  EXPECT_TRUE(live.wait_idle(120.0));
  auto r = live.latest();
  EXPECT_TRUE(r);
  EXPECT_EQ(r->revision, rev);
  return r;
}

}  // namespace

TEST(LiveWarp, ACommitOnAFreshMeshIsFramewarpsSolution) {
  const ff::LiveWarpOptions o = small_options();
  ff::LiveWarp live(kW, kH, o);
  const ff::ConstraintSet set = disk(100, 80, 35, 1.5, 1.2);
  const auto r = solve(live, set, ff::LiveEdit::commit);
  ASSERT_TRUE(r->error.empty()) << r->error;
  EXPECT_TRUE(r->retriangulated);
  EXPECT_TRUE(r->complete);
  const ff::WarpSolution s = ff::solve_warp(kW, kH, set, o.warp);
  ASSERT_EQ(r->mesh->F, s.mesh.F);
  ASSERT_EQ(r->mesh->V, s.mesh.V);
  EXPECT_EQ(r->deformed, s.deformation.V);
  EXPECT_EQ(r->E_d, s.deformation.E_d);
  EXPECT_EQ(r->iterations, s.deformation.iterations);
  ASSERT_EQ(r->item_error.size(), 1u);
  EXPECT_NEAR(r->item_error[0], s.reports[0].direction_error, 1e-12);
  EXPECT_EQ(r->item_faces[0], s.reports[0].faces);
}

TEST(LiveWarp, ACommitRunsFramewarpsAccuracyRounds) {
  // Three pins 10 px from a 1.6x disk: the fold-free solve alone ends near 15% in the
  // disk's worst direction, framewarp's accuracy rounds bring it under 9.7%. A commit
  // shows that result, not the first solve's.
  const ff::ConstraintSet set = ff::read_constraints(
      std::string(FRAMEFIELD_SOURCE_DIR) + "/tests/data/flipfree/pins_near_region.json", 600,
      400);
  ff::LiveWarp live(600, 400, {});
  const auto r = solve(live, set, ff::LiveEdit::commit);
  ASSERT_TRUE(r->error.empty()) << r->error;
  const ff::WarpSolution s = ff::solve_warp(600, 400, set);
  ASSERT_EQ(r->mesh->F, s.mesh.F);
  EXPECT_EQ(r->deformed, s.deformation.V);
  EXPECT_EQ(r->iterations, s.deformation.iterations);
  ASSERT_EQ(r->item_error.size(), s.reports.size());
  for (size_t k = 0; k < s.reports.size(); ++k)
    EXPECT_NEAR(r->item_error[k], s.reports[k].direction_error, 1e-12) << "item " << k;
  EXPECT_LE(r->item_error[0], 0.097);
  EXPECT_EQ(r->flipped_triangles, 0);
}

TEST(LiveWarp, ValuesReuseTheMeshAndTheDeformerAndOutlinesRetriangulateOnCommit) {
  ff::LiveWarp live(kW, kH, small_options());
  const auto first = solve(live, disk(100, 80, 35, 1.5, 1.5), ff::LiveEdit::commit);
  // A new value: same faces, same factorisation, warm start.
  const auto value = solve(live, disk(100, 80, 35, 1.7, 1.3), ff::LiveEdit::drag);
  ASSERT_TRUE(value->error.empty()) << value->error;
  EXPECT_FALSE(value->retriangulated);
  EXPECT_FALSE(value->refactored);
  EXPECT_EQ(value->mesh, first->mesh);
  EXPECT_NE(value->deformed, first->deformed);
  // A moved centre during a drag: the same mesh, faces re-assigned, the factorisation
  // (and its weights) kept for the preview.
  const auto moved = solve(live, disk(130, 90, 35, 1.7, 1.3), ff::LiveEdit::drag);
  EXPECT_FALSE(moved->retriangulated);
  EXPECT_FALSE(moved->refactored);
  EXPECT_EQ(moved->mesh, first->mesh);
  EXPECT_NE(moved->face_item, value->face_item);
  // Released: the outline moved, so the mesh is rebuilt on it.
  const auto released = solve(live, disk(130, 90, 35, 1.7, 1.3), ff::LiveEdit::commit);
  EXPECT_TRUE(released->retriangulated);
  EXPECT_NE(released->mesh, first->mesh);
  // A commit that changes nothing rebuilds nothing.
  const auto again = solve(live, disk(130, 90, 35, 1.7, 1.3), ff::LiveEdit::commit);
  EXPECT_FALSE(again->retriangulated);
  EXPECT_FALSE(again->refactored);
}

// Issue 9: a drag that moves the constrained faces is interpolated on one pattern for all
// sets of faces (MovingFrameFieldInterpolator): each preview's field is the batch
// interpolation of its faces on the kept mesh to rounding, and the release is exactly
// framewarp's solution.
TEST(LiveWarp, ADraggedCentreInterpolatesAsTheBatchPathAndTheReleaseIsFramewarps) {
  const ff::LiveWarpOptions o = small_options();
  ff::LiveWarp live(kW, kH, o);
  const auto first = solve(live, disk(100, 80, 35, 1.5, 1.3), ff::LiveEdit::commit);
  ff::ConstraintSet set;
  for (int step = 1; step <= 3; ++step) {
    set = disk(100 + 12 * step, 80 + 5 * step, 35, 1.5, 1.3);
    const auto r = solve(live, set, ff::LiveEdit::drag);
    ASSERT_TRUE(r->error.empty()) << r->error;
    ASSERT_EQ(r->mesh, first->mesh);
    const ff::FrameConstraints c = ff::frame_constraints_from_stretch(
        *r->mesh, ff::assign_constraints(*r->mesh, set, kW, kH));
    const ff::FrameField batch = ff::interpolate_frame_field(*r->mesh, c, o.warp.interpolation);
    EXPECT_LT((r->field.W - batch.W).cwiseAbs().maxCoeff(), 1e-9) << "step " << step;
    for (int f = 0; f < batch.size(); ++f)
      ASSERT_LT(std::abs(ff::wrap_centered(r->field.theta(f) - batch.theta(f), 0.5 * ff::kPi)), 1e-9)
          << "step " << step << ", face " << f;
  }
  const auto released = solve(live, set, ff::LiveEdit::commit);
  ASSERT_TRUE(released->error.empty()) << released->error;
  EXPECT_TRUE(released->retriangulated);
  const ff::WarpSolution s = ff::solve_warp(kW, kH, set, o.warp);
  ASSERT_EQ(released->mesh->F, s.mesh.F);
  EXPECT_EQ(released->field.theta, s.field.theta);
  EXPECT_EQ(released->field.W, s.field.W);
  EXPECT_EQ(released->deformed, s.deformation.V);
}

TEST(LiveWarp, AMovedPolygonVertexKeepsTheMeshUntilTheRelease) {
  ff::LiveWarp live(kW, kH, small_options());
  ff::ConstraintSet set = disk(100, 80, 35, 1.4, 1.4);
  set.items[0].where.kind = ff::ConstraintRegion::Kind::polygon;
  set.items[0].where.points = {ff::Vec2(60, 40), ff::Vec2(140, 50), ff::Vec2(120, 120), ff::Vec2(50, 110)};
  const auto first = solve(live, set, ff::LiveEdit::commit);
  ASSERT_TRUE(first->error.empty()) << first->error;
  ASSERT_GT(first->item_faces[0], 0);
  // Dragging a vertex outwards: the same mesh, more faces owned by the polygon.
  set.items[0].where.points[1] = ff::Vec2(190, 30);
  const auto dragged = solve(live, set, ff::LiveEdit::drag);
  ASSERT_TRUE(dragged->error.empty()) << dragged->error;
  EXPECT_FALSE(dragged->retriangulated);
  EXPECT_EQ(dragged->mesh, first->mesh);
  EXPECT_GT(dragged->item_faces[0], first->item_faces[0]);
  // Released: the outline is new, so is the mesh.
  const auto released = solve(live, set, ff::LiveEdit::commit);
  EXPECT_TRUE(released->retriangulated);
  EXPECT_NE(released->mesh, first->mesh);
}

TEST(LiveWarp, ADragPreviewIsCappedThenRefinedToTheStoppingRule) {
  // One drag event after a commit, with a cap of `cap` iterations: its last result and
  // the results published for it.
  const auto drag_once = [](int cap) {
    ff::LiveWarpOptions o = small_options();
    o.drag_iterations = cap;
    ff::LiveWarp live(kW, kH, o);
    solve(live, disk(100, 80, 35, 1.5, 1.5), ff::LiveEdit::commit);
    const std::uint64_t before = live.published();
    const auto r = solve(live, disk(100, 80, 35, 2.0, 1.2), ff::LiveEdit::drag);
    return std::make_pair(r, live.published() - before);
  };
  // The capped preview, then its refinement under the same revision.
  const auto [r, published] = drag_once(1);
  EXPECT_EQ(published, 2u);
  EXPECT_TRUE(r->refined);
  EXPECT_TRUE(r->complete);
  EXPECT_GT(r->iterations, 1);
  EXPECT_NE(r->status, ff::DeformStatus::stopped);
  // Without a cap, one solve to the stopping rule: nearly the same positions.
  const auto [u, published_uncapped] = drag_once(0);
  EXPECT_EQ(published_uncapped, 1u);
  EXPECT_FALSE(u->refined);
  EXPECT_TRUE(u->complete);
  EXPECT_LT((u->deformed - r->deformed).cwiseAbs().maxCoeff(), 0.5) << "the refinement ends elsewhere";
}

TEST(LiveWarp, StaleRequestsAreDroppedAndTheLastOneIsShown) {
  ff::LiveWarp live(kW, kH, small_options());
  solve(live, disk(100, 80, 35, 1.5, 1.5), ff::LiveEdit::commit);
  const std::uint64_t before = live.published();
  std::uint64_t last = 0;
  for (int i = 0; i < 40; ++i)
    last = live.submit(disk(100, 80, 35, 1.5 + 0.01 * i, 1.5), ff::LiveEdit::drag);
  ASSERT_TRUE(live.wait_idle(120.0));
  EXPECT_LT(live.published() - before, 40u) << "every request was solved";
  const auto r = live.latest();
  EXPECT_EQ(r->revision, last);
  EXPECT_EQ(live.revision(), last);
  EXPECT_TRUE(r->complete);
}

TEST(LiveWarp, AFailureIsAMessageAndTheLastGoodGeometryStays) {
  ff::LiveWarp live(kW, kH, small_options());
  const auto good = solve(live, disk(100, 80, 35, 1.5, 1.5), ff::LiveEdit::commit);
  ff::ConstraintSet bad = disk(100, 80, 35, 1.5, 1.5);
  bad.items[0].scale = ff::Vec2(-1.0, 1.0);  // refused by the file format
  const auto r = solve(live, bad, ff::LiveEdit::commit);
  EXPECT_NE(r->error.find("constraints[0].scale"), std::string::npos) << r->error;
  EXPECT_EQ(r->mesh, good->mesh);
  EXPECT_EQ(r->deformed, good->deformed);
  // And it recovers on the next good request.
  const auto back = solve(live, disk(100, 80, 35, 1.4, 1.4), ff::LiveEdit::commit);
  EXPECT_TRUE(back->error.empty()) << back->error;
}

TEST(LiveWarp, RefusesABadSizeOrOptions) {
  EXPECT_THROW(ff::LiveWarp(0.0, 10.0), ff::InvalidInput);
  ff::LiveWarpOptions o;
  o.preview_iterations = 0;
  EXPECT_THROW(ff::LiveWarp(10.0, 10.0, o), ff::InvalidInput);
  o.preview_iterations = 1;
  o.drag_iterations = -1;
  EXPECT_THROW(ff::LiveWarp(10.0, 10.0, o), ff::InvalidInput);
  o.drag_iterations = 0;
  o.warp.deform.lambda = -1.0;  // the warp's own options are checked too, by name
  try {
    ff::LiveWarp live(10.0, 10.0, o);
    ADD_FAILURE() << "a negative lambda was accepted";
  } catch (const ff::InvalidOption& e) {
    EXPECT_EQ(e.field(), "warp.deform.lambda");
  }
}

TEST(LiveWarp, RenderConstraintsWarpIsSolveAndRenderWarp) {
  ff::Image src(48, 32, 3, ff::PixelType::u8);
  for (std::size_t i = 0; i < src.data.size(); ++i) src.data[i] = static_cast<std::uint8_t>(i * 7);
  src.icc_profile = {1, 2, 3};
  ff::WarpOptions o;
  o.triangulate.target_triangles = 200;
  const ff::ConstraintSet set = disk(20, 16, 8, 1.4, 1.4);
  const ff::Image a = ff::render_constraints_warp(src, set, o);
  ff::WarpSolution s = ff::solve_warp(48, 32, set, o);
  const ff::Image b = ff::render_warp(src, s, ff::warp_canvas(s, o.canvas), o.resample);
  EXPECT_EQ(a.data, b.data);
  EXPECT_EQ(a.icc_profile, src.icc_profile);
}
