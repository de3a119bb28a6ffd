#include "framefield/warp2d/triangulate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>

#include "framefield/core/error.h"
#include "framefield/core/frame.h"
#include "framefield/warp2d/constraints.h"

using namespace framefield;

namespace {

using Loop = std::vector<Vec2>;

Vec2 vertex(const TriMesh& m, int v) {
  return m.V.row(v).head<2>().transpose();
}

double min_angle_deg(const TriMesh& m, int f) {
  double best = 180.0;
  for (int i = 0; i < 3; ++i) {
    const Vec2 a = vertex(m, m.F(f, i)), b = vertex(m, m.F(f, (i + 1) % 3)),
               c = vertex(m, m.F(f, (i + 2) % 3));
    const Vec2 u = (b - a).normalized(), w = (c - a).normalized();
    best = std::min(best, std::acos(std::clamp(u.dot(w), -1.0, 1.0)) * 180.0 / kPi);
  }
  return best;
}

Loop disk(const Vec2& c, double r, int n = 32) {
  Loop out;
  for (int i = 0; i < n; ++i)
    out.push_back(c + r * Vec2(std::cos(2 * kPi * i / n), std::sin(2 * kPi * i / n)));
  return out;
}

double distance_to_loop(const Loop& l, const Vec2& p) {
  double best = 1e300;
  for (size_t i = 0; i < l.size(); ++i) {
    const Vec2 a = l[i], d = l[(i + 1) % l.size()] - a;
    const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (a + t * d - p).norm());
  }
  return best;
}

int winding(const Loop& l, const Vec2& p) {
  int w = 0;
  for (size_t i = 0; i < l.size(); ++i) {
    const Vec2 a = l[i], b = l[(i + 1) % l.size()];
    const double o = (b - a).x() * (p - a).y() - (b - a).y() * (p - a).x();
    if (a.y() <= p.y() && b.y() > p.y() && o > 0) ++w;
    if (a.y() > p.y() && b.y() <= p.y() && o < 0) --w;
  }
  return w;
}

// Inside the region of a set of loops (nonzero winding), or on a loop.
bool inside_or_on(const std::vector<Loop>& loops, const Vec2& p, double tol = 1e-7) {
  int w = 0;
  for (const Loop& l : loops) {
    if (distance_to_loop(l, p) <= tol) return true;
    w += winding(l, p);
  }
  return w != 0;
}

bool inside(const std::vector<Loop>& loops, const Vec2& p) {
  int w = 0;
  for (const Loop& l : loops) w += winding(l, p);
  return w != 0;
}

bool has_vertex_at(const TriMesh& m, const Vec2& p) {
  for (int v = 0; v < m.num_vertices(); ++v)
    if (vertex(m, v) == p) return true;
  return false;
}

// Every face lies on one side of every region: if its centroid is inside, all
// three vertices are inside or on the outline; if not, none is strictly inside.
void expect_no_face_straddles(const TriMesh& m, const std::vector<Loop>& region) {
  auto on_outline = [&](const Vec2& p) {
    for (const Loop& l : region)
      if (distance_to_loop(l, p) <= 1e-7) return true;
    return false;
  };
  int in = 0, straddling = 0;
  for (int f = 0; f < m.num_faces(); ++f) {
    const Vec2 c = (vertex(m, m.F(f, 0)) + vertex(m, m.F(f, 1)) + vertex(m, m.F(f, 2))) / 3.0;
    const bool c_in = inside(region, c);
    in += c_in;
    for (int i = 0; i < 3; ++i) {
      const Vec2 p = vertex(m, m.F(f, i));
      if (on_outline(p)) continue;
      if (inside(region, p) != c_in) {
        ++straddling;
        break;
      }
    }
  }
  EXPECT_EQ(straddling, 0);
  EXPECT_GT(in, 0);
}

// The smallest angle between constrained segments at each input vertex.
std::vector<Vec2> small_input_angle_vertices(const std::vector<Loop>& outlines, double w, double h,
                                             double bound_deg) {
  std::vector<std::pair<Vec2, Vec2>> segs = {{Vec2(0, 0), Vec2(w, 0)},
                                             {Vec2(w, 0), Vec2(w, h)},
                                             {Vec2(w, h), Vec2(0, h)},
                                             {Vec2(0, h), Vec2(0, 0)}};
  for (const Loop& l : outlines)
    for (size_t i = 0; i < l.size(); ++i) segs.push_back({l[i], l[(i + 1) % l.size()]});
  std::vector<Vec2> out;
  for (const auto& s : segs)
    for (const Vec2& p : {s.first, s.second}) {
      std::vector<Vec2> dirs;
      for (const auto& t : segs) {
        // Directions of all segments through p (as an end point or in their interior).
        const Vec2 d = t.second - t.first;
        const double u = (p - t.first).dot(d) / d.squaredNorm();
        const Vec2 q = t.first + std::clamp(u, 0.0, 1.0) * d;
        if ((q - p).norm() > 1e-9) continue;
        if (u > 1e-12) dirs.push_back(-d.normalized());
        if (u < 1 - 1e-12) dirs.push_back(d.normalized());
      }
      for (size_t i = 0; i < dirs.size(); ++i)
        for (size_t j = i + 1; j < dirs.size(); ++j) {
          const double a = std::acos(std::clamp(dirs[i].dot(dirs[j]), -1.0, 1.0)) * 180 / kPi;
          if (a > 1e-6 && a < bound_deg) out.push_back(p);
        }
    }
  return out;
}

// Every triangle keeps the angle bound except near small input angles: CGAL's
// Mesh_2 protects those by "clusters" (concentric splitting of the segments around
// the apex) and leaves bad triangles there, at the apex or in the apex's first
// shells. "Near" is: a vertex within `radius` of a small-angle vertex.
void expect_min_angle_except_near(const TriMesh& m, double bound_deg,
                                  const std::vector<Vec2>& small, double radius = 0.0) {
  int bad = 0, excused = 0;
  for (int f = 0; f < m.num_faces(); ++f) {
    if (min_angle_deg(m, f) >= bound_deg - 1e-9) continue;
    bool touches = false;
    for (int i = 0; i < 3; ++i)
      for (const Vec2& p : small) touches = touches || (vertex(m, m.F(f, i)) - p).norm() <= radius;
    excused += touches;
    if (!touches) {
      ++bad;
      if (bad < 5)
        ADD_FAILURE() << "face " << f << " has min angle " << min_angle_deg(m, f) << ": ("
                      << vertex(m, m.F(f, 0)).transpose() << "), ("
                      << vertex(m, m.F(f, 1)).transpose() << "), ("
                      << vertex(m, m.F(f, 2)).transpose() << ")";
    }
  }
  EXPECT_EQ(bad, 0);
  EXPECT_LE(excused, 4 * static_cast<int>(small.size()));
}

void expect_count_near(const TriMesh& m, int target) {
  EXPECT_GT(m.num_faces(), 0.75 * target) << "target " << target;
  EXPECT_LT(m.num_faces(), 1.25 * target) << "target " << target;
}

}  // namespace

TEST(Triangulate, DefaultTriangleCount) {
  EXPECT_EQ(default_triangle_count(100, 100), 2000);
  EXPECT_EQ(default_triangle_count(1000, 1000), 10000);
  EXPECT_EQ(default_triangle_count(4096, 4096), 12000);
}

TEST(Triangulate, BadInput) {
  EXPECT_THROW(triangulate_image(0, 10, {}, {}), InvalidInput);
  EXPECT_THROW(triangulate_image(10, std::nan(""), {}, {}), InvalidInput);
  TriangulateOptions o;
  o.target_triangles = -1;
  EXPECT_THROW(triangulate_image(10, 10, {}, {}, o), InvalidInput);
  o = {};
  o.min_angle_deg = 25;
  EXPECT_THROW(triangulate_image(10, 10, {}, {}, o), InvalidInput);
  try {
    triangulate_image(10, 10, {{Vec2(1, 1), Vec2(5, 1), Vec2(5, 11)}}, {});
    ADD_FAILURE() << "no exception";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("outlines[0][2] (5, 11) is outside the image"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(triangulate_image(10, 10, {}, {Vec2(1, std::nan(""))}), InvalidInput);
  EXPECT_THROW(triangulate_image(10, 10, {}, {Vec2(-1, 1)}), InvalidInput);
}

TEST(Triangulate, RectangleIsCoveredCounterClockwiseWithGoodAngles) {
  const TriMesh m = triangulate_image(200, 120, {}, {});
  expect_count_near(m, 2000);
  EXPECT_NEAR(m.total_area(), 200 * 120, 1e-6);
  for (int f = 0; f < m.num_faces(); ++f) {
    EXPECT_NEAR(m.N(f, 2), 1.0, 1e-12);  // counter-clockwise in (x, y)
    EXPECT_GE(min_angle_deg(m, f), 20.0 - 1e-9);
  }
  EXPECT_EQ(m.V.col(2).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(count_boundary_loops(m), 1);
  for (const Vec2& c : {Vec2(0, 0), Vec2(200, 0), Vec2(200, 120), Vec2(0, 120)})
    EXPECT_TRUE(has_vertex_at(m, c));
  // The boundary is the rectangle.
  for (int v = 0; v < m.num_vertices(); ++v)
    if (m.boundary_vertex(v)) {
      const Vec2 p = vertex(m, v);
      EXPECT_TRUE(p.x() == 0 || p.y() == 0 || p.x() == 200 || p.y() == 120) << p.transpose();
    }
}

TEST(Triangulate, OutlinesAndPinsBecomeVertices) {
  const std::vector<Loop> outlines = {disk(Vec2(300, 200), 80), disk(Vec2(600, 400), 50, 24)};
  const std::vector<Vec2> pins = {Vec2(10.25, 17.5), Vec2(300, 200), Vec2(799, 599)};
  TriangulateOptions o;
  o.target_triangles = 4000;
  const TriMesh m = triangulate_image(800, 600, outlines, pins, o);
  expect_count_near(m, 4000);
  for (const Vec2& p : pins) EXPECT_TRUE(has_vertex_at(m, p)) << p.transpose();
  for (const Loop& l : outlines)
    for (const Vec2& p : l) EXPECT_TRUE(has_vertex_at(m, p)) << p.transpose();
  for (const Loop& l : outlines) expect_no_face_straddles(m, {l});
  // Regular polygons well inside the image: no input angle below 20 degrees.
  expect_min_angle_except_near(m, 20.0, {});
}

TEST(Triangulate, NoFaceStraddlesARegionBorder) {
  const double w = 200, h = 120;
  const ConstraintSet set = parse_constraints(R"({"version": 1, "constraints": [
      {"polygon": [[20, 20], [90, 20], [90, 40], [45, 40], [45, 100], [20, 100]], "scale": [2, 1]},
      {"polygon": [[100, 10], [190, 30], [100, 14]], "scale": [2, 1]},
      {"point": [5, 110], "radius": 30, "scale": [1.5, 1.5]},
      {"stroke": [[60, 60], [120, 110], [150, 50], [190, 100]], "width": 14, "scale": [2, 1]},
      {"polygon": [[70, 70], [160, 70], [160, 90], [70, 90]], "scale": [0.8, 1.2]}]})",
                                              "c.json", w, h);
  const std::vector<Loop> outlines = constraint_outlines(set, w, h);
  TriangulateOptions o;
  o.target_triangles = 3000;
  const TriMesh m = triangulate_image(w, h, outlines, {}, o);
  expect_count_near(m, 3000);
  for (size_t k = 0; k < set.items.size(); ++k)
    expect_no_face_straddles(m, item_outlines(set.items[k], w, h));
  // assign_constraints agrees: the faces of the last item are exactly those inside its outline
  // and not inside any earlier one... later items win, so item 4 owns every face in its polygon.
  const FaceStretch fs = assign_constraints(m, set, w, h);
  const std::vector<Loop> last = item_outlines(set.items[4], w, h);
  int owned = 0;
  for (size_t i = 0; i < fs.faces.size(); ++i) {
    const int f = fs.faces[i];
    bool all_in = true;
    for (int j = 0; j < 3; ++j) all_in = all_in && inside_or_on(last, vertex(m, m.F(f, j)));
    EXPECT_EQ(fs.item[i] == 4, all_in) << "face " << f;
    owned += fs.item[i] == 4;
    if (fs.item[i] >= 0) {
      for (int j = 0; j < 3; ++j)
        EXPECT_TRUE(inside_or_on(item_outlines(set.items[fs.item[i]], w, h), vertex(m, m.F(f, j))));
    }
  }
  EXPECT_GT(owned, 10);
  // Small input angles: the 12.7 degree tip of item 1, crossings of outlines
  // with each other and with the border. Every other triangle keeps 20 degrees.
  // "Near" is within two lattice spacings (the equilateral edge for the target).
  const double spacing = std::sqrt(4.0 / std::sqrt(3.0) * w * h / 3000);
  expect_min_angle_except_near(m, 20.0, small_input_angle_vertices(outlines, w, h, 20.0),
                               2.0 * spacing);
}

TEST(Triangulate, MinAngleOptionIsHonoured) {
  TriangulateOptions o;
  o.target_triangles = 1500;
  o.min_angle_deg = 10.0;
  const TriMesh m = triangulate_image(300, 100, {disk(Vec2(150, 50), 30)}, {}, o);
  expect_count_near(m, 1500);
  double lowest = 180;
  for (int f = 0; f < m.num_faces(); ++f) lowest = std::min(lowest, min_angle_deg(m, f));
  EXPECT_GE(lowest, 10.0 - 1e-9);
  o.min_angle_deg = 20.7;
  const TriMesh q = triangulate_image(300, 100, {disk(Vec2(150, 50), 30)}, {}, o);
  lowest = 180;
  for (int f = 0; f < q.num_faces(); ++f) lowest = std::min(lowest, min_angle_deg(q, f));
  EXPECT_GE(lowest, 20.7 - 1e-6);
}

TEST(Triangulate, CountsAreNearTheTarget) {
  const std::vector<Loop> outlines = {disk(Vec2(300, 300), 120, 64), disk(Vec2(700, 400), 60, 40)};
  for (int target : {300, 2000, 8000, 30000}) {
    TriangulateOptions o;
    o.target_triangles = target;
    expect_count_near(triangulate_image(1000, 700, {}, {}, o), target);
    // 104 outline edges of 6-12 px force more than 300 triangles on their own.
    if (target >= 2000) expect_count_near(triangulate_image(1000, 700, outlines, {}, o), target);
  }
}

TEST(Triangulate, TwentyThousandTrianglesOn4096SquaredWithTenDisks) {
  // The size of bench/warp's problem (its timings are reported there, not here).
  ConstraintSet set;
  for (int i = 0; i < 10; ++i) {
    ConstraintItem item;
    item.where.kind = ConstraintRegion::Kind::disk;
    item.where.points = {Vec2(400 + 350 * i, 300 + 360 * i)};
    item.where.radius = 100 + 30 * i;
    item.stretch = 1.5 * Mat2::Identity();
    set.items.push_back(item);
  }
  const std::vector<Loop> outlines = constraint_outlines(set, 4096, 4096);
  ASSERT_EQ(outlines.size(), 10u);
  TriangulateOptions o;
  o.target_triangles = 20000;
  const TriMesh m = triangulate_image(4096, 4096, outlines, {}, o);
  const FaceStretch fs = assign_constraints(m, set, 4096, 4096);
  expect_count_near(m, 20000);
  std::vector<int> per_item(10, 0);
  for (int it : fs.item)
    if (it >= 0) ++per_item[it];
  for (int i = 0; i < 10; ++i) EXPECT_GT(per_item[i], 0) << "disk " << i;
}

TEST(Triangulate, NearlyCoincidentInputGivesNoSlivers) {
  // A vertex 4e-15 px off another outline's edge, a vertex 1e-9 px from another
  // vertex and a pin 1e-9 px from an outline vertex: without snapping these give
  // zero-area triangles (make_tri_mesh rejects them).
  const std::vector<Loop> outlines = {{Vec2(20, 20), Vec2(20, 100), Vec2(60, 100), Vec2(60, 20)},
                                      {Vec2(20.000000000000004, 50), Vec2(5, 40), Vec2(5, 70)},
                                      {Vec2(60 + 1e-9, 100), Vec2(90, 110), Vec2(90, 90)}};
  const std::vector<Vec2> pins = {Vec2(5, 40 + 1e-9), Vec2(150, 60)};
  TriangulateOptions o;
  o.target_triangles = 2000;
  const TriMesh m = triangulate_image(200, 120, outlines, pins, o);
  expect_count_near(m, 2000);
  double smallest = 1e300;
  for (int f = 0; f < m.num_faces(); ++f) smallest = std::min(smallest, m.area(f));
  EXPECT_GT(smallest, 1e-3);
  EXPECT_TRUE(has_vertex_at(m, Vec2(20, 50)) || has_vertex_at(m, Vec2(20.000000000000004, 50)));
  EXPECT_TRUE(has_vertex_at(m, Vec2(5, 40)));
  EXPECT_TRUE(has_vertex_at(m, Vec2(150, 60)));
  for (const Loop& l : outlines) expect_no_face_straddles(m, {l});
}
