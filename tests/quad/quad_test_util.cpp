#include "quad_test_util.h"

#include <cmath>
#include <map>
#include <tuple>

namespace framefield {
namespace test {

namespace {

// A mapped mesh from lists of positions, triangles and their corner UVs.
MappedMesh from_lists(const std::vector<Vec3>& pos, const std::vector<std::array<int, 3>>& tris,
                      const std::vector<std::array<Vec2, 3>>& uvs) {
  MatXd V(pos.size(), 3);
  for (size_t i = 0; i < pos.size(); ++i) V.row(i) = pos[i].transpose();
  MatXi F(tris.size(), 3);
  MatXd UV(3 * tris.size(), 2);
  for (size_t t = 0; t < tris.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      F(t, k) = tris[t][k];
      UV.row(3 * t + k) = uvs[t][k].transpose();
    }
  return {make_tri_mesh(V, F), UV};
}

}  // namespace

MappedMesh mapped_grid(int nx, int ny, double umax, double vmax, const Mat2& B) {
  MatXd V((nx + 1) * (ny + 1), 3);
  MatXd UV((nx + 1) * (ny + 1), 2);
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const Vec2 uv(umax * i / nx, vmax * j / ny);
      const Vec2 x = B * uv;
      V.row(j * (nx + 1) + i) << x.x(), x.y(), 0.0;
      UV.row(j * (nx + 1) + i) = uv.transpose();
    }
  MatXi F(2 * nx * ny, 3);
  int f = 0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = j * (nx + 1) + i, b = a + 1, c = a + nx + 2, d = a + nx + 1;
      F.row(f++) << a, b, c;
      F.row(f++) << a, c, d;
    }
  MappedMesh out{make_tri_mesh(V, F), MatXd(3 * F.rows(), 2)};
  for (int t = 0; t < F.rows(); ++t)
    for (int k = 0; k < 3; ++k) out.corner_uv.row(3 * t + k) = UV.row(F(t, k));
  return out;
}

MatXd corner_uv_of(const TriMesh& mesh, const std::function<Vec2(const Vec3&)>& uv) {
  MatXd out(3 * mesh.num_faces(), 2);
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      out.row(3 * f + k) = uv(mesh.V.row(mesh.F(f, k)).transpose()).transpose();
  return out;
}

MappedMesh cube(int m, int n) {
  struct Side {
    Vec3 o, e1, e2;
  };
  const Side sides[6] = {
      {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 0, 0}, {0, 0, 1}, {0, 1, 0}},
      {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}}, {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}},
      {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}}, {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}},
  };
  std::map<std::tuple<long, long, long>, int> ids;
  std::vector<Vec3> pos;
  std::vector<std::array<int, 3>> tris;
  std::vector<std::array<Vec2, 3>> uvs;
  auto id = [&](const Vec3& p) {
    const auto key =
        std::make_tuple(std::lround(p.x() * m), std::lround(p.y() * m), std::lround(p.z() * m));
    const auto it = ids.find(key);
    if (it != ids.end()) return it->second;
    ids[key] = static_cast<int>(pos.size());
    pos.push_back(p);
    return static_cast<int>(pos.size()) - 1;
  };
  for (const Side& s : sides)
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < m; ++i) {
        Vec2 st[4] = {{double(i) / m, double(j) / m},
                      {double(i + 1) / m, double(j) / m},
                      {double(i + 1) / m, double(j + 1) / m},
                      {double(i) / m, double(j + 1) / m}};
        int v[4];
        for (int k = 0; k < 4; ++k) v[k] = id(s.o + st[k].x() * s.e1 + st[k].y() * s.e2);
        tris.push_back({v[0], v[1], v[2]});
        uvs.push_back({n * st[0], n * st[1], n * st[2]});
        tris.push_back({v[0], v[2], v[3]});
        uvs.push_back({n * st[0], n * st[2], n * st[3]});
      }
  return from_lists(pos, tris, uvs);
}

MappedMesh cylinder(int nt, int nz, double h, int around, int up) {
  MatXd V(nt * (nz + 1), 3);
  for (int j = 0; j <= nz; ++j)
    for (int i = 0; i < nt; ++i) {
      const double a = 2.0 * M_PI * i / nt;
      V.row(j * nt + i) << std::cos(a), std::sin(a), h * j / nz;
    }
  MatXi F(2 * nt * nz, 3);
  MatXd UV(3 * F.rows(), 2);
  int f = 0;
  for (int j = 0; j < nz; ++j)
    for (int i = 0; i < nt; ++i) {
      const int i1 = (i + 1) % nt;
      const int a = j * nt + i, b = j * nt + i1, c = (j + 1) * nt + i1, d = (j + 1) * nt + i;
      const double u0 = double(around) * i / nt, u1 = double(around) * (i + 1) / nt;
      const double v0 = double(up) * j / nz, v1 = double(up) * (j + 1) / nz;
      F.row(f) << a, b, c;
      UV.row(3 * f) << u0, v0;
      UV.row(3 * f + 1) << u1, v0;
      UV.row(3 * f + 2) << u1, v1;
      ++f;
      F.row(f) << a, c, d;
      UV.row(3 * f) << u0, v0;
      UV.row(3 * f + 1) << u1, v1;
      UV.row(3 * f + 2) << u0, v1;
      ++f;
    }
  return {make_tri_mesh(V, F), UV};
}

MappedMesh pillowcase(int nx, int ny, double a, double b) {
  // Each cell is a fan of four triangles around its centre, so that no edge off the seam
  // joins two seam vertices (nx, ny >= 2).
  std::vector<Vec3> pos;
  std::vector<int> top((nx + 1) * (ny + 1)), bottom((nx + 1) * (ny + 1));
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const bool boundary = i == 0 || j == 0 || i == nx || j == ny;
      const Vec3 p(double(i) / nx, double(j) / ny, 0.0);
      top[j * (nx + 1) + i] = static_cast<int>(pos.size());
      pos.push_back(p + Vec3(0, 0, boundary ? 0.0 : 0.3));
      if (boundary) {
        bottom[j * (nx + 1) + i] = top[j * (nx + 1) + i];
      } else {
        bottom[j * (nx + 1) + i] = static_cast<int>(pos.size());
        pos.push_back(p - Vec3(0, 0, 0.3));
      }
    }
  std::vector<std::array<int, 3>> tris;
  std::vector<std::array<Vec2, 3>> uvs;
  for (int side = 0; side < 2; ++side)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const double s = side == 0 ? 1.0 : -1.0;
        const int centre = static_cast<int>(pos.size());
        pos.push_back(Vec3((i + 0.5) / nx, (j + 0.5) / ny, 0.3 * s));
        const Vec2 cuv(a * (i + 0.5) / nx, s * b * (j + 0.5) / ny);
        const int ci[4] = {i, i + 1, i + 1, i}, cj[4] = {j, j, j + 1, j + 1};
        const std::vector<int>& ids = side == 0 ? top : bottom;
        for (int k = 0; k < 4; ++k) {
          int p = k, q = (k + 1) % 4;
          if (side == 1) std::swap(p, q);
          const int vp = ids[cj[p] * (nx + 1) + ci[p]], vq = ids[cj[q] * (nx + 1) + ci[q]];
          tris.push_back({centre, vp, vq});
          uvs.push_back({cuv, Vec2(a * ci[p] / nx, s * b * cj[p] / ny),
                         Vec2(a * ci[q] / nx, s * b * cj[q] / ny)});
        }
      }
  return from_lists(pos, tris, uvs);
}

MappedMesh torus(int nt, int np, int around, int across) {
  MatXd V(nt * np, 3);
  for (int j = 0; j < np; ++j)
    for (int i = 0; i < nt; ++i) {
      const double a = 2.0 * M_PI * i / nt, b = 2.0 * M_PI * j / np;
      const double r = 1.0 + 0.4 * std::cos(b);
      V.row(j * nt + i) << r * std::cos(a), r * std::sin(a), 0.4 * std::sin(b);
    }
  MatXi F(2 * nt * np, 3);
  MatXd UV(3 * F.rows(), 2);
  int f = 0;
  for (int j = 0; j < np; ++j)
    for (int i = 0; i < nt; ++i) {
      const int i1 = (i + 1) % nt, j1 = (j + 1) % np;
      const int q[4] = {j * nt + i, j * nt + i1, j1 * nt + i1, j1 * nt + i};
      const Vec2 uv[4] = {{double(around) * i / nt, double(across) * j / np},
                          {double(around) * (i + 1) / nt, double(across) * j / np},
                          {double(around) * (i + 1) / nt, double(across) * (j + 1) / np},
                          {double(around) * i / nt, double(across) * (j + 1) / np}};
      const int tri[2][3] = {{0, 1, 2}, {0, 2, 3}};
      for (const auto& t : tri) {
        for (int k = 0; k < 3; ++k) {
          F(f, k) = q[t[k]];
          UV.row(3 * f + k) = uv[t[k]].transpose();
        }
        ++f;
      }
    }
  return {make_tri_mesh(V, F), UV};
}

MatXd scramble_charts(const MatXd& corner_uv, unsigned seed) {
  MatXd out = corner_uv;
  unsigned x = seed * 2654435761u + 12345u;
  auto next = [&]() {
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    return x;
  };
  for (Eigen::Index f = 0; f < out.rows() / 3; ++f) {
    const int k = static_cast<int>(next() % 4);
    const Vec2 t(double(next() % 21) - 10.0, double(next() % 21) - 10.0);
    for (int c = 0; c < 3; ++c) {
      Vec2 p = out.row(3 * f + c).transpose();
      for (int i = 0; i < k; ++i) p = Vec2(-p.y(), p.x());
      out.row(3 * f + c) = (p + t).transpose();
    }
  }
  return out;
}

double xy_area(const QuadMesh& q) {
  double total = 0.0;
  auto add = [&](const int* c, size_t n) {
    for (size_t i = 0; i < n; ++i) {
      const int a = c[i], b = c[(i + 1) % n];
      total += 0.5 * (q.V(a, 0) * q.V(b, 1) - q.V(b, 0) * q.V(a, 1));
    }
  };
  for (const auto& f : q.quads) add(f.data(), 4);
  for (const auto& f : q.polygons) add(f.data(), f.size());
  return total;
}

}  // namespace test
}  // namespace framefield
