#pragma once
// Helpers shared by the field tests.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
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

#ifdef FRAMEFIELD_SHARED_DATA_DIR
// A mesh of the shared data set (FRAMEFIELD_SHARED_DATA_DIR/meshes), or "" when absent
// (FRAMEFIELD_SHARED_DATA in the environment overrides the configured directory).
inline std::string shared_mesh_path(const std::string& name) {
  const char* env = std::getenv("FRAMEFIELD_SHARED_DATA");
  const std::string p = std::string(env ? env : FRAMEFIELD_SHARED_DATA_DIR) + "/meshes/" + name;
  return std::ifstream(p).good() ? p : std::string();
}
#endif

// Open cylinder of radius r along z, height 2: n around, h rings of quads split in two.
inline TriMesh make_cylinder(int n, int h, double r) {
  MatXd V(n * (h + 1), 3);
  for (int j = 0; j <= h; ++j)
    for (int i = 0; i < n; ++i) {
      const double a = 2 * kPi * i / n;
      V.row(j * n + i) << r * std::cos(a), r * std::sin(a), 2.0 * j / h;
    }
  MatXi F(2 * n * h, 3);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * n + i, b = j * n + (i + 1) % n, c = a + n, d = b + n;
      F.row(2 * (j * n + i)) << a, b, d;
      F.row(2 * (j * n + i) + 1) << a, d, c;
    }
  return make_tri_mesh(V, F, "cylinder");
}

// Runs fn and expects an exception of type E whose message holds every one of parts.
template <class E, class Fn>
void expect_error(Fn fn, const std::vector<std::string>& parts) {
  try {
    fn();
    ADD_FAILURE() << "no exception";
  } catch (const E& e) {
    for (const auto& p : parts)
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what() << " lacks " << p;
  }
}

// 1-to-4 midpoint subdivision: the same surface at twice the resolution.
inline TriMesh subdivide_midpoint(const TriMesh& m) {
  const int nv = m.num_vertices(), ne = m.num_edges(), nf = m.num_faces();
  MatXd V(nv + ne, 3);
  V.topRows(nv) = m.V;
  for (int e = 0; e < ne; ++e) V.row(nv + e) = 0.5 * (m.V.row(m.EV(e, 0)) + m.V.row(m.EV(e, 1)));
  MatXi F(4 * nf, 3);
  for (int f = 0; f < nf; ++f) {
    const int a = m.F(f, 0), b = m.F(f, 1), c = m.F(f, 2);
    const int ab = nv + m.FE(f, 0), bc = nv + m.FE(f, 1), ca = nv + m.FE(f, 2);
    F.row(4 * f) << a, ab, ca;
    F.row(4 * f + 1) << ab, b, bc;
    F.row(4 * f + 2) << ca, bc, c;
    F.row(4 * f + 3) << ab, bc, ca;
  }
  return make_tri_mesh(V, F, "subdivided");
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
