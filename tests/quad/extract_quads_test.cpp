#include "framefield/quad/extract_quads.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <utility>

#include "quad_test_util.h"

using namespace framefield;
using namespace framefield::test;

namespace {

// Every vertex is B (i, j) for integers 0 <= i <= nu, 0 <= j <= nv, each found once, and
// every quad is a unit cell of that grid, counter-clockwise.
void expect_affine_grid(const QuadExtraction& r, const Mat2& B, int nu, int nv,
                        const std::string& what) {
  const QuadMesh& q = r.mesh;
  EXPECT_EQ(r.stats.quads, nu * nv) << what;
  EXPECT_EQ(r.stats.non_quads, 0) << what;
  ASSERT_EQ(q.num_vertices(), (nu + 1) * (nv + 1)) << what;
  const Mat2 Binv = B.inverse();
  std::set<std::pair<int, int>> seen;
  std::vector<std::pair<int, int>> ij(q.num_vertices());
  for (int i = 0; i < q.num_vertices(); ++i) {
    const Vec2 x = q.V.row(i).head<2>().transpose();
    const Vec2 uv = Binv * x;
    const Vec2 r0 = uv.array().round().matrix();
    EXPECT_LT((B * r0 - x).norm(), 1e-12 * (1 + B.norm())) << what << " vertex " << i;
    EXPECT_EQ(q.V(i, 2), 0.0);
    ij[i] = {int(r0.x()), int(r0.y())};
    EXPECT_TRUE(seen.insert(ij[i]).second) << what << ": grid point found twice";
    EXPECT_GE(ij[i].first, 0);
    EXPECT_LE(ij[i].first, nu);
    EXPECT_GE(ij[i].second, 0);
    EXPECT_LE(ij[i].second, nv);
  }
  for (const auto& f : q.quads) {
    const auto [i0, j0] = ij[f[0]];
    // Corners (i, j), (i+1, j), (i+1, j+1), (i, j+1) up to a cyclic shift.
    int start = -1;
    for (int s = 0; s < 4; ++s) {
      const auto [a, b] = ij[f[s]];
      bool ok = true;
      const int di[4] = {0, 1, 1, 0}, dj[4] = {0, 0, 1, 1};
      for (int k = 0; k < 4; ++k)
        ok = ok && ij[f[(s + k) % 4]] == std::make_pair(a + di[k], b + dj[k]);
      if (ok) start = s;
    }
    EXPECT_GE(start, 0) << what << ": quad at (" << i0 << ", " << j0 << ") is not a unit cell";
  }
  const QuadMeshCheck check = check_quad_mesh(q);
  EXPECT_TRUE(check.valid()) << what << ": " << check.first_problem;
  EXPECT_EQ(check.boundary_edges, 2 * (nu + nv)) << what;
  EXPECT_EQ(r.stats.irregular_vertices, 0) << what;
  EXPECT_NEAR(xy_area(q), nu * nv * B.determinant(), 1e-9 * nu * nv) << what;
}

Vec2 rot90(const Vec2& p, int k) {
  Vec2 x = p;
  for (int i = 0; i < k; ++i) x = Vec2(-x.y(), x.x());
  return x;
}

}  // namespace

TEST(ExtractQuads, AffineMapsOfASquareGiveExactlyTheGridCells) {
  struct Case {
    const char* name;
    Mat2 B;
    int nx, ny, nu, nv;
  };
  Mat2 uniform, aniso, skew, rotated;
  uniform << 0.5, 0, 0, 0.5;
  aniso << 3.0, 0, 0, 0.25;
  skew << 1.0, 0.7, 0.0, 0.8;
  rotated << std::cos(0.3), -std::sin(0.3), std::sin(0.3), std::cos(0.3);
  const Case cases[] = {
      {"uniform, mesh vertices on the grid", uniform, 8, 8, 4, 4},
      {"uniform, mesh off the grid", uniform, 7, 5, 4, 4},
      {"anisotropic", aniso, 9, 4, 6, 3},
      {"skewed", skew, 6, 11, 5, 7},
      {"rotated and skewed, coarse mesh", rotated * skew, 2, 3, 6, 5},
      {"grid points on edge midpoints", uniform, 4, 4, 8, 8},
  };
  for (const Case& c : cases) {
    const MappedMesh m = mapped_grid(c.nx, c.ny, c.nu, c.nv, c.B);
    const QuadExtraction r = extract_quads(m.mesh, m.corner_uv);
    expect_affine_grid(r, c.B, c.nu, c.nv, c.name);
    EXPECT_EQ(r.stats.flipped_uv_triangles, 0);
    EXPECT_EQ(r.stats.broken_edge_traces, 0);
    EXPECT_EQ(r.stats.cone_vertices, 0);
  }
}

TEST(ExtractQuads, VertexLocationsReproduceThePositions) {
  Mat2 B;
  B << 1.0, 0.4, -0.2, 0.9;
  const MappedMesh m = mapped_grid(5, 6, 4, 3, B);
  const QuadExtraction r = extract_quads(m.mesh, m.corner_uv);
  const QuadMesh& q = r.mesh;
  ASSERT_EQ(q.location.size(), size_t(q.num_vertices()));
  for (int i = 0; i < q.num_vertices(); ++i) {
    const SurfacePoint& p = q.location[i];
    ASSERT_GE(p.face, 0);
    EXPECT_NEAR(p.bary.sum(), 1.0, 1e-14);
    EXPECT_GE(p.bary.minCoeff(), -1e-14);
    // The UV of the vertex in its face's chart is an integer point.
    EXPECT_NEAR(q.uv(i, 0), std::round(q.uv(i, 0)), 1e-12);
    EXPECT_NEAR(q.uv(i, 1), std::round(q.uv(i, 1)), 1e-12);
  }
  // Mapped onto a copy of the mesh moved and scaled, the vertices move the same way.
  const MatXd V2 = (2.0 * m.mesh.V).rowwise() + Eigen::RowVector3d(1, 2, 3);
  const MatXd X = map_to_mesh(q, V2, m.mesh.F);
  const MatXd expected = (2.0 * q.V).rowwise() + Eigen::RowVector3d(1, 2, 3);
  EXPECT_LT((X - expected).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(ExtractQuads, TransitionsAcrossACutInsideAPlanarMesh) {
  // The square [0, 4]^2 with the identity map, but the faces right of x = 2 carry their
  // UVs rotated by k * 90 degrees and translated: the same grid seen through a cut.
  for (int k = 1; k < 4; ++k) {
    for (const auto& t : {Vec2(10, -3), Vec2(-5, 7)}) {
      const MappedMesh m = mapped_grid(6, 5, 4, 4, Mat2::Identity());
      MatXd uv = m.corner_uv;
      for (int f = 0; f < m.mesh.num_faces(); ++f) {
        const double cx = (m.mesh.V(m.mesh.F(f, 0), 0) + m.mesh.V(m.mesh.F(f, 1), 0) +
                           m.mesh.V(m.mesh.F(f, 2), 0)) /
                          3.0;
        if (cx > 2.0)
          for (int c = 0; c < 3; ++c)
            uv.row(3 * f + c) = (rot90(uv.row(3 * f + c), k) + t).transpose();
      }
      const QuadExtraction r = extract_quads(m.mesh, uv);
      const std::string what = "k = " + std::to_string(k);
      expect_affine_grid(r, Mat2::Identity(), 4, 4, what);
      EXPECT_EQ(r.stats.cone_vertices, 0) << what;
    }
  }
}

TEST(ExtractQuads, CubeHasSixNSquaredQuadsAndEightValenceThreeVertices) {
  for (const auto& [m, n] :
       {std::pair(1, 1), std::pair(1, 3), std::pair(2, 2), std::pair(2, 3), std::pair(3, 4)}) {
    const MappedMesh c = cube(m, n);
    const QuadExtraction r = extract_quads(c.mesh, c.corner_uv);
    const std::string what = std::to_string(12 * m * m) + " triangles, n = " + std::to_string(n);
    EXPECT_EQ(r.stats.quads, 6 * n * n) << what;
    EXPECT_EQ(r.stats.non_quads, 0) << what;
    EXPECT_EQ(r.stats.cone_vertices, 8) << what;
    EXPECT_EQ(r.stats.irregular_vertices, 8) << what;
    EXPECT_EQ(r.mesh.num_vertices(), 6 * n * n + 2) << what;
    const QuadMeshCheck check = check_quad_mesh(r.mesh);
    EXPECT_TRUE(check.valid()) << what << ": " << check.first_problem;
    EXPECT_EQ(check.boundary_edges, 0) << what;
    EXPECT_EQ(check.interior_edges, 12 * n * n) << what;
    // Every vertex is a point of the cube's n x n x n lattice on its surface.
    for (int i = 0; i < r.mesh.num_vertices(); ++i)
      for (int a = 0; a < 3; ++a) {
        const double x = r.mesh.V(i, a) * n;
        EXPECT_NEAR(x, std::round(x), 1e-12) << what;
      }
  }
}

TEST(ExtractQuads, PillowcaseHasFourHalfTurnCones) {
  // 4 x 2 cells a side (with 2 x 1 the two sides would share the edge 1 x [0, 1] twice).
  const MappedMesh p = pillowcase(3, 2, 4, 2);
  const QuadExtraction r = extract_quads(p.mesh, p.corner_uv);
  EXPECT_EQ(r.stats.cone_vertices, 4);
  EXPECT_EQ(r.stats.quads, 16);
  EXPECT_EQ(r.mesh.num_vertices(), 18);
  EXPECT_EQ(r.stats.irregular_vertices, 4);  // the corners, of valence 2
  const QuadMeshCheck check = check_quad_mesh(r.mesh);
  EXPECT_TRUE(check.valid()) << check.first_problem;
  EXPECT_EQ(check.boundary_edges, 0);
}

TEST(ExtractQuads, TorusWithTwoCutsIsAllRegular) {
  for (const auto& [around, across] : {std::pair(7, 3), std::pair(24, 8), std::pair(10, 5)}) {
    const MappedMesh t = torus(20, 10, around, across);
    const QuadExtraction r = extract_quads(t.mesh, t.corner_uv);
    const std::string what = std::to_string(around) + " x " + std::to_string(across);
    EXPECT_EQ(r.stats.quads, around * across) << what;
    EXPECT_EQ(r.stats.irregular_vertices, 0) << what;
    EXPECT_EQ(r.mesh.num_vertices(), around * across) << what;
    const QuadMeshCheck check = check_quad_mesh(r.mesh);
    EXPECT_TRUE(check.valid()) << what << ": " << check.first_problem;
    EXPECT_EQ(check.boundary_edges, 0) << what;
  }
}

TEST(ExtractQuads, ACutAcrossEveryEdgeChangesNothing) {
  // Every face gets its own chart: every interior edge carries a transition, and every
  // grid point on an edge or a vertex is seen from charts that disagree.
  Mat2 B;
  B << 0.9, 0.3, -0.1, 1.1;
  const MappedMesh m = mapped_grid(7, 6, 5, 4, B);
  const MappedMesh c = cube(2, 3);
  const MappedMesh t = torus(16, 8, 12, 4);
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const std::string what = "seed " + std::to_string(seed);
    expect_affine_grid(extract_quads(m.mesh, scramble_charts(m.corner_uv, seed)), B, 5, 4, what);
    const QuadExtraction rc = extract_quads(c.mesh, scramble_charts(c.corner_uv, seed));
    EXPECT_EQ(rc.stats.quads, 54) << what;
    EXPECT_EQ(rc.stats.irregular_vertices, 8) << what;
    EXPECT_TRUE(check_quad_mesh(rc.mesh).valid()) << what;
    const QuadExtraction rt = extract_quads(t.mesh, scramble_charts(t.corner_uv, seed));
    EXPECT_EQ(rt.stats.quads, 48) << what;
    EXPECT_EQ(rt.stats.irregular_vertices, 0) << what;
    EXPECT_TRUE(check_quad_mesh(rt.mesh).valid()) << what;
  }
}

TEST(ExtractQuads, JitteredMeshesWithVerticesAndEdgesOnTheGrid) {
  // Interior mesh vertices moved at random and rounded to quarters: many of them land on
  // grid points and iso-lines, many edges run along iso-lines or through grid points.
  Mat2 B;
  B << 1.0, 0.25, 0.0, 0.75;
  int tested = 0;
  for (unsigned seed = 1; seed <= 40; ++seed) {
    MappedMesh m = mapped_grid(6, 5, 6, 5, B);
    unsigned x = seed * 747796405u + 2891336453u;
    auto jitter = [&]() {
      x = x * 1664525u + 1013904223u;
      return (double((x >> 8) % 1000) / 1000.0 - 0.5) * 0.7;
    };
    const Mat2 Binv = B.inverse();
    MatXd V = m.mesh.V;
    for (int v = 0; v < V.rows(); ++v) {
      if (m.mesh.boundary_vertex(v)) continue;
      Vec2 uv = Binv * V.row(v).head<2>().transpose();
      uv += Vec2(jitter(), jitter());
      uv = (4.0 * uv).array().round().matrix() / 4.0;
      V.row(v).head<2>() = (B * uv).transpose();
    }
    bool flipped = false;
    for (int f = 0; f < m.mesh.num_faces(); ++f) {
      const Vec2 a = V.row(m.mesh.F(f, 0)).head<2>(), b = V.row(m.mesh.F(f, 1)).head<2>(),
                 c = V.row(m.mesh.F(f, 2)).head<2>();
      flipped = flipped || (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x() <= 1e-9;
    }
    if (flipped) continue;
    ++tested;
    const TriMesh mesh = make_tri_mesh(V, m.mesh.F);
    const MatXd uv = corner_uv_of(mesh, [&](const Vec3& p) { return Vec2(Binv * p.head<2>()); });
    const std::string what = "seed " + std::to_string(seed);
    expect_affine_grid(extract_quads(mesh, uv), B, 6, 5, what);
    expect_affine_grid(extract_quads(mesh, scramble_charts(uv, seed)), B, 6, 5, what + ", cut");
  }
  EXPECT_GE(tested, 10);
}

TEST(ExtractQuads, OpenCylinderKeepsItsBoundaryOnIsolines) {
  for (const auto& [around, up] : {std::pair(8, 5), std::pair(12, 3), std::pair(5, 2)}) {
    const MappedMesh c = cylinder(12, 3, 2.0, around, up);
    const QuadExtraction r = extract_quads(c.mesh, c.corner_uv);
    const std::string what = std::to_string(around) + " x " + std::to_string(up);
    EXPECT_EQ(r.stats.quads, around * up) << what;
    EXPECT_EQ(r.stats.non_quads, 0) << what;
    EXPECT_EQ(r.stats.irregular_vertices, 0) << what;
    EXPECT_EQ(r.mesh.num_vertices(), around * (up + 1)) << what;
    const QuadMeshCheck check = check_quad_mesh(r.mesh);
    EXPECT_TRUE(check.valid()) << what << ": " << check.first_problem;
    EXPECT_EQ(check.boundary_edges, 2 * around) << what;
    for (int i = 0; i < r.mesh.num_vertices(); ++i) {  // z = 2 j / up
      const double j = r.mesh.V(i, 2) * up / 2.0;
      EXPECT_NEAR(j, std::round(j), 1e-12) << what;
    }
  }
}

TEST(ExtractQuads, BoundaryOffTheIsolinesIsClippedAndCovered) {
  // A square rotated and shifted in UV: the grid is clipped by a boundary that follows no
  // iso-line. The faces still tile the square exactly; the cells fully inside are quads.
  for (double angle : {0.0, 0.3, 0.9}) {
    const MappedMesh m = mapped_grid(6, 6, 1, 1, Mat2::Identity());
    const double s = 4.3;
    const Vec2 shift(0.37, 0.61);
    const Mat2 R = Eigen::Rotation2Dd(angle).toRotationMatrix();
    const MatXd uv =
        corner_uv_of(m.mesh, [&](const Vec3& p) { return Vec2(s * R * p.head<2>() + shift); });
    const QuadExtraction r = extract_quads(m.mesh, uv);
    const std::string what = "angle " + std::to_string(angle);
    EXPECT_NEAR(xy_area(r.mesh), 1.0, 1e-12) << what;
    const QuadMeshCheck check = check_quad_mesh(r.mesh);
    EXPECT_EQ(check.non_manifold_edges, 0) << what;
    EXPECT_EQ(check.degenerate_faces, 0) << what;
    EXPECT_EQ(check.unreferenced_vertices, 0) << what;
    EXPECT_EQ(r.stats.broken_edge_traces, 0) << what;
    // Cells [i, i+1] x [j, j+1] whose corners are all inside the square.
    const Mat2 inv = R.transpose() / s;
    int inside = 0;
    for (int i = -10; i < 10; ++i)
      for (int j = -10; j < 10; ++j) {
        bool in = true;
        for (int c = 0; c < 4; ++c) {
          const Vec2 x = inv * (Vec2(i + (c == 1 || c == 2), j + (c >= 2)) - shift);
          in = in && x.minCoeff() > 0 && x.maxCoeff() < 1;
        }
        inside += in;
      }
    EXPECT_GE(r.stats.quads, inside) << what;
    if (angle == 0.0) {  // axis-aligned: every clipped cell is a rectangle, corners kept
      EXPECT_EQ(r.stats.non_quads, 0) << what;
      EXPECT_EQ(r.stats.quads, 25) << what;
    } else {
      EXPECT_GT(r.stats.non_quads, 0) << what;
    }
  }
}

TEST(ExtractQuads, IsolinesThroughBoundaryVertices) {
  // u = x + y / 4 on [0, 4]^2 meshed with unit squares: the boundary x = 0 is no iso-line,
  // but its vertices (0, 0) and (0, 4) lie on u = 0 and u = 1; v = y + 1/2 puts the
  // crossings of the vertical boundaries inside edges, and the top and bottom are no
  // iso-lines either. With a chart per face too.
  const MappedMesh m = mapped_grid(4, 4, 4, 4, Mat2::Identity());
  const MatXd uv =
      corner_uv_of(m.mesh, [](const Vec3& p) { return Vec2(p.x() + 0.25 * p.y(), p.y() + 0.5); });
  for (unsigned seed = 0; seed < 4; ++seed) {
    const QuadExtraction r = extract_quads(m.mesh, seed == 0 ? uv : scramble_charts(uv, seed));
    const std::string what = "seed " + std::to_string(seed);
    EXPECT_NEAR(xy_area(r.mesh), 16.0, 1e-12) << what;
    const QuadMeshCheck check = check_quad_mesh(r.mesh);
    EXPECT_EQ(check.non_manifold_edges + check.degenerate_faces, 0) << what;
    EXPECT_EQ(r.stats.broken_edge_traces, 0) << what;
    // Cells [i, i+1] x [j, j+1] inside y / 4 <= u <= 4 + y / 4 (y = v - 1/2, 0 <= y <= 4).
    int inside = 0;
    for (int j = 1; j <= 3; ++j)
      for (int i = 0; i <= 4; ++i) {
        const double y0 = j - 0.5, y1 = j + 0.5;  // y range of the cell
        inside += i >= y1 / 4 && i + 1 <= 4 + y0 / 4;
      }
    EXPECT_GE(r.stats.quads, inside) << what;
    EXPECT_EQ(r.mesh.num_faces(), 5 * 5) << what;  // u spans 5 columns, v 5 rows
  }
}

TEST(ExtractQuads, FlippedUvTrianglesAreCountedAndSkipped) {
  const MappedMesh m = mapped_grid(8, 8, 4, 4, Mat2::Identity());
  MatXd uv = m.corner_uv;
  // Move the UV of one interior vertex (in every corner, so the map stays seamless) past
  // its neighbours: some of its triangles fold over.
  const int v = 3 * 9 + 3;
  int expected = 0;
  for (int f = 0; f < m.mesh.num_faces(); ++f) {
    for (int c = 0; c < 3; ++c)
      if (m.mesh.F(f, c) == v) uv.row(3 * f + c) += Eigen::RowVector2d(1.3, 0.2);
    const Vec2 a = uv.row(3 * f), b = uv.row(3 * f + 1), c = uv.row(3 * f + 2);
    const double area = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
    expected += area < 0;
  }
  ASSERT_GT(expected, 0);
  QuadExtraction r;
  ASSERT_NO_THROW(r = extract_quads(m.mesh, uv));
  EXPECT_EQ(r.stats.flipped_uv_triangles, expected);
  // The cells away from the fold (it spans about 2 x 2 cells) come out whole.
  EXPECT_GE(r.stats.quads, 8);
  EXPECT_LE(r.stats.quads, 16);
}
