#include "framefield/core/primitives.h"

#include <cmath>
#include <map>
#include <utility>
#include <vector>

#include "framefield/core/error.h"
#include "framefield/core/frame.h"

namespace framefield {

TriMesh make_grid(int nx, int ny, double width, double height) {
  if (nx < 1 || ny < 1) throw InvalidInput("make_grid: nx and ny must be >= 1");
  MatXd V((nx + 1) * (ny + 1), 3);
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i)
      V.row(j * (nx + 1) + i) << width * i / nx, height * j / ny, 0.0;
  MatXi F(2 * nx * ny, 3);
  int f = 0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = j * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
      F.row(f++) << a, b, d;
      F.row(f++) << a, d, c;
    }
  return make_tri_mesh(V, F, "grid");
}

TriMesh make_torus(int n, int m, double R, double r) {
  if (n < 3 || m < 3) throw InvalidInput("make_torus: n and m must be >= 3");
  MatXd V(n * m, 3);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double u = 2 * kPi * i / n, v = 2 * kPi * j / m;
      V.row(i * m + j) << (R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u),
          r * std::sin(v);
    }
  MatXi F(2 * n * m, 3);
  int f = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const int a = i * m + j, b = ((i + 1) % n) * m + j, c = i * m + (j + 1) % m,
                d = ((i + 1) % n) * m + (j + 1) % m;
      F.row(f++) << a, b, d;
      F.row(f++) << a, d, c;
    }
  return make_tri_mesh(V, F, "torus");
}

TriMesh make_icosphere(int subdivisions) {
  if (subdivisions < 0) throw InvalidInput("make_icosphere: subdivisions must be >= 0");
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vec3> V = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                         {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& v : V) v.normalize();
  std::vector<Eigen::Vector3i> F = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      V.push_back((V[a] + V[b]).normalized());
      const int id = static_cast<int>(V.size()) - 1;
      mid.emplace(key, id);
      return id;
    };
    std::vector<Eigen::Vector3i> G;
    G.reserve(4 * F.size());
    for (const auto& f : F) {
      const int ab = midpoint(f(0), f(1)), bc = midpoint(f(1), f(2)), ca = midpoint(f(2), f(0));
      G.emplace_back(f(0), ab, ca);
      G.emplace_back(f(1), bc, ab);
      G.emplace_back(f(2), ca, bc);
      G.emplace_back(ab, bc, ca);
    }
    F.swap(G);
  }
  MatXd Vm(static_cast<int>(V.size()), 3);
  for (size_t i = 0; i < V.size(); ++i) Vm.row(i) = V[i];
  MatXi Fm(static_cast<int>(F.size()), 3);
  for (size_t i = 0; i < F.size(); ++i) Fm.row(i) = F[i];
  return make_tri_mesh(Vm, Fm, "icosphere");
}

}  // namespace framefield
