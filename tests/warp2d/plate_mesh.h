#pragma once
// Planar test meshes and constraint files shared by the mesh-warp tests.

#include <string>
#include <vector>

#include "framefield/warp2d/mesh_warp.h"

namespace framefield::test {

/// An n x n grid of cells over [x0, x0 + size] x [y0, y0 + size] (y up, faces
/// counter-clockwise), quads or two triangles per cell; cells whose centre lies in
/// the square `hole` (x_lo, y_lo, x_hi, y_hi) are left out, and so are their unused
/// vertices.
inline framefield::PlanarMesh grid_plate(int n, double size, bool quads, double x0 = 0.0, double y0 = 0.0,
                          const double* hole = nullptr) {
  framefield::PlanarMesh m;
  m.source = "grid";
  std::vector<int> id((n + 1) * (n + 1), -1);
  std::vector<std::vector<int>> cells;
  const double h = size / n;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double cx = x0 + (i + 0.5) * h, cy = y0 + (j + 0.5) * h;
      if (hole && cx > hole[0] && cx < hole[2] && cy > hole[1] && cy < hole[3]) continue;
      cells.push_back({j * (n + 1) + i, j * (n + 1) + i + 1, (j + 1) * (n + 1) + i + 1,
                       (j + 1) * (n + 1) + i});
    }
  int nv = 0;
  for (auto& c : cells)
    for (int& v : c) {
      if (id[v] < 0) id[v] = nv++;
      v = id[v];
    }
  m.V.resize(nv, 3);
  for (int g = 0; g < (n + 1) * (n + 1); ++g)
    if (id[g] >= 0) m.V.row(id[g]) << x0 + (g % (n + 1)) * h, y0 + (g / (n + 1)) * h, 2.5;
  for (const auto& c : cells) {
    if (quads) {
      m.faces.push_back(c);
    } else {
      m.faces.push_back({c[0], c[1], c[2]});
      m.faces.push_back({c[0], c[2], c[3]});
    }
  }
  m.face_tc.assign(m.faces.size(), {});
  return m;
}

inline std::string disk_json(double x, double y, double r, double s, const char* border = "free",
                      const std::string& extra = "") {
  return std::string("{\"version\": 1, \"border\": \"") + border + "\"" + extra +
         ", \"constraints\": [{\"point\": [" + std::to_string(x) + ", " + std::to_string(y) +
         "], \"radius\": " + std::to_string(r) + ", \"scale\": [" + std::to_string(s) + ", " +
         std::to_string(s) + "]}]}";
}

/// Gives every vertex the texture coordinate of its position over the mesh's bounding
/// box, normalised to [0, 1] (v up, as OBJ's vt), shared by the faces that use it.
inline void add_position_texture(framefield::PlanarMesh& m) {
  const framefield::MeshDomain d = framefield::mesh_domain(m);
  m.TC.resize(m.V.rows(), 2);
  for (int v = 0; v < m.V.rows(); ++v) {
    m.TC(v, 0) = (m.V(v, 0) - d.x0) / d.width;
    m.TC(v, 1) = (m.V(v, 1) - d.y0) / d.height;
  }
  m.face_tc = m.faces;
}

}  // namespace framefield::test
