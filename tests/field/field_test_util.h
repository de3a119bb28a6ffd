#pragma once
// Helpers shared by the field tests.

#include <random>
#include <string>
#include <vector>

#include "framefield/core/frame.h"
#include "framefield/core/mesh_io.h"
#include "framefield/core/tri_mesh.h"
#include "framefield/field/frame_field_interpolation.h"

namespace framefield::test {

inline std::string mesh_path(const std::string& name) {
  return std::string(FRAMEFIELD_SOURCE_DIR) + "/meshes/" + name;
}

// Angle of B1 of face f in the global xy frame of a planar (z = 0, normal +z) mesh.
inline double basis_angle(const TriMesh& m, int f) {
  return std::atan2(m.B1(f, 1), m.B1(f, 0));
}

// 2x2 matrix whose columns are B1, B2 of face f in global xy (planar meshes).
inline Mat2 planar_basis(const TriMesh& m, int f) {
  Mat2 B;
  B << m.B1(f, 0), m.B2(f, 0), m.B1(f, 1), m.B2(f, 1);
  return B;
}

inline VecXd random_angles(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-kPi, kPi);
  VecXd a(n);
  for (int i = 0; i < n; ++i) a(i) = u(rng);
  return a;
}

// Random SPD tensor with eigenvalues in [0.2, 3] and a random orientation.
inline Mat2 random_spd(std::mt19937& rng) {
  std::uniform_real_distribution<double> l(0.2, 3.0), a(0.0, kPi);
  const Mat2 R = rotation(a(rng));
  return R * Eigen::Vector2d(l(rng), l(rng)).asDiagonal() * R.transpose();
}

// Random frames on `count` distinct random faces, in face bases.
inline FrameConstraints random_constraints(const TriMesh& m, int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> face(0, m.num_faces() - 1);
  std::uniform_real_distribution<double> a(0.0, 2 * kPi);
  FrameConstraints c;
  std::vector<char> used(m.num_faces(), 0);
  while (static_cast<int>(c.faces.size()) < count) {
    const int f = face(rng);
    if (used[f]) continue;
    used[f] = 1;
    c.faces.push_back(f);
    c.frames.push_back(random_spd(rng) * rotation(a(rng)));
  }
  return c;
}

}  // namespace framefield::test
