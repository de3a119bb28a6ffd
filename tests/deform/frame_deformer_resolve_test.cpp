// FrameDeformer as a reusable solver (issue 7 §5): new pin positions, pins and face
// weights without refactoring from scratch, warm starts, and a stop request from
// another thread.

#include <gtest/gtest.h>

#include <cmath>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "framefield/core/error.h"
#include "framefield/core/primitives.h"
#include "framefield/deform/frame_deformer.h"
#include "wavy_field.h"

using namespace framefield;

namespace {

using framefield::test::wavy_field;

/// A deformation problem and a second set of pin positions and face weights.
struct Case {
  const char* name;
  TriMesh mesh;
  std::vector<Pin> pins, moved;  // the same vertices, other positions
  std::vector<int> weighted, weighted2;
  bool soft = false, fold_free = false;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  const TriMesh grid = make_grid(14, 10, 1.4, 1.0);
  const int last = grid.num_vertices() - 1;
  const std::vector<Pin> gp = {{0, grid.V.row(0).transpose()},
                               {last, grid.V.row(last).transpose()}};
  std::vector<Pin> gm = gp;
  gm[0].position += Vec3(-0.04, 0.02, 0.0);
  gm[1].position += Vec3(0.06, -0.03, 0.0);
  const std::vector<int> w1 = {3, 4, 5, 30, 31}, w2 = {3, 60, 61, 62, 100};
  for (bool soft : {false, true})
    for (bool fold_free : {false, true})
      out.push_back({"grid", grid, gp, gm, w1, w2, soft, fold_free});
  const TriMesh torus = make_torus(20, 10);
  std::vector<Pin> tp = {{0, torus.V.row(0).transpose()}, {57, torus.V.row(57).transpose()}};
  std::vector<Pin> tm = tp;
  tm[0].position += Vec3(0.05, 0.0, 0.02);
  tm[1].position += Vec3(0.0, -0.04, 0.0);
  for (bool fold_free : {false, true})
    out.push_back({"torus", torus, tp, tm, {1, 2, 3}, {7, 8, 9, 10}, false, fold_free});
  return out;
}

DeformOptions options_of(const Case& c) {
  DeformOptions o;
  o.soft_pins = c.soft;
  o.prevent_flips = c.fold_free;
  o.fidelity = 4.0;
  o.max_iterations = 40;
  o.tolerance = 1e-9;
  return o;
}

VecXd weights_of(const TriMesh& m, const std::vector<int>& weighted, double fidelity) {
  VecXd w = VecXd::Ones(m.num_faces());
  for (int f : weighted) w(f) = fidelity;
  return w;
}

std::vector<Vec3> positions_of(const std::vector<Pin>& pins) {
  std::vector<Vec3> p;
  for (const Pin& pin : pins) p.push_back(pin.position);
  return p;
}

void expect_same(const DeformResult& a, const DeformResult& b, double scale,
                 const std::string& what) {
  EXPECT_EQ(a.iterations, b.iterations) << what;
  EXPECT_EQ(a.status, b.status) << what;
  EXPECT_LT((a.V - b.V).cwiseAbs().maxCoeff(), 1e-9 * scale) << what;
  EXPECT_NEAR(a.E_d, b.E_d, 1e-9) << what;
}

}  // namespace

TEST(FrameDeformerResolve, NewPinPositionsWeightsAndWarmStartMatchAFreshDeformer) {
  for (const Case& c : cases()) {
    const std::string what = std::string(c.name) + (c.soft ? " soft" : " hard") +
                             (c.fold_free ? " fold-free" : " local/global");
    const FrameField field = wavy_field(c.mesh, 0.4);
    const DeformOptions o = options_of(c);
    const double scale = c.mesh.bbox_diagonal();
    FrameDeformer reused(c.mesh, field, c.weighted, c.pins, o);
    const DeformResult first = reused.solve();
    const FactorisationCounts before = reused.factorisations();

    // New pin positions: nothing is factored again.
    reused.set_pin_positions(positions_of(c.moved));
    EXPECT_EQ(reused.factorisations().symbolic, before.symbolic) << what;
    EXPECT_EQ(reused.factorisations().numeric, before.numeric) << what;
    FrameDeformer fresh_pins(c.mesh, field, c.weighted, c.moved, o);
    expect_same(reused.solve(), fresh_pins.solve(), scale, what + ", new pin positions");

    // New face weights: numeric refactorisations only.
    reused.set_face_weights(weights_of(c.mesh, c.weighted2, o.fidelity));
    EXPECT_EQ(reused.factorisations().symbolic, before.symbolic) << what;
    EXPECT_GT(reused.factorisations().numeric, before.numeric) << what;
    FrameDeformer fresh(c.mesh, field, c.weighted2, c.moved, o);
    expect_same(reused.solve(), fresh.solve(), scale, what + ", new weights");

    // Warm start from the first answer (rest shape with the new hard pins).
    MatXd start = first.V;
    if (!c.soft)
      for (const Pin& p : c.moved) start.row(p.vertex) = p.position.transpose();
    expect_same(reused.solve(start), fresh.solve(start), scale, what + ", warm start");
  }
}

TEST(FrameDeformerResolve, SetPinsRefactorsNumericallyWhereTheUnknownsStay) {
  const TriMesh m = make_grid(12, 12);
  const FrameField field = wavy_field(m, 0.3);
  const int n = m.num_vertices();
  const std::vector<Pin> a = {{0, m.V.row(0).transpose()}, {n - 1, m.V.row(n - 1).transpose()}};
  for (bool fold_free : {false, true}) {
    DeformOptions o;
    o.prevent_flips = fold_free;
    o.max_iterations = 30;
    FrameDeformer d(m, field, {}, a, o);
    const FactorisationCounts c0 = d.factorisations();
    // The same vertices in another order with other positions: same unknowns.
    std::vector<Pin> b = {a[1], a[0]};
    b[0].position += Vec3(0.05, 0.0, 0.0);
    d.set_pins(b);
    EXPECT_EQ(d.factorisations().symbolic, c0.symbolic);
    FrameDeformer fresh_b(m, field, {}, b, o);
    expect_same(d.solve(), fresh_b.solve(), 1.0, "same pinned vertices");
    // Other vertices: the unknowns change, the matrices are factored from scratch.
    const std::vector<Pin> c = {{5, m.V.row(5).transpose() + Vec3(0.0, -0.03, 0.0)},
                                {70, m.V.row(70).transpose()},
                                {n - 3, m.V.row(n - 3).transpose()}};
    d.set_pins(c);
    EXPECT_GT(d.factorisations().symbolic, c0.symbolic);
    FrameDeformer fresh_c(m, field, {}, c, o);
    expect_same(d.solve(), fresh_c.solve(), 1.0, "other pinned vertices");
    // No pins at all: the component gets its anchor back.
    d.set_pins({});
    FrameDeformer fresh_none(m, field, {}, {}, o);
    expect_same(d.solve(), fresh_none.solve(), 1.0, "no pins");
  }
  // Soft pins on an already pinned component keep the unknowns: numeric only.
  DeformOptions soft;
  soft.soft_pins = true;
  soft.max_iterations = 30;
  FrameDeformer d(m, field, {}, a, soft);
  const FactorisationCounts c0 = d.factorisations();
  const std::vector<Pin> more = {a[0], {40, m.V.row(40).transpose() + Vec3(0.02, 0.0, 0.0)}};
  d.set_pins(more);
  EXPECT_EQ(d.factorisations().symbolic, c0.symbolic);
  EXPECT_GT(d.factorisations().numeric, c0.numeric);
  FrameDeformer fresh(m, field, {}, more, soft);
  expect_same(d.solve(), fresh.solve(), 1.0, "soft pins");
}

TEST(FrameDeformerResolve, RepeatedFoldFreeSolvesDoNotDependOnTheLastOne) {
  // A solve that refactors its preconditioner leaves it weighted; the next solve
  // starts from the unweighted one again, as a fresh deformer does.
  const TriMesh m = make_grid(16, 16);
  FrameField field = wavy_field(m, 0.3);
  std::vector<int> weighted;
  for (int f = 0; f < m.num_faces(); ++f) {
    Vec3 c = Vec3::Zero();
    for (int i = 0; i < 3; ++i) c += m.V.row(m.F(f, i)).transpose() / 3.0;
    if ((c.head<2>() - Vec2(0.5, 0.5)).norm() < 0.25) {
      field.W.row(f) << 8.0, 0.0, 0.25;
      weighted.push_back(f);
    }
  }
  std::vector<Pin> pins;
  for (int v = 0; v < m.num_vertices(); ++v)
    if (m.boundary_vertex(v)) pins.push_back({v, m.V.row(v).transpose()});
  DeformOptions o;
  o.prevent_flips = true;
  o.fidelity = 100.0;
  o.max_iterations = 60;
  FrameDeformer d(m, field, weighted, pins, o);
  const DeformResult a = d.solve();
  ASSERT_GT(a.refactorisations, 0);  // else the test shows nothing
  const DeformResult b = d.solve();
  expect_same(a, b, 1.0, "second solve");
}

TEST(FrameDeformerResolve, RejectsBadInputAndStaysUsable) {
  const TriMesh m = make_grid(6, 6);
  const FrameField field = wavy_field(m, 0.2);
  const std::vector<Pin> pins = {{0, m.V.row(0).transpose()}, {7, m.V.row(7).transpose()}};
  DeformOptions o;
  o.prevent_flips = true;
  FrameDeformer d(m, field, {}, pins, o);
  const DeformResult ref = d.solve();
  const Vec3 nan(std::nan(""), 0.0, 0.0);
  EXPECT_THROW(d.set_pin_positions({Vec3::Zero()}), InvalidInput);
  EXPECT_THROW(d.set_pin_positions({nan, Vec3::Zero()}), InvalidInput);
  EXPECT_THROW(d.set_pin_positions({Vec3(0, 0, 1), m.V.row(7).transpose()}), InvalidInput);
  // Vertex 7 moved across vertex 0 inverts the triangles between them.
  EXPECT_THROW(d.set_pin_positions({m.V.row(0).transpose(), Vec3(-1.0, -1.0, 0.0)}), InvalidInput);
  EXPECT_THROW(d.set_pins({{-1, Vec3::Zero()}}), InvalidInput);
  EXPECT_THROW(d.set_pins({{3, Vec3::Zero()}, {3, Vec3::Zero()}}), InvalidInput);
  EXPECT_THROW(d.set_pins({{7, Vec3(-1.0, -1.0, 0.0)}}), InvalidInput);
  EXPECT_THROW(d.set_face_weights(VecXd::Ones(3)), InvalidInput);
  VecXd w = VecXd::Ones(m.num_faces());
  w(4) = 0.0;
  EXPECT_THROW(d.set_face_weights(w), InvalidInput);
  w(4) = std::nan("");
  EXPECT_THROW(d.set_face_weights(w), InvalidInput);
  // Nothing was changed by the refused calls.
  expect_same(d.solve(), ref, 1.0, "after refused calls");
  FrameDeformer moved = std::move(d);
  EXPECT_THROW(d.set_pin_positions({}), InvalidInput);
  EXPECT_THROW(d.set_pins({}), InvalidInput);
  EXPECT_THROW(d.set_face_weights(w), InvalidInput);
  EXPECT_THROW(d.factorisations(), InvalidInput);
}

namespace {

/// Progress callback that, at iteration `at`, has another thread call request_stop()
/// and waits until it has.
struct StopAtIteration {
  FrameDeformer* deformer = nullptr;
  int at = 0;
  int seen = 0;
  std::mutex mutex;
  std::condition_variable cv;
  bool asked = false, stopped = false;

  static void callback(const char*, double, void* user) {
    auto& s = *static_cast<StopAtIteration*>(user);
    std::unique_lock<std::mutex> lock(s.mutex);
    if (++s.seen != s.at) return;
    s.asked = true;
    s.cv.notify_all();
    s.cv.wait(lock, [&] { return s.stopped; });
  }
  void stopper() {
    std::unique_lock<std::mutex> lock(mutex);
    cv.wait(lock, [&] { return asked; });
    deformer->request_stop();
    stopped = true;
    cv.notify_all();
  }
};

}  // namespace

TEST(FrameDeformerResolve, StopFromAnotherThreadEndsALongSolveWithinOneIteration) {
  const TriMesh m = make_grid(16, 16);
  const FrameField field = wavy_field(m, 0.5);
  for (bool fold_free : {false, true}) {
    StopAtIteration s;
    s.at = 7;
    DeformOptions o;
    o.prevent_flips = fold_free;
    o.tolerance = 0.0;  // a long solve: only the cap or the stop ends it
    o.max_iterations = 1000000;
    o.accelerate = false;
    o.progress = &StopAtIteration::callback;
    o.progress_user = &s;
    FrameDeformer d(m, field, {}, {}, o);
    s.deformer = &d;
    std::thread stopper([&] { s.stopper(); });
    const DeformResult r = d.solve();
    stopper.join();
    EXPECT_EQ(r.status, DeformStatus::stopped) << fold_free;
    EXPECT_GE(r.iterations, s.at) << fold_free;
    EXPECT_LE(r.iterations, s.at + 1) << fold_free;
    EXPECT_EQ(s.seen, r.iterations) << fold_free;
    EXPECT_EQ(r.flipped_triangles, 0) << fold_free;
    EXPECT_STREQ(to_string(r.status), "stopped");
    // The request ends with that solve: the next one runs to its own end.
    s.at = -1;
    o.max_iterations = 3;
    FrameDeformer short_run(m, field, {}, {}, o);
    short_run.request_stop();  // made while no solve runs: dropped
    EXPECT_EQ(short_run.solve().status, DeformStatus::iteration_cap) << fold_free;
  }
}
