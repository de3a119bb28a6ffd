#include "framefield/deform/frame_deformer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <atomic>
#include <chrono>
#include <random>
#include <thread>

#include "framefield/core/error.h"
#include "framefield/core/laplacian.h"
#include "framefield/core/primitives.h"
#include "wavy_field.h"

using namespace framefield;
using framefield::test::wavy_field;

namespace {

/// Constant field (all faces W, theta) given in every face's own basis.
FrameField constant_local_field(int nf, const Mat2& W, double theta = 0.0) {
  FrameField field;
  field.theta.setConstant(nf, theta);
  field.W.resize(nf, 3);
  for (int f = 0; f < nf; ++f) field.W.row(f) << W(0, 0), W(0, 1), W(1, 1);
  return field;
}

/// Field whose tensor is `W_world` in (x, y) on every face of a planar mesh.
FrameField world_tensor_field(const TriMesh& m, const Mat2& W_world, std::mt19937* rng = nullptr) {
  std::uniform_real_distribution<double> u(0.0, 0.5 * kPi);
  FrameField field;
  field.theta.resize(m.num_faces());
  field.W.resize(m.num_faces(), 3);
  for (int f = 0; f < m.num_faces(); ++f) {
    Mat2 B;  // columns: face basis vectors in (x, y)
    B << m.B1(f, 0), m.B2(f, 0), m.B1(f, 1), m.B2(f, 1);
    const Mat2 W = B.transpose() * W_world * B;
    field.W.row(f) << W(0, 0), 0.5 * (W(0, 1) + W(1, 0)), W(1, 1);
    field.theta(f) = rng ? u(*rng) : 0.0;
  }
  return field;
}

double max_abs(const MatXd& A) {
  return A.cwiseAbs().maxCoeff();
}

VecXd edge_lengths(const TriMesh& m, const MatXd& V) {
  VecXd l(m.num_edges());
  for (int e = 0; e < m.num_edges(); ++e) l(e) = (V.row(m.EV(e, 1)) - V.row(m.EV(e, 0))).norm();
  return l;
}

Vec3 area_centroid(const TriMesh& m) {
  const VecXd a = vertex_areas(m);
  return (m.V.transpose() * a) / a.sum();
}

/// Checks that V is exactly c + s (V0 - c), c the area-weighted rest centroid.
void expect_scaled_copy(const TriMesh& m, const MatXd& V, double s, double tol) {
  const Vec3 c = area_centroid(m);
  const double diag = m.bbox_diagonal();
  for (int v = 0; v < m.num_vertices(); ++v) {
    const Vec3 want = c + s * (m.V.row(v).transpose() - c);
    ASSERT_LT((V.row(v).transpose() - want).norm(), tol * diag) << "vertex " << v;
  }
  const VecXd l0 = edge_lengths(m, m.V), l = edge_lengths(m, V);
  EXPECT_LT((l - s * l0).cwiseAbs().maxCoeff(), tol * diag);
}

TriMesh rigidly_moved(const TriMesh& m, const Mat3& R, const Vec3& t) {
  MatXd V = m.V;
  for (int v = 0; v < V.rows(); ++v) V.row(v) = (R * m.V.row(v).transpose() + t).transpose();
  return make_tri_mesh(V, m.F, "moved");
}

Mat3 some_rotation() {
  return (Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized())).toRotationMatrix();
}

}  // namespace

// --- W = I ------------------------------------------------------------------

TEST(FrameDeformer, IdentityFieldLeavesPlanarGridUnchanged) {
  const TriMesh m = make_grid(8, 6, 2.0, 1.5);
  ASSERT_TRUE(is_planar(m));
  for (bool accelerate : {false, true}) {
    DeformOptions o;
    o.accelerate = accelerate;
    const DeformResult r = deform_to_frame_field(m, identity_frame_field(m.num_faces()), {}, {}, o);
    EXPECT_LT(max_abs(r.V - m.V), 1e-9);
    EXPECT_TRUE(r.converged);
    EXPECT_NEAR(r.E_d, 0.0, 1e-9);
    EXPECT_EQ(r.flipped_triangles, 0);
  }
}

TEST(FrameDeformer, IdentityFieldLeavesSurfacesUnchanged) {
  for (const TriMesh& m : {make_icosphere(2), make_torus(16, 8)}) {
    ASSERT_FALSE(is_planar(m));
    const DeformResult r = deform_to_frame_field(m, identity_frame_field(m.num_faces()), {}, {});
    EXPECT_LT(max_abs(r.V - m.V), 1e-9);
    EXPECT_NEAR(r.E_d, 0.0, 1e-9);
    EXPECT_EQ(r.flipped_triangles, 0);
  }
}

// --- W = 2I -----------------------------------------------------------------

TEST(FrameDeformer, DoubleTensorGivesHalfSizePlanarCopy) {
  const TriMesh m = make_grid(10, 7, 3.0, 2.0);
  const FrameField field = constant_local_field(m.num_faces(), 2.0 * Mat2::Identity(), 0.3);
  // Exact for lambda = 0 and, since R vanishes on affine maps, for lambda > 0 too.
  for (double lambda : {0.0, 0.1}) {
    DeformOptions o;
    o.lambda = lambda;
    const DeformResult r = deform_to_frame_field(m, field, {}, {}, o);
    expect_scaled_copy(m, r.V, 0.5, 1e-8);
    EXPECT_NEAR(r.E_d, 0.0, 1e-8);
    EXPECT_LT(max_abs(r.V.col(2)), 1e-15);
  }
}

TEST(FrameDeformer, DoubleTensorGivesHalfSizeSurfaceCopy) {
  for (const TriMesh& m : {make_icosphere(2), make_torus(20, 10)}) {
    DeformOptions o;
    o.lambda = 0.0;
    const DeformResult r = deform_to_frame_field(
        m, constant_local_field(m.num_faces(), 2.0 * Mat2::Identity()), {}, {}, o);
    expect_scaled_copy(m, r.V, 0.5, 1e-8);
    EXPECT_NEAR(r.E_d, 0.0, 1e-8);
    EXPECT_EQ(r.flipped_triangles, 0);
  }
}

// --- Rigid motions ----------------------------------------------------------

TEST(FrameDeformer, RigidMotionOfTheRestShapeChangesNothingRelativeToIt) {
  const TriMesh m = make_torus(24, 12);
  const FrameField field = wavy_field(m, 0.4);
  const Mat3 R = some_rotation();
  const Vec3 t(3.0, -1.0, 2.0);
  const TriMesh moved = rigidly_moved(m, R, t);
  DeformOptions o;
  o.tolerance = 0.0;
  o.max_iterations = 6;  // fewer than it takes to stagnate, so both runs do all of them
  const DeformResult a = deform_to_frame_field(m, field, {}, {}, o);
  const DeformResult b = deform_to_frame_field(moved, field, {}, {}, o);
  ASSERT_EQ(a.iterations, b.iterations);
  // The deformation is not trivial ...
  EXPECT_GT(max_abs(a.V - m.V), 1e-2);
  // ... and is the same shape relative to the moved rest shape.
  for (int v = 0; v < m.num_vertices(); ++v)
    ASSERT_LT((b.V.row(v).transpose() - (R * a.V.row(v).transpose() + t)).norm(), 1e-7)
        << "vertex " << v;
  EXPECT_NEAR(a.E_d, b.E_d, 1e-9);
  EXPECT_NEAR(a.energy.back(), b.energy.back(), 1e-9);
}

TEST(FrameDeformer, InPlaneRigidMotionOfAPlanarMeshChangesNothing) {
  const TriMesh m = make_grid(12, 9, 2.0, 1.5);
  const FrameField field = wavy_field(m, 0.5);
  const Mat3 R = Eigen::AngleAxisd(1.1, Vec3::UnitZ()).toRotationMatrix();
  const TriMesh moved = rigidly_moved(m, R, Vec3(5.0, -3.0, 0.0));
  ASSERT_TRUE(is_planar(moved));
  DeformOptions o;
  o.tolerance = 0.0;
  o.max_iterations = 25;
  const DeformResult a = deform_to_frame_field(m, field, {}, {}, o);
  const DeformResult b = deform_to_frame_field(moved, field, {}, {}, o);
  EXPECT_GT(max_abs(a.V - m.V), 1e-2);
  for (int v = 0; v < m.num_vertices(); ++v)
    ASSERT_LT((b.V.row(v).transpose() - (R * a.V.row(v).transpose() + Vec3(5.0, -3.0, 0.0))).norm(),
              1e-8);
}

TEST(FrameDeformer, ResultDoesNotDriftOrSpinWithoutPins) {
  // A non-trivial deformation placed rigidly: the area-weighted centroid is kept and
  // the best rotation onto the rest shape is the identity.
  const TriMesh m = make_grid(12, 9, 2.0, 1.5);
  const DeformResult r = deform_to_frame_field(m, wavy_field(m, 0.5), {}, {});
  const VecXd a = vertex_areas(m);
  const Vec3 c0 = area_centroid(m), c = (r.V.transpose() * a) / a.sum();
  EXPECT_LT((c - c0).norm(), 1e-12);
  Mat2 H = Mat2::Zero();
  for (int v = 0; v < m.num_vertices(); ++v)
    H += a(v) * (m.V.row(v).head<2>().transpose() - c0.head<2>()) *
         (r.V.row(v).head<2>() - c.head<2>().transpose());
  EXPECT_NEAR(H(1, 0) - H(0, 1), 0.0, 1e-12);  // no residual rotation
  EXPECT_GT(H(0, 0) + H(1, 1), 0.0);
}

// --- Pins -------------------------------------------------------------------

TEST(FrameDeformer, HardPinsLandExactly) {
  const TriMesh m = make_grid(10, 10, 1.0, 1.0);
  const FrameField field = world_tensor_field(m, Mat2(Eigen::Vector2d(0.8, 1.25).asDiagonal()));
  std::vector<Pin> pins = {{0, Vec3(-0.1, -0.05, 0.0)},
                           {10, Vec3(1.2, 0.0, 0.0)},
                           {120, Vec3(1.1, 0.9, 0.0)},
                           {110, Vec3(0.0, 1.0, 0.0)}};
  DeformOptions o;
  o.prevent_flips = false;
  const DeformResult r = deform_to_frame_field(m, field, {}, pins, o);
  for (const Pin& p : pins) EXPECT_EQ(r.V.row(p.vertex), p.position.transpose());
  EXPECT_GT(max_abs(r.V - m.V), 0.05);
  // Same on a surface.
  const TriMesh s = make_icosphere(2);
  const std::vector<Pin> spins = {{0, Vec3(0.1, 1.2, 0.0)}, {5, s.V.row(5).transpose()}};
  const DeformResult rs = deform_to_frame_field(
      s, constant_local_field(s.num_faces(), 1.3 * Mat2::Identity()), {}, spins);
  for (const Pin& p : spins) EXPECT_EQ(rs.V.row(p.vertex), p.position.transpose());
}

TEST(FrameDeformer, SoftPinsLandWithinTolerance) {
  const TriMesh m = make_grid(10, 10, 1.0, 1.0);
  const FrameField field = world_tensor_field(m, Mat2(Eigen::Vector2d(0.8, 1.25).asDiagonal()));
  const std::vector<Pin> pins = {{0, Vec3(-0.1, -0.05, 0.0)}, {120, Vec3(1.1, 0.9, 0.0)}};
  DeformOptions o;
  o.soft_pins = true;
  const DeformResult r = deform_to_frame_field(m, field, {}, pins, o);
  for (const Pin& p : pins) {
    const double err = (r.V.row(p.vertex).transpose() - p.position).norm();
    EXPECT_LT(err, 2e-3);
    EXPECT_GT(err, 0.0);  // a penalty, not a constraint
  }
  // A weaker pin lands farther away.
  o.pin_weight = 1.0;
  const DeformResult w = deform_to_frame_field(m, field, {}, pins, o);
  EXPECT_GT((w.V.row(0).transpose() - pins[0].position).norm(),
            (r.V.row(0).transpose() - pins[0].position).norm());
}

// --- Flips ------------------------------------------------------------------

namespace {
/// A strongly anisotropic squeeze in a disk of a pinned square.
struct SqueezeCase {
  TriMesh mesh = make_grid(24, 24, 1.0, 1.0);
  FrameField field;
  std::vector<int> weighted;
  std::vector<Pin> pins;
  SqueezeCase() {
    field = identity_frame_field(mesh.num_faces());
    const Mat2 Ww = Eigen::Vector2d(8.0, 0.25).asDiagonal();
    const FrameField aniso = world_tensor_field(mesh, Ww);
    for (int f = 0; f < mesh.num_faces(); ++f) {
      Vec3 c = Vec3::Zero();
      for (int i = 0; i < 3; ++i) c += mesh.V.row(mesh.F(f, i)).transpose() / 3.0;
      if ((c.head<2>() - Vec2(0.5, 0.5)).norm() < 0.25) {
        field.W.row(f) = aniso.W.row(f);
        weighted.push_back(f);
      }
    }
    for (int v = 0; v < mesh.num_vertices(); ++v)
      if (mesh.boundary_vertex(v)) pins.push_back({v, mesh.V.row(v).transpose()});
  }
};
}  // namespace

TEST(FrameDeformer, PreventFlipsKeepsEveryTriangleAndDecreasesTheEnergy) {
  SqueezeCase sc;
  DeformOptions o;
  o.fidelity = 100.0;
  o.max_iterations = 200;
  // Without the safeguard this target folds triangles (so the test below means something).
  o.prevent_flips = false;
  const DeformResult free_run = deform_to_frame_field(sc.mesh, sc.field, sc.weighted, sc.pins, o);
  EXPECT_GT(free_run.flipped_triangles, 0);
  for (bool accelerate : {false, true}) {
    o.prevent_flips = true;
    o.accelerate = accelerate;
    const DeformResult r = deform_to_frame_field(sc.mesh, sc.field, sc.weighted, sc.pins, o);
    EXPECT_EQ(r.flipped_triangles, 0);
    EXPECT_EQ(count_flipped_triangles(sc.mesh, r.V), 0);
    ASSERT_FALSE(r.energy.empty());
    EXPECT_LE(r.energy.front(), r.initial_energy);
    for (size_t i = 1; i < r.energy.size(); ++i)
      EXPECT_LE(r.energy[i], r.energy[i - 1] * (1.0 + 1e-12)) << "iteration " << i;
    EXPECT_LT(r.energy.back(), 0.75 * r.initial_energy);
  }
}

TEST(FrameDeformer, PreventFlipsRefusesAFlippedStart) {
  const TriMesh m = make_grid(4, 4);
  DeformOptions o;
  o.prevent_flips = true;
  // Pin vertex 6 (interior) across its neighbours: the start shape is inverted.
  const std::vector<Pin> pins = {{6, Vec3(0.9, 0.9, 0.0)}};
  EXPECT_THROW(FrameDeformer(m, identity_frame_field(m.num_faces()), {}, pins, o), InvalidInput);
}

TEST(FrameDeformer, FoldFreeKeepsTheScaleLawsOnSurfaces) {
  // W = I leaves a surface unchanged and W = 2 I halves it (lambda = 0) with the
  // fold-free solver too: the barrier is zero at these targets.
  const TriMesh s = make_icosphere(2);
  DeformOptions o;
  o.prevent_flips = true;
  o.lambda = 0.0;
  o.tolerance = 1e-12;
  const DeformResult same = deform_to_frame_field(s, identity_frame_field(s.num_faces()), {}, {}, o);
  EXPECT_LT(max_abs(same.V - s.V), 1e-9);
  EXPECT_EQ(same.status, DeformStatus::converged);
  const DeformResult half =
      deform_to_frame_field(s, constant_local_field(s.num_faces(), 2.0 * Mat2::Identity()), {}, {}, o);
  expect_scaled_copy(s, half.V, 0.5, 1e-6);
  EXPECT_EQ(half.flipped_triangles, 0);
}

TEST(FrameDeformer, FoldFreeDoesNotStallOnAPinnedSqueeze) {
  // The squeeze case with every border vertex pinned: a bare step limit lets one
  // triangle collapse and stops; the barrier keeps every face away from zero area
  // and the energy keeps falling until the tolerance is met.
  SqueezeCase sc;
  DeformOptions o;
  o.fidelity = 10.0;
  o.max_iterations = 300;
  o.prevent_flips = true;
  const DeformResult r = deform_to_frame_field(sc.mesh, sc.field, sc.weighted, sc.pins, o);
  EXPECT_EQ(r.flipped_triangles, 0);
  // 32:1 anisotropy inside a pinned square converges slowly; what matters is
  // that the iteration never stalls: every step still lowers the energy.
  EXPECT_NE(r.status, DeformStatus::stalled);
  for (size_t i = 1; i < r.energy.size(); ++i) ASSERT_LE(r.energy[i], r.energy[i - 1]);
  EXPECT_LT(r.energy.back(), 0.98 * r.energy[r.energy.size() / 2]);
  double smallest = 1e300;
  for (int f = 0; f < sc.mesh.num_faces(); ++f) {
    const Mat2 J = face_jacobian(sc.mesh, r.V, f).topRows<2>();
    smallest = std::min(smallest, J.determinant() * sc.field.tensor(f).determinant());
  }
  EXPECT_GT(smallest, 1e-3);
  EXPECT_LT(r.energy.back(), 0.5 * r.initial_energy);
}

TEST(CountFoldedEdges, CountsCreasesBentOver) {
  const TriMesh g = make_grid(4, 4);
  EXPECT_EQ(count_folded_edges(g, g.V), 0);
  MatXd V = g.V;
  V.row(6) << 0.9, 0.9, 0.0;  // drags triangles over their neighbours
  EXPECT_GT(count_folded_edges(g, V), 0);
  const TriMesh s = make_icosphere(2);
  EXPECT_EQ(count_folded_edges(s, 3.0 * s.V), 0);
}

TEST(CountFlippedTriangles, PlanarAndSurfaceDefinitions) {
  const TriMesh g = make_grid(4, 4);
  MatXd V = g.V;
  EXPECT_EQ(count_flipped_triangles(g, V), 0);
  V.row(6) << 0.9, 0.9, 0.0;  // interior vertex dragged over its neighbours
  EXPECT_GT(count_flipped_triangles(g, V), 0);
  // Mirroring the whole planar mesh flips every face.
  MatXd M = g.V;
  M.col(0) *= -1.0;
  EXPECT_EQ(count_flipped_triangles(g, M), g.num_faces());
  EXPECT_EQ(count_flipped_triangles(g, MatXd(g.V.leftCols(2))), 0);

  const TriMesh s = make_icosphere(2);
  MatXd S = s.V;
  for (int v = 0; v < S.rows(); ++v)
    S.row(v) = 0.3 * (some_rotation() * s.V.row(v).transpose()).transpose();
  EXPECT_EQ(count_flipped_triangles(s, S), 0);
  // A dent is not a fold.
  S = s.V;
  S.row(0) *= 0.8;
  EXPECT_EQ(count_flipped_triangles(s, S), 0);
  // Drag one vertex along the sphere past a neighbour: faces fold over their neighbours.
  int nb = -1;
  for (int f = 0; f < s.num_faces() && nb < 0; ++f)
    for (int i = 0; i < 3; ++i)
      if (s.F(f, i) == 0) nb = s.F(f, (i + 1) % 3);
  S = s.V;
  S.row(0) = (s.V.row(0) + 2.0 * (s.V.row(nb) - s.V.row(0))).normalized();
  const int folded = count_flipped_triangles(s, S);
  EXPECT_GT(folded, 0);
  EXPECT_LT(folded, 20);
}

// --- Acceleration -----------------------------------------------------------

TEST(FrameDeformer, AndersonReachesALowerEnergyInTheSameIterations) {
  // Iteration counts below the point where the plain iteration stagnates.
  const std::vector<std::pair<TriMesh, int>> cases = {{make_grid(20, 20, 1.0, 1.0), 12},
                                                      {make_torus(32, 16), 6}};
  for (const auto& [m, iterations] : cases) {
    const FrameField field = wavy_field(m, 0.6);
    DeformOptions o;
    o.tolerance = 0.0;
    o.max_iterations = iterations;
    o.accelerate = false;
    const DeformResult plain = deform_to_frame_field(m, field, {}, {}, o);
    o.accelerate = true;
    const DeformResult fast = deform_to_frame_field(m, field, {}, {}, o);
    ASSERT_EQ(plain.iterations, iterations);
    ASSERT_EQ(fast.iterations, iterations);
    EXPECT_GT(fast.accelerated_steps, 0);
    EXPECT_EQ(plain.accelerated_steps, 0);
    EXPECT_LT(fast.energy.back(), plain.energy.back());
    // The plain local/global energy is monotone.
    for (size_t i = 1; i < plain.energy.size(); ++i)
      EXPECT_LE(plain.energy[i], plain.energy[i - 1] * (1.0 + 1e-12));
  }
}

// --- E_d --------------------------------------------------------------------

TEST(FrameDeformer, RealisableFieldReachesZeroError) {
  const TriMesh m = make_grid(12, 10, 2.0, 1.5);
  Mat2 Ww;
  Ww << 1.3, 0.4, 0.4, 0.7;
  std::mt19937 rng(7);
  const FrameField field = world_tensor_field(m, Ww, &rng);
  EXPECT_GT(deformation_error(m, m.V, field), 0.1);
  const DeformResult r = deform_to_frame_field(m, field, {}, {});
  EXPECT_TRUE(r.converged);
  EXPECT_LT(r.E_d, 1e-6);
  EXPECT_EQ(r.flipped_triangles, 0);
  // The deformed field is then a unit cross field with the nearest cross from the polar split.
  const DeformedField d = deformed_frame_field(m, make_tri_mesh(r.V, m.F), field);
  for (int f = 0; f < m.num_faces(); ++f) {
    EXPECT_LT((d.frames.tensor(f) - Mat2::Identity()).norm(), 1e-5);
    EXPECT_NEAR(std::cos(4.0 * d.cross(f)), std::cos(4.0 * d.frames.theta(f)), 1e-9);
  }
}

TEST(DeformationError, MatchesTheDefinition) {
  const TriMesh m = make_grid(3, 3);
  EXPECT_NEAR(deformation_error(m, m.V, identity_frame_field(m.num_faces())), 0.0, 1e-14);
  // Uniform scaling by 1.5 with W = I: W' = 1.5 I, ||W' - I|| = sqrt(2) / 2.
  EXPECT_NEAR(deformation_error(m, 1.5 * m.V, identity_frame_field(m.num_faces())),
              std::sqrt(2.0) * 0.5, 1e-12);
  // A mirrored mesh keeps its singular values.
  MatXd M = m.V;
  M.col(1) *= -1.0;
  EXPECT_NEAR(deformation_error(m, M, identity_frame_field(m.num_faces())), 0.0, 1e-12);
}

TEST(FaceJacobian, IsTheBasisOnTheRestShapeAndScales) {
  const TriMesh s = make_icosphere(1);
  for (int f = 0; f < s.num_faces(); ++f) {
    const auto J = face_jacobian(s, s.V, f);
    EXPECT_LT((J.col(0) - s.B1.row(f).transpose()).norm(), 1e-12);
    EXPECT_LT((J.col(1) - s.B2.row(f).transpose()).norm(), 1e-12);
    EXPECT_LT((face_jacobian(s, 2.0 * s.V, f) - 2.0 * J).norm(), 1e-12);
  }
  const TriMesh g = make_grid(2, 2);
  const auto J = face_jacobian(g, MatXd(g.V.leftCols(2)), 1);
  EXPECT_NEAR(J(2, 0), 0.0, 0.0);
  EXPECT_NEAR(std::abs(J.topRows<2>().determinant()), 1.0, 1e-12);
}

TEST(IsPlanar, DetectsImageMeshes) {
  const TriMesh g = make_grid(3, 2);
  EXPECT_TRUE(is_planar(g));
  EXPECT_FALSE(is_planar(make_icosphere(0)));
  MatXd V = g.V;
  V(4, 2) = 0.01;
  EXPECT_FALSE(is_planar(make_tri_mesh(V, g.F)));
  MatXi F = g.F;
  F.col(1).swap(F.col(2));  // clockwise: normal -z
  EXPECT_FALSE(is_planar(make_tri_mesh(g.V, F)));
  EXPECT_FALSE(is_planar(TriMesh()));
}

// --- Bad input --------------------------------------------------------------

TEST(FrameDeformer, RejectsBadInput) {
  const TriMesh m = make_grid(3, 3);
  const FrameField ok = identity_frame_field(m.num_faces());
  auto make = [&](const FrameField& field, const std::vector<int>& weighted,
                  const std::vector<Pin>& pins,
                  const DeformOptions& o) { FrameDeformer d(m, field, weighted, pins, o); };
  const DeformOptions def;
  EXPECT_NO_THROW(make(ok, {0}, {{0, m.V.row(0).transpose()}}, def));

  FrameField bad = ok;
  bad.theta.resize(3);
  EXPECT_THROW(make(bad, {}, {}, def), InvalidInput);
  bad = ok;
  bad.W.resize(m.num_faces(), 2);
  EXPECT_THROW(make(bad, {}, {}, def), InvalidInput);
  bad = ok;
  bad.W.conservativeResize(m.num_faces() - 1, 3);
  EXPECT_THROW(make(bad, {}, {}, def), InvalidInput);
  bad = ok;
  bad.W.row(4) << 1.0, 2.0, 1.0;  // indefinite
  try {
    make(bad, {}, {}, def);
    ADD_FAILURE() << "no throw";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("face 4"), std::string::npos) << e.what();
  }
  bad = ok;
  bad.W.row(2) << -1.0, 0.0, -1.0;
  EXPECT_THROW(make(bad, {}, {}, def), InvalidInput);
  bad = ok;
  bad.W(3, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(make(bad, {}, {}, def), InvalidInput);
  bad = ok;
  bad.theta(1) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(make(bad, {}, {}, def), InvalidInput);

  EXPECT_THROW(make(ok, {m.num_faces()}, {}, def), InvalidInput);
  EXPECT_THROW(make(ok, {-1}, {}, def), InvalidInput);
  EXPECT_THROW(make(ok, {}, {{m.num_vertices(), Vec3::Zero()}}, def), InvalidInput);
  EXPECT_THROW(make(ok, {}, {{-1, Vec3::Zero()}}, def), InvalidInput);
  EXPECT_THROW(make(ok, {}, {{1, Vec3(std::nan(""), 0, 0)}}, def), InvalidInput);
  EXPECT_THROW(make(ok, {}, {{1, Vec3::Zero()}, {1, Vec3::Zero()}}, def), InvalidInput);
  EXPECT_THROW(make(ok, {}, {{1, Vec3(0, 0, 1)}}, def), InvalidInput);  // z on a planar mesh

  auto with = [&](auto change) {
    DeformOptions o;
    change(o);
    return o;
  };
  EXPECT_THROW(make(ok, {}, {}, with([](DeformOptions& o) { o.lambda = -0.1; })), InvalidInput);
  EXPECT_THROW(make(ok, {}, {}, with([](DeformOptions& o) { o.lambda = std::nan(""); })),
               InvalidInput);
  EXPECT_THROW(make(ok, {}, {}, with([](DeformOptions& o) { o.fidelity = 0.0; })), InvalidInput);
  EXPECT_THROW(make(ok, {}, {}, with([](DeformOptions& o) { o.fidelity = -2.0; })), InvalidInput);
  EXPECT_THROW(make(ok, {}, {}, with([](DeformOptions& o) { o.max_iterations = -1; })),
               InvalidInput);
  EXPECT_THROW(make(ok, {}, {}, with([](DeformOptions& o) { o.tolerance = -1e-3; })), InvalidInput);
  EXPECT_THROW(make(ok, {}, {}, with([](DeformOptions& o) { o.perturbation = -0.1; })),
               InvalidInput);
  EXPECT_THROW(make(ok, {}, {}, with([](DeformOptions& o) { o.anderson_depth = 0; })),
               InvalidInput);
  EXPECT_THROW(make(ok, {}, {}, with([](DeformOptions& o) { o.pin_weight = 0.0; })), InvalidInput);
  EXPECT_THROW(FrameDeformer(TriMesh(), ok, {}, {}, def), InvalidInput);

  FrameDeformer d(m, ok, {}, {}, def);
  EXPECT_THROW(d.set_field(bad), InvalidInput);
  FrameDeformer moved(std::move(d));
  EXPECT_THROW(d.solve(), InvalidInput);
  EXPECT_NO_THROW(moved.solve());
}

TEST(FrameDeformer, OverflowingTargetsRaiseSolverError) {
  const TriMesh m = make_grid(3, 3);
  // SPD but so small that W^-1 overflows the energy.
  const FrameField tiny = constant_local_field(m.num_faces(), 1e-300 * Mat2::Identity());
  FrameDeformer d(m, tiny, {}, {}, DeformOptions());
  EXPECT_THROW(d.solve(), SolverError);
}

TEST(DeformFunctions, RejectBadInput) {
  const TriMesh m = make_grid(3, 3);
  const FrameField ok = identity_frame_field(m.num_faces());
  EXPECT_THROW(face_jacobian(m, m.V, -1), InvalidInput);
  EXPECT_THROW(face_jacobian(m, m.V, m.num_faces()), InvalidInput);
  EXPECT_THROW(face_jacobian(m, MatXd(m.V.topRows(3)), 0), InvalidInput);
  EXPECT_THROW(face_jacobian(m, MatXd::Zero(m.num_vertices(), 4), 0), InvalidInput);
  EXPECT_THROW(deformation_error(m, MatXd(m.V.topRows(3)), ok), InvalidInput);
  MatXd nan = m.V;
  nan(2, 1) = std::nan("");
  EXPECT_THROW(deformation_error(m, nan, ok), InvalidInput);
  EXPECT_THROW(count_flipped_triangles(m, nan), InvalidInput);
  EXPECT_THROW(count_flipped_triangles(m, MatXd(m.V.topRows(2))), InvalidInput);
  FrameField bad = ok;
  bad.W.row(0) << 0.0, 0.0, 0.0;
  EXPECT_THROW(deformation_error(m, m.V, bad), InvalidInput);
  const TriMesh other = make_grid(4, 3);
  EXPECT_THROW(deformed_frame_field(m, other, ok), InvalidInput);
  MatXi F = m.F;
  F.col(1).swap(F.col(2));
  EXPECT_THROW(deformed_frame_field(m, make_tri_mesh(m.V, F), ok), InvalidInput);
  EXPECT_THROW(deformed_frame_field(m, m, bad), InvalidInput);
  EXPECT_NO_THROW(deformed_frame_field(m, m, ok));
}

TEST(FrameDeformer, SeededPerturbationIsReproducibleAndConverges) {
  const TriMesh m = make_grid(10, 10);
  const FrameField field = world_tensor_field(m, Mat2(Eigen::Vector2d(1.2, 0.8).asDiagonal()));
  DeformOptions o;
  o.perturbation = 0.3;
  o.seed = 5;
  const DeformResult a = deform_to_frame_field(m, field, {}, {}, o);
  const DeformResult b = deform_to_frame_field(m, field, {}, {}, o);
  EXPECT_EQ(a.V, b.V);
  o.seed = 6;
  const DeformResult c = deform_to_frame_field(m, field, {}, {}, o);
  EXPECT_NE(a.initial_energy, c.initial_energy);
  EXPECT_LT(a.E_d, 1e-4);  // the realisable target is found anyway
  o.perturbation = 0.0;
  EXPECT_LT(deform_to_frame_field(m, field, {}, {}, o).initial_energy, a.initial_energy);
}

TEST(FrameDeformer, SolveIsRepeatableAndSetFieldRetargets) {
  const TriMesh m = make_grid(6, 6);
  FrameDeformer d(m, identity_frame_field(m.num_faces()), {}, {}, DeformOptions());
  const DeformResult a = d.solve();
  EXPECT_LT(max_abs(a.V - m.V), 1e-9);
  d.set_field(constant_local_field(m.num_faces(), 2.0 * Mat2::Identity()));
  expect_scaled_copy(m, d.solve().V, 0.5, 1e-8);
  DeformOptions zero;
  zero.max_iterations = 0;
  const DeformResult z =
      deform_to_frame_field(m, identity_frame_field(m.num_faces()), {}, {}, zero);
  EXPECT_EQ(z.iterations, 0);
  EXPECT_LT(max_abs(z.V - m.V), 1e-14);
}

namespace framefield {
namespace {

TEST(FrameDeformer, WarmStartFromTheSolutionReproducesIt) {
  const TriMesh m = make_grid(16, 16);
  const FrameField f = wavy_field(m, 0.4);
  const std::vector<Pin> pins = {{0, m.V.row(0).transpose()},
                                 {m.num_vertices() - 1, m.V.row(m.num_vertices() - 1).transpose()}};
  for (bool fold_free : {false, true}) {
    DeformOptions o;
    o.prevent_flips = fold_free;
    o.tolerance = 1e-10;
    o.max_iterations = 2000;
    FrameDeformer d(m, f, {}, pins, o);
    const DeformResult cold = d.solve();
    ASSERT_EQ(cold.status, DeformStatus::converged) << fold_free;
    const DeformResult warm = d.solve(cold.V);
    // Started at the answer, the solve stays there and needs far fewer iterations.
    EXPECT_LT(max_abs(warm.V - cold.V), 1e-6 * m.bbox_diagonal()) << fold_free;
    EXPECT_LE(warm.iterations, std::max(3, cold.iterations / 4)) << fold_free;
    EXPECT_THROW(d.solve(MatXd::Zero(3, 3)), InvalidInput);
  }
}

TEST(FrameDeformer, WarmStartMovesUnpinnedComponentsBack) {
  // A translated start of an unpinned mesh gives the same answer as a cold start.
  const TriMesh m = make_grid(6, 6);
  const FrameField f = constant_local_field(m.num_faces(), Vec2(1.5, 0.8).asDiagonal());
  DeformOptions o;
  o.prevent_flips = true;
  o.tolerance = 1e-12;
  FrameDeformer d(m, f, {}, {}, o);
  const DeformResult cold = d.solve();
  MatXd start = m.V;
  start.col(0).array() += 5.0;
  const DeformResult warm = d.solve(start);
  EXPECT_LT(max_abs(warm.V - cold.V), 1e-7);
}

}  // namespace
}  // namespace framefield
