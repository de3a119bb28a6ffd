#include "framefield/render/hatch_uv.h"

#include <gtest/gtest.h>

#include "framefield/core/error.h"
#include "framefield/core/primitives.h"

using namespace framefield;

namespace {
FrameField constant_field(const TriMesh& mesh, const Mat2& world_frame) {
  MatXd U(mesh.num_faces(), 3), V(mesh.num_faces(), 3);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    U.row(f) << world_frame(0, 0), world_frame(1, 0), 0.0;
    V.row(f) << world_frame(0, 1), world_frame(1, 1), 0.0;
  }
  return frame_field_from_vectors(mesh, U, V);
}
}  // namespace

TEST(HatchUV, ConstantFieldHasNoSeamsAndReproducesTheInverseFrame) {
  const TriMesh mesh = make_grid(6, 5, 60.0, 50.0);
  Mat2 frame;
  frame << 2.0, 0.5, 0.3, 1.0;
  const double scale = 4.0;
  const HatchUV uv = hatch_uv(mesh, constant_field(mesh, frame), scale);
  for (int l = 0; l < 2; ++l) {
    EXPECT_EQ(uv.layer[l].num_seams, 0);
    // The gradient of the hatch coordinates is (s F R(k pi/2))^-1 in every face.
    for (int f = 0; f < mesh.num_faces(); ++f) {
      Mat2 E, D;
      for (int i = 0; i < 2; ++i) {
        E.col(i) = (mesh.V.row(mesh.F(f, i + 1)) - mesh.V.row(mesh.F(f, 0))).head<2>().transpose();
        D.col(i) << uv.layer[l].UV(f, 2 * i + 2) - uv.layer[l].UV(f, 0),
            uv.layer[l].UV(f, 2 * i + 3) - uv.layer[l].UV(f, 1);
      }
      const Mat2 grad = D * E.inverse();
      bool found = false;
      for (int k = 0; k < 4; ++k) {
        const Mat2 G = scale * frame * rotation(k * 0.5 * kPi);
        if ((grad - G.inverse()).norm() < 1e-9) found = true;
      }
      EXPECT_TRUE(found) << "face " << f;
      // One quarter turn for the whole (seamless) layer.
      EXPECT_EQ(uv.layer[l].turns(f), uv.layer[l].turns(0));
    }
  }
}

TEST(HatchUV, CurlyFieldGetsSeamsAlongItsLines) {
  // Spacing that grows along x: the lines along x must diverge, so they cannot all
  // be continuous. Layer 0 (lines along x) should cut mostly along horizontal edges.
  const int n = 20;
  const TriMesh mesh = make_grid(n, n, 1.0, 1.0);
  MatXd U(mesh.num_faces(), 3), V(mesh.num_faces(), 3);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const double x =
        (mesh.V(mesh.F(f, 0), 0) + mesh.V(mesh.F(f, 1), 0) + mesh.V(mesh.F(f, 2), 0)) / 3;
    U.row(f) << 1.0, 0.0, 0.0;
    V.row(f) << 0.0, 1.0 + 2.0 * x, 0.0;
  }
  const HatchUV uv = hatch_uv(mesh, frame_field_from_vectors(mesh, U, V), 0.05);
  const HatchLayerUV& layer = uv.layer[0];
  EXPECT_GT(layer.num_seams, 0);
  int horizontal = 0, other = 0;
  for (int e = 0; e < mesh.num_edges(); ++e) {
    if (!layer.seam(e)) continue;
    const Vec3 d = mesh.V.row(mesh.EV(e, 1)) - mesh.V.row(mesh.EV(e, 0));
    (std::abs(d(1)) < 1e-12 ? horizontal : other) += 1;
  }
  EXPECT_GT(horizontal, 3 * other) << horizontal << " horizontal seams, " << other << " others";
}

TEST(HatchUV, QuarterTurnsMatchAcrossEdgesOnACurvedSurface) {
  // On a sphere with the face-basis field, the frames jump between faces by
  // arbitrary angles; the matching must pick the turn whose transported frame is
  // closest, so the combed frames of tree neighbours differ by less than 45 degrees.
  // Both layers share the combing; each has its own tree.
  const TriMesh mesh = make_icosphere(2);
  const FrameField field = identity_frame_field(mesh.num_faces());
  const HatchUV uv = hatch_uv(mesh, field, 0.1);
  EXPECT_EQ(uv.layer[0].turns, uv.layer[1].turns);
  for (const HatchLayerUV& layer : uv.layer) {
    int checked = 0;
    for (int e = 0; e < mesh.num_edges(); ++e) {
      if (!layer.tree(e)) continue;
      EXPECT_EQ(layer.seam(e), 0);
      const int f0 = mesh.EF(e, 0), f1 = mesh.EF(e, 1);
      const double a0 = layer.turns(f0) * 0.5 * kPi + field.theta(f0);
      const double a1 = layer.turns(f1) * 0.5 * kPi + field.theta(f1) + mesh.transport(e);
      EXPECT_LE(std::abs(wrap_centered(a0 - a1, 2.0 * kPi)), 0.25 * kPi + 1e-9) << "edge " << e;
      ++checked;
    }
    EXPECT_EQ(checked, mesh.num_faces() - 1);  // a spanning tree of the closed sphere
  }
}

TEST(HatchUV, BadInputThrowsNamingTheArgument) {
  const TriMesh mesh = make_grid(2, 2);
  FrameField field = identity_frame_field(mesh.num_faces());
  EXPECT_THROW(hatch_uv(mesh, field, 0.0), InvalidInput);
  try {
    hatch_uv(mesh, identity_frame_field(3), 1.0);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("field"), std::string::npos);
  }
  field.W(5, 2) = std::nan("");
  try {
    hatch_uv(mesh, field, 1.0);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("face 5"), std::string::npos) << e.what();
  }
  field = identity_frame_field(mesh.num_faces());
  field.W.row(2) << 1.0, 2.0, 1.0;  // indefinite
  EXPECT_THROW(hatch_uv(mesh, field, 1.0), InvalidInput);
}
