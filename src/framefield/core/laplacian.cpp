#include "framefield/core/laplacian.h"

#include <vector>

namespace framefield {

SpMat cotan_laplacian(const TriMesh& m) {
  std::vector<Triplet> t;
  t.reserve(12 * m.num_faces());
  for (int f = 0; f < m.num_faces(); ++f) {
    for (int i = 0; i < 3; ++i) {
      const int a = m.F(f, i), b = m.F(f, (i + 1) % 3), c = m.F(f, (i + 2) % 3);
      const Vec3 u = m.V.row(b) - m.V.row(a), v = m.V.row(c) - m.V.row(a);
      // cot of the angle at a, opposite to edge (b, c).
      const double w = 0.5 * u.dot(v) / u.cross(v).norm();
      t.emplace_back(b, c, -w);
      t.emplace_back(c, b, -w);
      t.emplace_back(b, b, w);
      t.emplace_back(c, c, w);
    }
  }
  SpMat K(m.num_vertices(), m.num_vertices());
  K.setFromTriplets(t.begin(), t.end());
  return K;
}

SpMat uniform_laplacian(const TriMesh& m) {
  std::vector<Triplet> t;
  t.reserve(4 * m.num_edges());
  for (int e = 0; e < m.num_edges(); ++e) {
    const int a = m.EV(e, 0), b = m.EV(e, 1);
    t.emplace_back(a, b, -1.0);
    t.emplace_back(b, a, -1.0);
    t.emplace_back(a, a, 1.0);
    t.emplace_back(b, b, 1.0);
  }
  SpMat L(m.num_vertices(), m.num_vertices());
  L.setFromTriplets(t.begin(), t.end());
  return L;
}

VecXd vertex_areas(const TriMesh& m) {
  VecXd a = VecXd::Zero(m.num_vertices());
  for (int f = 0; f < m.num_faces(); ++f)
    for (int i = 0; i < 3; ++i) a(m.F(f, i)) += m.area(f) / 3.0;
  return a;
}

VecXd face_edge_weights(const TriMesh& m, FaceWeights kind) {
  VecXd w = VecXd::Zero(m.num_edges());
  for (int e = 0; e < m.num_edges(); ++e) {
    const int f0 = m.EF(e, 0), f1 = m.EF(e, 1);
    if (f1 < 0) continue;
    if (kind == FaceWeights::uniform) {
      w(e) = 1.0;
      continue;
    }
    Vec3 c0 = Vec3::Zero(), c1 = Vec3::Zero();
    for (int i = 0; i < 3; ++i) {
      c0 += m.V.row(m.F(f0, i)).transpose() / 3.0;
      c1 += m.V.row(m.F(f1, i)).transpose() / 3.0;
    }
    const double len = (m.V.row(m.EV(e, 1)) - m.V.row(m.EV(e, 0))).norm();
    w(e) = len / (c0 - c1).norm();
  }
  return w;
}

SpMat face_laplacian(const TriMesh& m, FaceWeights kind) {
  const VecXd w = face_edge_weights(m, kind);
  std::vector<Triplet> t;
  t.reserve(4 * m.num_edges());
  for (int e = 0; e < m.num_edges(); ++e) {
    const int f0 = m.EF(e, 0), f1 = m.EF(e, 1);
    if (f1 < 0) continue;
    t.emplace_back(f0, f1, -w(e));
    t.emplace_back(f1, f0, -w(e));
    t.emplace_back(f0, f0, w(e));
    t.emplace_back(f1, f1, w(e));
  }
  SpMat L(m.num_faces(), m.num_faces());
  L.setFromTriplets(t.begin(), t.end());
  return L;
}

}  // namespace framefield
