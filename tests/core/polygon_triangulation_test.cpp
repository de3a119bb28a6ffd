#include "framefield/core/polygon_triangulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <utility>

using namespace framefield;
using Status = PolygonTriangulation::Status;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Corners (x, y, 0) of a 2D outline.
std::vector<Vec3> lift(const std::vector<Vec2>& Q) {
  std::vector<Vec3> P;
  for (const Vec2& q : Q) P.emplace_back(q(0), q(1), 0.0);
  return P;
}

double triangle_area(const std::vector<Vec2>& Q, const std::array<int, 3>& t) {
  const Vec2 e1 = Q[t[1]] - Q[t[0]], e2 = Q[t[2]] - Q[t[0]];
  return 0.5 * (e1(0) * e2(1) - e1(1) * e2(0));
}

double signed_area(const std::vector<Vec2>& Q) {
  double a = 0.0;
  for (size_t i = 0; i < Q.size(); ++i) {
    const Vec2& p = Q[i];
    const Vec2& q = Q[(i + 1) % Q.size()];
    a += p(0) * q(1) - p(1) * q(0);
  }
  return 0.5 * a;
}

// The triangles form a triangulation of the counter-clockwise outline Q: #Q - 2 of them,
// each counter-clockwise with positive area, together covering the polygon's area, with
// every outline edge used once in its own direction and every other edge used once in
// each direction (so they tile a disc bounded by the outline).
void expect_triangulates(const std::vector<Vec2>& Q, const PolygonTriangulation& t) {
  ASSERT_EQ(t.status, Status::ok);
  const int n = static_cast<int>(Q.size());
  ASSERT_EQ(static_cast<int>(t.triangles.size()), n - 2);
  std::map<std::pair<int, int>, int> directed;
  double area = 0.0;
  for (const auto& tri : t.triangles) {
    const double a = triangle_area(Q, tri);
    EXPECT_GT(a, 0.0);
    area += a;
    for (int k = 0; k < 3; ++k) ++directed[{tri[k], tri[(k + 1) % 3]}];
  }
  EXPECT_NEAR(area, signed_area(Q), 1e-9 * std::abs(signed_area(Q)));
  for (const auto& [edge, count] : directed) {
    EXPECT_EQ(count, 1) << edge.first << " " << edge.second;
    const bool outline = edge.second == (edge.first + 1) % n;
    if (!outline) {
      EXPECT_EQ(directed.count({edge.second, edge.first}), 1u);
    }
  }
  for (int i = 0; i < n; ++i) EXPECT_EQ(directed.count({i, (i + 1) % n}), 1u) << i;
}

// A star-shaped polygon with random radii in [0.2, 1].
std::vector<Vec2> random_star(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> radius(0.2, 1.0);
  std::vector<Vec2> Q;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * kPi * i / n, r = radius(rng);
    Q.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  return Q;
}

// A thick spiral band, `turns` turns, n corners (n / 2 on each side).
std::vector<Vec2> spiral(int n, double turns) {
  std::vector<Vec2> Q;
  const int m = n / 2;
  for (int i = 0; i < m; ++i) {  // outer side, outwards
    const double a = 2.0 * kPi * turns * i / (m - 1), r = 2.0 + a;
    Q.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  for (int i = m - 1; i >= 0; --i) {  // inner side, back to the centre
    const double a = 2.0 * kPi * turns * i / (m - 1), r = 1.0 + a;
    Q.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  return Q;
}

// A comb: `teeth` long thin teeth standing on a bar.
std::vector<Vec2> comb(int teeth) {
  std::vector<Vec2> Q;
  Q.emplace_back(0.0, 0.0);
  Q.emplace_back(2.0 * teeth, 0.0);
  for (int k = teeth - 1; k >= 0; --k) {
    Q.emplace_back(2.0 * k + 1.0, 1.0);
    Q.emplace_back(2.0 * k + 1.0, 1000.0);
    Q.emplace_back(2.0 * k, 1000.0);
    Q.emplace_back(2.0 * k, 1.0);
  }
  Q.pop_back();  // the last tooth's foot is the bar's corner (0, 1) -> (0, 0) edge
  return Q;
}

}  // namespace

TEST(PolygonTriangulation, ConvexPolygonIsAFan) {
  std::vector<Vec2> Q;
  for (int i = 0; i < 12; ++i)
    Q.emplace_back(std::cos(2 * kPi * i / 12), std::sin(2 * kPi * i / 12));
  const PolygonTriangulation t = triangulate_polygon(lift(Q));
  expect_triangulates(Q, t);
  for (const auto& tri : t.triangles) EXPECT_EQ(tri[0], 0);
}

TEST(PolygonTriangulation, LargeStarShapedPolygons) {
  for (int n : {1000, 8000, 20000}) {
    SCOPED_TRACE(n);
    const std::vector<Vec2> Q = random_star(n, 7u + n);
    expect_triangulates(Q, triangulate_polygon(lift(Q)));
  }
}

TEST(PolygonTriangulation, SpiralAndComb) {
  const std::vector<Vec2> S = spiral(20000, 5.0);
  ASSERT_GT(signed_area(S), 0.0);
  expect_triangulates(S, triangulate_polygon(lift(S)));
  const std::vector<Vec2> C = comb(2000);
  ASSERT_GT(signed_area(C), 0.0);
  expect_triangulates(C, triangulate_polygon(lift(C)));
}

TEST(PolygonTriangulation, ClockwiseAndTiltedPolygonsFollowTheirNewellNormal) {
  std::vector<Vec2> Q = random_star(500, 3u);
  std::vector<Vec2> R(Q.rbegin(), Q.rend());  // clockwise in (x, y)
  std::vector<Vec3> P;
  for (const Vec2& q : R) P.emplace_back(q(0), q(1), 0.5 * q(0) - 2.0 * q(1));  // a tilted plane
  const PolygonTriangulation t = triangulate_polygon(P);
  ASSERT_EQ(t.status, Status::ok);
  ASSERT_EQ(t.triangles.size(), R.size() - 2);
  // Every triangle's normal agrees with the polygon's (Newell) normal.
  Vec3 newell = Vec3::Zero();
  for (size_t i = 0; i < P.size(); ++i) newell += P[i].cross(P[(i + 1) % P.size()]);
  double area = 0.0;
  for (const auto& tri : t.triangles) {
    const Vec3 n = (P[tri[1]] - P[tri[0]]).cross(P[tri[2]] - P[tri[0]]);
    EXPECT_GT(n.dot(newell), 0.0);
    area += 0.5 * n.norm();
  }
  EXPECT_NEAR(area, 0.5 * newell.norm(), 1e-9 * area);
}

TEST(PolygonTriangulation, AnyScaleOfCoordinatesGivesTheSameTriangles) {
  const std::vector<Vec2> Q = random_star(300, 9u);
  const PolygonTriangulation ref = triangulate_polygon(lift(Q));
  ASSERT_EQ(ref.status, Status::ok);
  // Powers of two from about 1e-301 to 1e301, so that the scaled corners are exact.
  for (int e : {-1000, -500, 500, 1000}) {
    const double scale = std::ldexp(1.0, e);
    std::vector<Vec3> P = lift(Q);
    for (Vec3& p : P) p *= scale;
    const PolygonTriangulation t = triangulate_polygon(P);
    ASSERT_EQ(t.status, Status::ok) << e;
    EXPECT_EQ(t.triangles, ref.triangles) << e;
  }
}

TEST(PolygonTriangulation, CornersOnEdgesGiveNoZeroAreaTriangle) {
  // A square with extra corners along its sides.
  std::vector<Vec2> Q;
  for (int side = 0; side < 4; ++side)
    for (int k = 0; k < 5; ++k) {
      const double s = k / 5.0;
      const Vec2 p[4] = {{s, 0}, {1, s}, {1 - s, 1}, {0, 1 - s}};
      Q.push_back(p[side]);
    }
  expect_triangulates(Q, triangulate_polygon(lift(Q)));
}

TEST(PolygonTriangulation, HoleJoinedByABridgeTouchesItselfAndClips) {
  // Outer square counter-clockwise, a bridge to an inner square walked clockwise, and back:
  // corners 0/10 and 5/9 share positions.
  const std::vector<Vec2> Q = {{0, 0}, {4, 0}, {4, 4}, {0, 4}, {0, 0},   // outer, back to start
                               {1, 1}, {1, 3}, {3, 3}, {3, 1}, {1, 1}};  // bridge, inner (cw)
  const PolygonTriangulation t = triangulate_polygon(lift(Q));
  ASSERT_EQ(t.status, Status::ok);
  double area = 0.0;
  for (const auto& tri : t.triangles) {
    const double a = triangle_area(Q, tri);
    EXPECT_GE(a, 0.0);
    area += a;
  }
  EXPECT_NEAR(area, 16.0 - 4.0, 1e-12);
}

TEST(PolygonTriangulation, RandomCornerOrderIsSelfIntersecting) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int n : {1000, 20000}) {
    SCOPED_TRACE(n);
    std::vector<Vec3> P;
    for (int i = 0; i < n; ++i) P.emplace_back(u(rng), u(rng), u(rng));
    const PolygonTriangulation t = triangulate_polygon(P);
    ASSERT_EQ(t.status, Status::self_intersecting);
    EXPECT_TRUE(t.triangles.empty());
    ASSERT_GE(t.edge_a, 0);
    ASSERT_LT(t.edge_b, n);
    EXPECT_NE(t.edge_a, t.edge_b);
  }
}

TEST(PolygonTriangulation, PentagramNamesTwoEdgesThatReallyCross) {
  std::vector<Vec2> Q;
  for (int i = 0; i < 5; ++i) Q.emplace_back(std::cos(4 * kPi * i / 5), std::sin(4 * kPi * i / 5));
  const PolygonTriangulation t = triangulate_polygon(lift(Q));
  ASSERT_EQ(t.status, Status::self_intersecting);
  // Independent check: the two edges' end points lie on opposite sides of each other.
  auto side = [](const Vec2& a, const Vec2& b, const Vec2& c) {
    return (b(0) - a(0)) * (c(1) - a(1)) - (b(1) - a(1)) * (c(0) - a(0));
  };
  const Vec2 &a = Q[t.edge_a], &b = Q[(t.edge_a + 1) % 5];
  const Vec2 &c = Q[t.edge_b], &d = Q[(t.edge_b + 1) % 5];
  EXPECT_LT(side(a, b, c) * side(a, b, d), 0.0);
  EXPECT_LT(side(c, d, a) * side(c, d, b), 0.0);
}

TEST(PolygonTriangulation, DegenerateAndOversizedPolygonsAreNamed) {
  EXPECT_EQ(triangulate_polygon({{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}}).status,
            Status::degenerate);
  // A symmetric bow tie has zero vector area.
  EXPECT_EQ(triangulate_polygon({{0, 0, 0}, {1, 1, 0}, {1, 0, 0}, {0, 1, 0}}).status,
            Status::degenerate);
  const std::vector<Vec2> big = random_star(kMaxPolygonCorners + 1, 5u);
  EXPECT_EQ(triangulate_polygon(lift(big)).status, Status::too_many_corners);
}

TEST(PolygonTriangulation, ShapesThatDefeatTheGridAreRefusedInBoundedWork) {
  // A simple "sun": 10000 rays whose inner corners all crowd within 1e-3 of the centre,
  // so every edge passes through the same few cells.
  std::vector<Vec2> Q;
  const int rays = 10000;
  for (int i = 0; i < rays; ++i) {
    const double a = 2 * kPi * i / rays;
    Q.emplace_back(1e-3 * std::cos(a), 1e-3 * std::sin(a));
    Q.emplace_back(std::cos(a + kPi / rays), std::sin(a + kPi / rays));
  }
  const PolygonTriangulation t = triangulate_polygon(lift(Q));
  EXPECT_EQ(t.status, Status::too_intricate);
  EXPECT_TRUE(t.triangles.empty());
  // The same shape with few rays is triangulated.
  std::vector<Vec2> small;
  for (int i = 0; i < 200; ++i) {
    const double a = 2 * kPi * i / 200;
    small.emplace_back(1e-3 * std::cos(a), 1e-3 * std::sin(a));
    small.emplace_back(std::cos(a + kPi / 200), std::sin(a + kPi / 200));
  }
  expect_triangulates(small, triangulate_polygon(lift(small)));
}
