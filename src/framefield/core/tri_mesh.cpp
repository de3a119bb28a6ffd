#include "framefield/core/tri_mesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <vector>

#include "framefield/core/error.h"
#include "framefield/core/topology.h"

namespace framefield {
namespace {

constexpr double kPi = 3.14159265358979323846;

double wrap_angle(double a) {
  while (a <= -kPi) a += 2.0 * kPi;
  while (a > kPi) a -= 2.0 * kPi;
  return a;
}

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[x] != x) {
      parent[x] = parent[parent[x]];
      x = parent[x];
    }
    return x;
  }
  void unite(int a, int b) { parent[find(a)] = find(b); }
};

std::string face_name(const ElementNames& names, int f) {
  return names.face ? names.face(f) : "face " + std::to_string(f);
}

std::string vertex_name(const ElementNames& names, int v) {
  return names.vertex ? names.vertex(v) : "vertex " + std::to_string(v);
}

void build_connectivity(TriMesh& m, const std::string& name, const ElementNames& names) {
  const int nf = m.num_faces();
  // Sort the 3F half-edges by their undirected key so that twins are adjacent.
  struct HalfEdge {
    int lo, hi, face, index;
  };
  std::vector<HalfEdge> he;
  he.reserve(3 * nf);
  for (int f = 0; f < nf; ++f)
    for (int i = 0; i < 3; ++i) {
      const int a = m.F(f, i), b = m.F(f, (i + 1) % 3);
      he.push_back({std::min(a, b), std::max(a, b), f, i});
    }
  std::sort(he.begin(), he.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return x.lo != y.lo ? x.lo < y.lo : x.hi != y.hi ? x.hi < y.hi : x.face < y.face;
  });

  std::vector<std::array<int, 2>> ev, ef;
  ev.reserve(he.size() / 2 + 16);
  ef.reserve(he.size() / 2 + 16);
  m.FE.resize(nf, 3);
  m.TT.setConstant(nf, 3, -1);
  for (size_t s = 0; s < he.size();) {
    size_t t = s + 1;
    while (t < he.size() && he[t].lo == he[s].lo && he[t].hi == he[s].hi) ++t;
    const int e = static_cast<int>(ev.size());
    if (t - s > 2)
      throw InvalidInput(name + ": non-manifold edge (" + std::to_string(he[s].lo) + ", " +
                         std::to_string(he[s].hi) + ") is shared by " + std::to_string(t - s) +
                         " faces, first " + face_name(names, he[s].face));
    const HalfEdge& h0 = he[s];
    const int a0 = m.F(h0.face, h0.index);
    const int b0 = m.F(h0.face, (h0.index + 1) % 3);
    ev.push_back({a0, b0});
    ef.push_back({h0.face, -1});
    m.FE(h0.face, h0.index) = e;
    if (t - s == 2) {
      const HalfEdge& h1 = he[s + 1];
      if (m.F(h1.face, h1.index) == a0)
        throw InvalidInput(name + ": " +
                           (names.face ? names.face(h0.face) + " and " + names.face(h1.face)
                                       : "faces " + std::to_string(h0.face) + " and " +
                                             std::to_string(h1.face)) +
                           " are inconsistently oriented across edge (" +
                           std::to_string(h0.lo) + ", " + std::to_string(h0.hi) + ")");
      ef.back()[1] = h1.face;
      m.FE(h1.face, h1.index) = e;
      m.TT(h0.face, h0.index) = h1.face;
      m.TT(h1.face, h1.index) = h0.face;
    }
    s = t;
  }
  const int ne = static_cast<int>(ev.size());
  m.EV.resize(ne, 2);
  m.EF.resize(ne, 2);
  for (int e = 0; e < ne; ++e) {
    m.EV(e, 0) = ev[e][0];
    m.EV(e, 1) = ev[e][1];
    m.EF(e, 0) = ef[e][0];
    m.EF(e, 1) = ef[e][1];
  }

  m.boundary_vertex.setZero(m.num_vertices());
  for (int e = 0; e < ne; ++e)
    if (m.EF(e, 1) < 0) {
      m.boundary_vertex(m.EV(e, 0)) = 1;
      m.boundary_vertex(m.EV(e, 1)) = 1;
    }

  // Non-manifold vertices: the corners around a vertex must form one fan.
  // Corner (f, i) sits at F(f, i); join the corners of a vertex across each interior edge.
  UnionFind uf(3 * nf);
  for (int f = 0; f < nf; ++f)
    for (int i = 0; i < 3; ++i) {
      const int g = m.TT(f, i);
      if (g < 0 || g < f) continue;
      const int a = m.F(f, i), b = m.F(f, (i + 1) % 3);
      for (int j = 0; j < 3; ++j) {
        if (m.F(g, j) == a) uf.unite(3 * f + i, 3 * g + j);
        if (m.F(g, j) == b) uf.unite(3 * f + (i + 1) % 3, 3 * g + j);
      }
    }
  std::vector<int> fan_root(m.num_vertices(), -1);
  for (int f = 0; f < nf; ++f)
    for (int i = 0; i < 3; ++i) {
      const int v = m.F(f, i);
      const int r = uf.find(3 * f + i);
      if (fan_root[v] < 0)
        fan_root[v] = r;
      else if (fan_root[v] != r)
        throw InvalidInput(name + ": non-manifold " + vertex_name(names, v) +
                           " (its faces form more than one fan; " + face_name(names, f) + ")");
    }
}

void compute_transport(TriMesh& m) {
  m.transport.setZero(m.num_edges());
  for (int e = 0; e < m.num_edges(); ++e) {
    const int f0 = m.EF(e, 0), f1 = m.EF(e, 1);
    if (f1 < 0) continue;
    const Vec3 d = (m.V.row(m.EV(e, 1)) - m.V.row(m.EV(e, 0))).transpose();
    const Vec2 d0 = m.to_local(f0, d), d1 = m.to_local(f1, d);
    m.transport(e) = wrap_angle(std::atan2(d0(1), d0(0)) - std::atan2(d1(1), d1(0)));
  }
}

}  // namespace

double TriMesh::bbox_diagonal() const {
  if (V.rows() == 0) return 0.0;
  return (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
}

Vec2 TriMesh::to_local(int f, const Vec3& v) const {
  return Vec2(v.dot(B1.row(f)), v.dot(B2.row(f)));
}

Vec3 TriMesh::to_world(int f, const Vec2& c) const {
  return c(0) * B1.row(f).transpose() + c(1) * B2.row(f).transpose();
}

Mat2 TriMesh::local_edges(int f) const {
  const Vec3 p0 = V.row(F(f, 0)), p1 = V.row(F(f, 1)), p2 = V.row(F(f, 2));
  Mat2 E;
  E.col(0) = to_local(f, p1 - p0);
  E.col(1) = to_local(f, p2 - p0);
  return E;
}

int TriMesh::edge_index_in_face(int f, int e) const {
  for (int i = 0; i < 3; ++i)
    if (FE(f, i) == e) return i;
  return -1;
}

void update_geometry(TriMesh& m, const std::string& name) {
  const int nf = m.num_faces();
  m.N.resize(nf, 3);
  m.B1.resize(nf, 3);
  m.B2.resize(nf, 3);
  m.area.resize(nf);
  const double diag = m.bbox_diagonal();
  const double min_area = 1e-14 * diag * diag;
  for (int f = 0; f < nf; ++f) {
    const Vec3 p0 = m.V.row(m.F(f, 0)), p1 = m.V.row(m.F(f, 1)), p2 = m.V.row(m.F(f, 2));
    const Vec3 c = (p1 - p0).cross(p2 - p0);
    const double twice_area = c.norm();
    if (!(0.5 * twice_area > min_area))
      throw InvalidInput(name + ": face " + std::to_string(f) + " is degenerate (area " +
                         std::to_string(0.5 * twice_area) + ")");
    const Vec3 n = c / twice_area;
    const Vec3 e1 = (p1 - p0).normalized();
    m.N.row(f) = n;
    m.B1.row(f) = e1;
    m.B2.row(f) = n.cross(e1);
    m.area(f) = 0.5 * twice_area;
  }
  compute_transport(m);
}

void rotate_face_bases(TriMesh& m, const VecXd& angles) {
  if (angles.size() != m.num_faces())
    throw InvalidInput("rotate_face_bases: angles must have #F = " + std::to_string(m.num_faces()) +
                       " entries, got " + std::to_string(angles.size()));
  for (int f = 0; f < m.num_faces(); ++f)
    if (!std::isfinite(angles(f)))
      throw InvalidInput("rotate_face_bases: angles(" + std::to_string(f) + ") is not finite");
  for (int f = 0; f < m.num_faces(); ++f) {
    const Vec3 b1 = m.B1.row(f), b2 = m.B2.row(f), n = m.N.row(f);
    const Vec3 r1 = (std::cos(angles(f)) * b1 + std::sin(angles(f)) * b2).normalized();
    m.B1.row(f) = r1;
    m.B2.row(f) = n.cross(r1);
  }
  compute_transport(m);
}

TriMesh make_tri_mesh(const MatXd& V, const MatXi& F, const std::string& name,
                      const ElementNames& names) {
  if (V.cols() != 3 && V.cols() != 2)
    throw InvalidInput(name + ": vertex array must be #V x 3 (or #V x 2), got " +
                       std::to_string(V.rows()) + " x " + std::to_string(V.cols()));
  if (F.cols() != 3)
    throw InvalidInput(name + ": face array must be #F x 3, got " + std::to_string(F.rows()) +
                       " x " + std::to_string(F.cols()));
  if (F.rows() == 0) throw InvalidInput(name + ": mesh has no faces");
  TriMesh m;
  m.V.setZero(V.rows(), 3);
  m.V.leftCols(V.cols()) = V;
  m.F = F;
  for (int v = 0; v < m.V.rows(); ++v)
    if (!m.V.row(v).allFinite())
      throw InvalidInput(name + ": " + vertex_name(names, v) + " has a non-finite coordinate");
  const int nv = static_cast<int>(m.V.rows());
  for (int f = 0; f < m.F.rows(); ++f) {
    for (int i = 0; i < 3; ++i)
      if (m.F(f, i) < 0 || m.F(f, i) >= nv)
        throw InvalidInput(name + ": " + face_name(names, f) + " refers to vertex " +
                           std::to_string(m.F(f, i)) + ", out of range [0, " + std::to_string(nv) +
                           ")");
    if (m.F(f, 0) == m.F(f, 1) || m.F(f, 1) == m.F(f, 2) || m.F(f, 2) == m.F(f, 0))
      throw InvalidInput(name + ": " + face_name(names, f) + " repeats a vertex");
  }
  build_connectivity(m, name, names);
  update_geometry(m, name);
  return m;
}

int count_components(const TriMesh& m) {
  return face_components(m).count();
}

int euler_characteristic(const TriMesh& m) {
  std::vector<char> used(m.num_vertices(), 0);
  for (int f = 0; f < m.num_faces(); ++f)
    for (int i = 0; i < 3; ++i) used[m.F(f, i)] = 1;
  const int nv = static_cast<int>(std::count(used.begin(), used.end(), 1));
  return nv - m.num_edges() + m.num_faces();
}

int count_boundary_loops(const TriMesh& m) {
  // Union the two vertices of every boundary edge; each loop is one set.
  UnionFind uf(m.num_vertices());
  std::vector<char> on(m.num_vertices(), 0);
  for (int e = 0; e < m.num_edges(); ++e)
    if (m.EF(e, 1) < 0) {
      uf.unite(m.EV(e, 0), m.EV(e, 1));
      on[m.EV(e, 0)] = on[m.EV(e, 1)] = 1;
    }
  int n = 0;
  for (int v = 0; v < m.num_vertices(); ++v)
    if (on[v] && uf.find(v) == v) ++n;
  return n;
}

}  // namespace framefield
