// The hatching of a deformed field: the moved mesh carries the field (J_t f_t), a rest
// "deformation" carries it unchanged, the shift places the mesh, and bad input is refused.

#include "framefield/render/deformed_hatch.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "framefield/core/error.h"
#include "framefield/core/primitives.h"

using namespace framefield;

namespace {

/// A smooth anisotropic field on `m`: W = diag(1 + x, 0.5) turning with the face index.
FrameField test_field(const TriMesh& m) {
  FrameField f;
  f.theta.resize(m.num_faces());
  f.W.resize(m.num_faces(), 3);
  for (int t = 0; t < m.num_faces(); ++t) {
    f.theta(t) = std::fmod(0.01 * t, 1.5);
    f.W.row(t) << 1.2 + 0.3 * std::sin(0.1 * t), 0.1, 0.6;
  }
  return f;
}

double max_frame_difference(const TriMesh& m, const FrameField& a, const FrameField& b) {
  double worst = 0.0;
  for (int t = 0; t < m.num_faces(); ++t) {
    // A cross is defined modulo quarter turns: compare W R(theta) against every label.
    const Mat2 fa = a.frame(t);
    double best = 1e300;
    Mat2 fb = b.frame(t);
    for (int k = 0; k < 4; ++k) {
      best = std::min(best, (fa - fb).norm());
      Mat2 r;
      r << 0.0, -1.0, 1.0, 0.0;
      fb = fb * r;
    }
    worst = std::max(worst, best);
  }
  return worst;
}

}  // namespace

TEST(MoveFrameField, RestPositionsCarryTheFieldUnchanged) {
  const TriMesh m = make_torus(16, 8);
  const FrameField f = test_field(m);
  const MovedFrameField moved = move_frame_field(m, m.V, f);
  EXPECT_EQ(moved.mesh.F, m.F);
  EXPECT_EQ(moved.mesh.V, m.V);
  EXPECT_LE(max_frame_difference(m, f, moved.frames), 1e-9);
}

TEST(MoveFrameField, UniformScalingScalesTheFramesAndTheShiftMovesTheMesh) {
  const TriMesh m = make_icosphere(2);
  const FrameField f = test_field(m);
  const Vec3 shift(3.0, -2.0, 0.5);
  MatXd V = 2.0 * m.V;
  V.rowwise() += shift.transpose();
  const MovedFrameField moved = move_frame_field(m, V, f, shift);
  EXPECT_LE((moved.mesh.V - 2.0 * m.V).cwiseAbs().maxCoeff(), 1e-12);
  for (int t = 0; t < m.num_faces(); ++t) {
    EXPECT_NEAR(moved.mesh.area(t), 4.0 * m.area(t), 1e-12);
    EXPECT_NEAR(std::sqrt(moved.frames.tensor(t).determinant()),
                2.0 * std::sqrt(f.tensor(t).determinant()), 1e-9);
  }
}

TEST(MoveFrameField, TheDrawingsAreThoseOfTheMovedMesh) {
  const TriMesh grid = make_grid(6, 4, 60.0, 40.0);
  const FrameField f = test_field(grid);
  MatXd V = grid.V;
  V.col(0) = 1.5 * V.col(0).array() + 0.2 * V.col(1).array() + 7.0;
  V.col(1) = V.col(1).array() + 5.0;
  const Vec2 origin(4.0, 3.0);
  Image warped(120, 60, 3, PixelType::u8);
  for (auto& byte : warped.data) byte = 200;
  HatchOptions ho;
  ho.spacing = 5.0;
  const MovedFrameField moved = move_frame_field(grid, V, f, Vec3(origin(0), origin(1), 0.0));
  EXPECT_EQ(hatch_deformed_image(warped, grid, V, f, origin, ho).data,
            hatch_image(warped, moved.mesh, moved.frames, ho).data);

  const TriMesh sphere = make_icosphere(2);
  const FrameField g = test_field(sphere);
  HatchRenderOptions ro;
  ro.width = 48;
  ro.supersampling = 1;
  const MatXd W = 0.5 * sphere.V;
  const MovedFrameField small = move_frame_field(sphere, W, g);
  EXPECT_EQ(render_hatched_deformation(sphere, W, g, ro).data,
            render_hatched_mesh(small.mesh, small.frames, ro).data);
}

TEST(MoveFrameField, RefusesBadPositions) {
  const TriMesh m = make_icosphere(1);
  const FrameField f = test_field(m);
  EXPECT_THROW(move_frame_field(m, m.V.topRows(3), f), InvalidInput);
  EXPECT_THROW(move_frame_field(m, m.V.leftCols(2), f), InvalidInput);
  MatXd V = m.V;
  V(2, 1) = std::nan("");
  EXPECT_THROW(move_frame_field(m, V, f), InvalidInput);
  EXPECT_THROW(move_frame_field(m, m.V, f, Vec3(0.0, std::nan(""), 0.0)), InvalidInput);
  V = m.V;
  V.row(m.F(0, 1)) = V.row(m.F(0, 0));  // face 0 collapses
  try {
    move_frame_field(m, V, f);
    ADD_FAILURE() << "a collapsed face was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("deformed mesh: face"), std::string::npos) << e.what();
  }
  FrameField short_field = f;
  short_field.theta.conservativeResize(3);
  EXPECT_THROW(move_frame_field(m, m.V, short_field), InvalidInput);
}
