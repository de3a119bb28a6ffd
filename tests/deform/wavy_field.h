#pragma once
// A smooth non-trivial frame field for the deformer tests.

#include <cmath>

#include "framefield/core/frame.h"
#include "framefield/core/frame_field.h"
#include "framefield/core/tri_mesh.h"

namespace framefield {
namespace test {

/// A smooth non-trivial field: anisotropy varying with the face centroid.
inline FrameField wavy_field(const TriMesh& m, double amplitude) {
  FrameField field;
  field.theta.resize(m.num_faces());
  field.W.resize(m.num_faces(), 3);
  for (int f = 0; f < m.num_faces(); ++f) {
    Vec3 c = Vec3::Zero();
    for (int i = 0; i < 3; ++i) c += m.V.row(m.F(f, i)).transpose() / 3.0;
    const double s = 1.0 + amplitude * std::sin(3.0 * c.x() + 2.0 * c.y());
    const double t = 1.0 + amplitude * std::cos(2.0 * c.y() - c.z());
    field.W.row(f) << s, 0.2 * amplitude, t;
    field.theta(f) = 0.1 * f;
    field.theta(f) = std::fmod(field.theta(f), 0.5 * kPi);
  }
  return field;
}

}  // namespace test
}  // namespace framefield
