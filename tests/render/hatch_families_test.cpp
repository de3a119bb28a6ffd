// Both hatching families on every face of every shipped mesh, with the fields
// framequad computes for them (the bundled constraint file for bumpy_cube,
// principal curvature for the others): in every face the strokes of layer 0 and
// those of layer 1 must follow the two different frame vectors.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "framefield/core/frame.h"
#include "framefield/core/mesh_io.h"
#include "framefield/core/primitives.h"
#include "framefield/field/constraint_sources.h"
#include "framefield/field/frame_field_interpolation.h"
#include "framefield/render/hatch_uv.h"

using namespace framefield;

namespace {

std::string mesh_path(const std::string& name) {
  return std::string(FRAMEFIELD_SOURCE_DIR) + "/meshes/" + name;
}

double cross2(const Vec2& a, const Vec2& b) {
  return a(0) * b(1) - a(1) * b(0);
}

// Unoriented angle between two lines, in [0, pi/2].
double line_angle(const Vec2& a, const Vec2& b) {
  const double t = std::atan2(std::abs(cross2(a, b)), std::abs(a.dot(b)));
  return t;
}

// Local direction of the strokes of `layer` in face f: layer 0 draws iso-lines of
// u(1), layer 1 those of u(0); a stroke runs where its coordinate is constant.
Vec2 stroke_direction(const TriMesh& mesh, const HatchUV& uv, int layer, int f) {
  const MatXd& U = uv.layer[layer].UV;
  Mat2 D;
  D << U(f, 2) - U(f, 0), U(f, 4) - U(f, 0), U(f, 3) - U(f, 1), U(f, 5) - U(f, 1);
  const Mat2 grad = D * mesh.local_edges(f).inverse();
  const Vec2 g = grad.row(layer == 0 ? 1 : 0).transpose();
  return Vec2(-g(1), g(0));
}

struct FamilyCount {
  int both = 0;  // faces whose two layers follow the two different frame vectors
  int faces = 0;
  double worst = 0;  // largest |angle(strokes 0, strokes 1) - angle(v, w)|, radians
  int first_bad = -1;
};

// Which frame vector (0: v, 1: w) the direction d follows, or -1 if neither.
int followed_vector(const Vec2& d, const Mat2& frame) {
  const double s0 = std::abs(cross2(d, frame.col(0))) / (d.norm() * frame.col(0).norm());
  const double s1 = std::abs(cross2(d, frame.col(1))) / (d.norm() * frame.col(1).norm());
  const double tol = 1e-6;
  if (s0 < tol && s0 <= s1) return 0;
  if (s1 < tol) return 1;
  return -1;
}

FamilyCount count_families(const TriMesh& mesh, const FrameField& field, const HatchUV& uv) {
  FamilyCount c;
  c.faces = mesh.num_faces();
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Mat2 frame = field.frame(f);
    const Vec2 d0 = stroke_direction(mesh, uv, 0, f), d1 = stroke_direction(mesh, uv, 1, f);
    const double err = std::abs(line_angle(d0, d1) - line_angle(frame.col(0), frame.col(1)));
    c.worst = std::max(c.worst, err);
    const int a = followed_vector(d0, frame), b = followed_vector(d1, frame);
    if (a >= 0 && b >= 0 && a != b && err < 1e-6) {
      ++c.both;
    } else if (c.first_bad < 0) {
      c.first_bad = f;
    }
  }
  return c;
}

void expect_both_families(const std::string& name, const TriMesh& mesh,
                          const FrameConstraints& constraints) {
  ASSERT_FALSE(constraints.faces.empty()) << name;
  const FrameField field = interpolate_frame_field(mesh, constraints);
  const HatchUV uv = hatch_uv(mesh, field, 0.1 * mesh.bbox_diagonal());
  const FamilyCount c = count_families(mesh, field, uv);
  std::printf("%s: %d of %d faces (%.1f%%) hatched by both families\n", name.c_str(), c.both,
              c.faces, 100.0 * c.both / c.faces);
  EXPECT_EQ(c.both, c.faces) << name << ": " << c.faces - c.both
                             << " faces show one family only (first: face " << c.first_bad
                             << "); worst angle error " << c.worst << " rad";
}

}  // namespace

TEST(HatchFamilies, EveryFaceOfEveryShippedMeshShowsBothFamilies) {
  const TriMesh cube = read_mesh(mesh_path("bumpy_cube.off"));
  expect_both_families(
      "bumpy_cube", cube,
      read_face_constraints_text(mesh_path("bumpy_cube_frame_constraints.txt"), cube));
  for (const char* name : {"hand.off", "3holes.off", "bunny_npm.off", "decimated_knight.off",
                           "fertility.off", "rocker_arm.off"}) {
    const TriMesh mesh = read_mesh(mesh_path(name));
    expect_both_families(name, mesh, curvature_constraints(mesh));
  }
}

TEST(HatchFamilies, SphereWithAFieldThatTurnsShowsBothFamilies) {
  // The face-basis field turns arbitrarily from face to face, so the combing has to
  // choose a quarter turn almost everywhere.
  const TriMesh mesh = make_icosphere(3);
  FrameField field = identity_frame_field(mesh.num_faces());
  for (int f = 0; f < mesh.num_faces(); ++f) {
    field.theta(f) = wrap_positive(0.37 * f, 0.5 * kPi);
    const Mat2 W = rotation(0.2 * f) * Vec2(1.0, 2.5).asDiagonal() * rotation(-0.2 * f);
    field.W.row(f) << W(0, 0), W(0, 1), W(1, 1);
  }
  const HatchUV uv = hatch_uv(mesh, field, 0.2);
  const FamilyCount c = count_families(mesh, field, uv);
  EXPECT_EQ(c.both, c.faces) << "first bad face " << c.first_bad << ", worst " << c.worst;
}
