#pragma once
// Helpers shared by the parametrisation tests: checks every property an integer-grid map
// must have, from its corner UVs alone.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "framefield/core/frame.h"
#include "framefield/core/mesh_io.h"
#include "framefield/core/tri_mesh.h"
#include "framefield/param/integer_grid_map.h"

namespace framefield::test {

inline std::string mesh_path(const std::string& name) {
  return std::string(FRAMEFIELD_SOURCE_DIR) + "/meshes/" + name;
}

// Unit direction at angle a in the basis of face f.
inline Vec3 face_direction(const TriMesh& m, int f, double a) {
  return m.to_world(f, Vec2(std::cos(a), std::sin(a))).normalized();
}

// Every transition exact (uv_g = R^k uv_f + t for both shared endpoints, bit for bit),
// consistent both ways, identity off the cut; singular vertices on integer points.
// Returns the number of flipped UV triangles counted from the corner UVs.
inline int check_integer_grid_map(const TriMesh& m, const IntegerGridMap& map,
                                  const std::string& what) {
  const int nf = m.num_faces();
  EXPECT_EQ(map.corner_uv.rows(), 3 * nf) << what;
  EXPECT_EQ(map.corner_uv.cols(), 2) << what;
  EXPECT_EQ(map.transition_rotation.rows(), nf) << what;
  EXPECT_EQ(map.transition_translation.cols(), 6) << what;
  EXPECT_EQ(map.cut_edge.size(), m.num_edges()) << what;
  if (map.corner_uv.rows() != 3 * nf) return -1;
  EXPECT_TRUE(map.corner_uv.allFinite()) << what;
  int bad = 0;
  for (int f = 0; f < nf; ++f)
    for (int i = 0; i < 3; ++i) {
      const int g = m.TT(f, i);
      if (g < 0) continue;
      const int e = m.FE(f, i);
      const int k = map.transition_rotation(f, i);
      const Vec2 t(map.transition_translation(f, 2 * i), map.transition_translation(f, 2 * i + 1));
      const int j = m.edge_index_in_face(g, e);
      EXPECT_EQ((k + map.transition_rotation(g, j)) % 4, 0) << what << " edge " << e;
      if (!map.cut_edge(e)) {
        EXPECT_EQ(k, 0) << what << " edge " << e;
        EXPECT_EQ(t, Vec2::Zero()) << what << " edge " << e;
      }
      for (int s = 0; s < 2; ++s) {
        const int v = m.F(f, (i + s) % 3);
        int kg = 0;
        while (m.F(g, kg) != v) ++kg;
        const Vec2 a = map.corner_uv.row(3 * f + (i + s) % 3).transpose();
        const Vec2 b = map.corner_uv.row(3 * g + kg).transpose();
        if (b != rotate_quarter(a, k) + t) ++bad;
      }
    }
  EXPECT_EQ(bad, 0) << what << ": inexact transitions";
  int off_grid = 0;
  for (int v : map.singular_vertices) {
    EXPECT_NE(map.vertex_index(v), 0.0) << what;
    for (int f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k)
        if (m.F(f, k) == v) {
          const Vec2 uv = map.corner_uv.row(3 * f + k).transpose();
          if (uv.x() != std::round(uv.x()) || uv.y() != std::round(uv.y())) ++off_grid;
        }
  }
  EXPECT_EQ(off_grid, 0) << what << ": singular corners off the integer grid";
  int flipped = 0;
  for (int f = 0; f < nf; ++f) {
    const Vec2 a = (map.corner_uv.row(3 * f + 1) - map.corner_uv.row(3 * f)).transpose();
    const Vec2 b = (map.corner_uv.row(3 * f + 2) - map.corner_uv.row(3 * f)).transpose();
    if (!(a.x() * b.y() - a.y() * b.x() > 0.0)) ++flipped;
  }
  EXPECT_EQ(flipped, static_cast<int>(map.flipped_faces.size())) << what;
  return flipped;
}

}  // namespace framefield::test
