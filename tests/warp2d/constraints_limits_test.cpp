// Hostile constraint files: values the solve cannot represent, sizes past the
// documented limits, huge radii and widths, and the near-linear geometry that
// keeps large but valid files fast (checked against brute force). The ctest
// TIMEOUT of this executable is the hang detector; nothing here is timed.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "framefield/core/error.h"
#include "framefield/core/frame.h"
#include "framefield/warp2d/constraints.h"
#include "framefield/warp2d/region_geometry.h"

using namespace framefield;

namespace {

constexpr double kW = 600.0;
constexpr double kH = 400.0;

std::string doc(const std::string& items, const std::string& extra = "") {
  return R"({"version": 1, )" + extra + R"("constraints": [)" + items + "]}";
}

ConstraintSet parse(const std::string& json) {
  return parse_constraints(json, "hostile.json", kW, kH);
}

// Expects InvalidInput naming the file and containing every fragment.
void expect_refused(const std::string& json, std::initializer_list<std::string> fragments) {
  try {
    parse(json);
    ADD_FAILURE() << "accepted: " << json.substr(0, 200);
  } catch (const InvalidInput& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("hostile.json: ", 0), 0u) << m;
    for (const std::string& f : fragments) EXPECT_NE(m.find(f), std::string::npos) << m;
  }
}

std::string point_list(const std::vector<Vec2>& pts) {
  std::ostringstream s;
  s.precision(17);
  s << "[";
  for (size_t i = 0; i < pts.size(); ++i)
    s << (i ? ", [" : "[") << pts[i].x() << ", " << pts[i].y() << "]";
  s << "]";
  return s.str();
}

// A simple star-shaped polygon with n vertices around (300, 200).
std::vector<Vec2> wavy_circle(int n, double r = 150.0) {
  std::vector<Vec2> p;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * kPi * i / n;
    const double rr = r * (1.0 + 0.05 * std::sin(37.0 * a));
    p.emplace_back(300.0 + rr * std::cos(a), 200.0 + rr * std::sin(a));
  }
  return p;
}

// A zigzag polyline of n points along x.
std::vector<Vec2> zigzag(int n) {
  std::vector<Vec2> p;
  for (int i = 0; i < n; ++i) p.emplace_back(50.0 + i * 0.16, 200.0 + (i % 2 ? 10.0 : -10.0));
  return p;
}

bool all_finite_inside(const std::vector<std::vector<Vec2>>& loops) {
  for (const auto& l : loops)
    for (const Vec2& p : l)
      if (!p.allFinite() || p.x() < 0 || p.x() > kW || p.y() < 0 || p.y() > kH) return false;
  return true;
}

double loop_area(const Loop& l) {
  double a = 0.0;
  for (size_t i = 0; i < l.size(); ++i) a += cross2(l[i], l[(i + 1) % l.size()]);
  return 0.5 * a;
}

}  // namespace

// ---------------------------------------------------------------------------
// Values the solve cannot represent are refused with the file, item and field.

TEST(ConstraintLimits, ScalesBeyondTheBoundsAreRefused) {
  for (const char* s : {"1e20", "1e-20", "1e300", "1e-300", "2e6", "5e-7"})
    expect_refused(
        doc(std::string(R"({"point": [300, 200], "radius": 50, "scale": [1, )") + s + "]}"),
        {"constraints[0].scale[1]", "must be in [1e-6, 1e6]"});
  expect_refused(doc(R"({"stroke": [[10, 10], [90, 10]], "width": 8, "scale": [1, 1],
                         "scale_end": [1e9, 1]})"),
                 {"constraints[0].scale_end[0]", "must be in [1e-6, 1e6]"});
  // The bounds themselves are fine.
  EXPECT_NO_THROW(parse(doc(R"({"point": [300, 200], "radius": 50, "scale": [1e-6, 1e-6]})")));
  EXPECT_NO_THROW(parse(doc(R"({"point": [300, 200], "radius": 50, "scale": [1e6, 1e6]})")));
}

TEST(ConstraintLimits, StretchAndFrameSingularValuesAreBounded) {
  expect_refused(doc(R"({"point": [300, 200], "radius": 50, "stretch": [[1e20, 0], [0, 1e20]]})"),
                 {"constraints[0].stretch", "singular values must be in [1e-6, 1e6]"});
  // det overflows to inf in plain arithmetic; it is computed on the scaled matrix.
  expect_refused(doc(R"({"point": [300, 200], "radius": 50, "stretch": [[1e200, 0], [0, 1e200]]})"),
                 {"constraints[0].stretch", "singular values"});
  expect_refused(
      doc(R"({"point": [300, 200], "radius": 50, "stretch": [[1e300, 1e300], [-1e300, 1e300]]})"),
      {"constraints[0].stretch", "singular values"});
  // A negative determinant stays a determinant error, even when it overflows.
  expect_refused(
      doc(R"({"point": [300, 200], "radius": 50, "stretch": [[1e200, 0], [0, -1e200]]})"),
      {"constraints[0].stretch", "determinant must be > 0"});
  expect_refused(doc(R"({"point": [300, 200], "radius": 50, "frame": [[1e-300, 0], [0, 1e-300]]})"),
                 {"constraints[0].frame", "singular values must be in [1e-6, 1e6]"});
  expect_refused(doc(R"({"point": [300, 200], "radius": 50, "frame": [[1e7, 0], [0, 1]]})"),
                 {"constraints[0].frame", "singular values"});
}

TEST(ConstraintLimits, ConditionNumberIsBounded) {
  // Each factor is within the bounds but their ratio is 1e7.
  expect_refused(doc(R"({"point": [300, 200], "radius": 50, "scale": [1e3, 1e-4]})"),
                 {"constraints[0].scale", "too anisotropic", "at most 1e6"});
  expect_refused(doc(R"({"point": [300, 200], "radius": 50, "stretch": [[1e4, 0], [0, 1e-4]]})"),
                 {"constraints[0].stretch", "too anisotropic"});
  // The shear makes an otherwise mild scale extreme: the shear is named.
  expect_refused(doc(R"({"point": [300, 200], "radius": 50, "scale": [1, 1], "shear": 1e5})"),
                 {"constraints[0].shear", "too anisotropic"});
  expect_refused(doc(R"({"point": [300, 200], "radius": 50, "scale": [1, 1], "shear": 1e300})"),
                 {"constraints[0].shear", "must be in [-1e6, 1e6]"});
  // A scale_end that is fine on its own but 1e7 times the start along one axis.
  expect_refused(doc(R"({"stroke": [[10, 10], [90, 10]], "width": 8, "scale": [1e-3, 1],
                         "scale_end": [1e-3, 1e4]})"),
                 {"constraints[0].scale_end", "too anisotropic"});
  EXPECT_NO_THROW(parse(doc(R"({"point": [300, 200], "radius": 50, "scale": [1e3, 1e-3]})")));
}

TEST(ConstraintLimits, AnglesMustNotOverflow) {
  // 1e308 degrees in radians is inf; cos(inf) would be NaN.
  expect_refused(doc(R"({"point": [300, 200], "radius": 50, "scale": [2, 1], "angle_deg": 1e308})"),
                 {"constraints[0].angle_deg", "must be in [-1e6, 1e6]"});
  EXPECT_NO_THROW(
      parse(doc(R"({"point": [300, 200], "radius": 50, "scale": [2, 1], "angle_deg": -720})")));
}

TEST(ConstraintLimits, EveryParsedStretchIsFinite) {
  // Every accepted file yields finite stretches with positive determinants.
  const ConstraintSet s = parse(doc(R"(
    {"point": [300, 200], "radius": 50, "scale": [1e5, 1e5], "angle_deg": 1e6, "shear": -1e5},
    {"point": [300, 200], "radius": 50, "stretch": [[1e-6, 0], [0, 1e-6]]},
    {"point": [300, 200], "radius": 50, "frame": [[1e6, 0], [0, 1e6]]},
    {"stroke": [[10, 10], [90, 10]], "width": 8, "scale": [1e-6, 1e-6], "scale_end": [1e-3, 1e-3]})"));
  for (const ConstraintItem& item : s.items)
    for (double t : {0.0, 0.5, 1.0}) {
      const Mat2 S = item_stretch(item, t);
      EXPECT_TRUE(S.allFinite());
      EXPECT_GT(S.determinant(), 0.0);
    }
}

// ---------------------------------------------------------------------------
// Huge radii and widths: accepted, clipped, finite.

TEST(ConstraintLimits, HugeRadiusAndWidthGiveTheImageRectangle) {
  const ConstraintSet s = parse(doc(R"(
    {"point": [300, 200], "radius": 1e300, "scale": [1.2, 1.2]},
    {"stroke": [[100, 100], [200, 200]], "width": 1e308, "scale": [1.2, 1]},
    {"point": [0, 0], "radius": 1.7976931348623157e308, "scale": [1.2, 1.2]})"));
  for (size_t k = 0; k < s.items.size(); ++k) {
    const auto loops = item_outlines(s.items[k], kW, kH);
    ASSERT_EQ(loops.size(), 1u) << k;
    EXPECT_TRUE(all_finite_inside(loops)) << k;
    // The region covers the whole image: the clipped outline is the rectangle.
    EXPECT_NEAR(std::abs(loop_area(loops[0])), kW * kH, 1e-6 * kW * kH) << k;
  }
}

TEST(ConstraintLimits, TinyRadiusAndWidthHaveNoOutline) {
  // Thinner than the triangulation resolves: accepted, no outline (so no face).
  const ConstraintSet s = parse(doc(R"(
    {"point": [300, 200], "radius": 5e-324, "scale": [1.2, 1.2]},
    {"stroke": [[300, 200], [300, 200.0000000001]], "width": 5e-300, "scale": [1.2, 1.2]},
    {"stroke": [[100, 100], [200, 100]], "width": 1e-4, "scale": [1.2, 1.2]})"));
  for (size_t k = 0; k < s.items.size(); ++k)
    EXPECT_TRUE(item_outlines(s.items[k], kW, kH).empty()) << k;
}

TEST(ConstraintLimits, CircleSegmentsStayInRangeForAnyRadius) {
  for (double r :
       {0.0, 0.4, 1.0, 1e3, 1e6, 1e12, 1e100, 1e300, std::numeric_limits<double>::infinity(),
        std::numeric_limits<double>::quiet_NaN()}) {
    const int n = circle_segments(r);
    EXPECT_GE(n, kMinArcSegments) << r;
    EXPECT_LE(n, kMaxArcSegments) << r;
  }
  EXPECT_EQ(circle_segments(1e300), kMaxArcSegments);
}

// ---------------------------------------------------------------------------
// Sizes past the limits are refused before any quadratic work.

TEST(ConstraintLimits, TwentyThousandVertexPolygonIsRefused) {
  expect_refused(
      doc(R"({"polygon": )" + point_list(wavy_circle(20000)) + R"(, "scale": [1.2, 1.2]})"),
      {"constraints[0].polygon", "has 20000 vertices (at most 4096)"});
}

TEST(ConstraintLimits, LongStrokeIsRefused) {
  expect_refused(
      doc(R"({"stroke": )" + point_list(zigzag(5000)) + R"(, "width": 20, "scale": [1.3, 1]})"),
      {"constraints[0].stroke", "has 5000 points (at most 4096)"});
}

TEST(ConstraintLimits, TotalOutlinePointsAreBounded) {
  const std::string poly =
      R"({"polygon": )" + point_list(wavy_circle(4000)) + R"(, "scale": [1.2, 1.2]})";
  expect_refused(doc(poly + ", " + poly + ", " + poly + ", " + poly + ", " + poly),
                 {"constraints[4].polygon", "brings the number of outline points to 20000",
                  "at most 16384 in all"});
}

TEST(ConstraintLimits, OutlinesCrossingEachOtherTooOftenAreRefused) {
  // 200 disks whose circles all cross each other: about 40000 crossings.
  std::string items;
  for (int i = 0; i < 200; ++i)
    items += std::string(i ? ", " : "") + R"({"point": [)" + std::to_string(200 + i) +
             R"(, 200], "radius": 150, "scale": [1.1, 1.1]})";
  expect_refused(doc(items), {"brings the crossings between item outlines to more than 16384"});
}

TEST(ConstraintLimits, TooManyItemsAndPins) {
  std::string items;
  for (int i = 0; i < 1025; ++i)
    items += std::string(i ? ", " : "") + R"({"point": [300, 200], "radius": 5, "scale": [1, 1]})";
  expect_refused(doc(items), {"constraints: has 1025 items (at most 1024)"});

  std::vector<Vec2> pins;
  for (int i = 0; i < 20000; ++i) pins.emplace_back(1 + (i % 200) * 2.9, 1 + (i / 200) * 3.9);
  expect_refused(doc("", R"("pins": )" + point_list(pins) + ", "),
                 {"pins: has 20000 pins (at most 1024)"});
  // Within each array, but too many in all (duplicates do not count).
  const std::vector<Vec2> half(pins.begin(), pins.begin() + 600);
  const std::vector<Vec2> other(pins.begin() + 600, pins.begin() + 1200);
  expect_refused(doc(R"({"point": [300, 200], "radius": 5, "scale": [1, 1], "pins": )" +
                         point_list(other) + "}",
                     R"("pins": )" + point_list(half) + ", "),
                 {"constraints[0].pins[424]", "one pin too many (at most 1024"});
  EXPECT_NO_THROW(parse(doc("", R"("pins": )" + point_list(half) + ", ")));
  EXPECT_NO_THROW(parse(doc(
      R"({"point": [300, 200], "radius": 5, "scale": [1, 1], "pins": )" + point_list(half) + "}",
      R"("pins": )" + point_list(half) + ", ")));
}

// ---------------------------------------------------------------------------
// Large valid inputs: the near-linear checks give the brute-force answers.

TEST(ConstraintLimits, LargestPolygonIsCheckedAndAccepted) {
  const std::vector<Vec2> poly = wavy_circle(4096);
  const ConstraintSet s =
      parse(doc(R"({"polygon": )" + point_list(poly) + R"(, "scale": [1.2, 1.2]})"));
  EXPECT_EQ(s.items[0].where.points.size(), 4096u);
  // One vertex pulled across the opposite side makes it self-intersecting.
  std::vector<Vec2> bad = poly;
  bad[1000] = Vec2(300.0, 200.0) + 0.9 * (poly[3048] - Vec2(300.0, 200.0)) * 1.2;
  expect_refused(doc(R"({"polygon": )" + point_list(bad) + R"(, "scale": [1.2, 1.2]})"),
                 {"constraints[0].polygon", "is self-intersecting: edge 999"});
}

TEST(ConstraintLimits, DenseZigzagStrokeIsRefused) {
  // 3000 points 0.16 px apart going up and down by 20 px, 20 px wide: every leg's
  // capsule overlaps a hundred others.
  expect_refused(
      doc(R"({"stroke": )" + point_list(zigzag(3000)) + R"(, "width": 20, "scale": [1.3, 1]})"),
      {"constraints[0].stroke", "its outline "});
}

TEST(ConstraintLimits, ZigzagStrokeOutlineIsTheBoundaryOfTheUnion) {
  std::vector<Vec2> z;
  for (int i = 0; i < 120; ++i) z.emplace_back(60.0 + 4.0 * i, 200.0 + (i % 2 ? 10.0 : -10.0));
  const ConstraintSet s =
      parse(doc(R"({"stroke": )" + point_list(z) + R"(, "width": 6, "scale": [1.3, 1]})"));
  const auto loops = item_outlines(s.items[0], kW, kH);
  ASSERT_FALSE(loops.empty());
  EXPECT_TRUE(all_finite_inside(loops));
  // Every outline point lies on the boundary of the union of the capsules: at
  // distance r from the polyline, up to the polygonisation of the arcs.
  const double r = 3.0;
  for (const auto& l : loops)
    for (const Vec2& p : l) {
      double d = std::numeric_limits<double>::infinity();
      for (size_t k = 0; k + 1 < z.size(); ++k)
        d = std::min(d, segment_distance(z[k], z[k + 1], p));
      EXPECT_GT(d, r - kOutlineDeviation - 1e-6) << p.transpose();
      EXPECT_LT(d, r + 1e-6) << p.transpose();
    }
}

TEST(ConstraintLimits, DenseSmoothStrokeIsSimplified) {
  // 4000 points 0.125 px apart along a sine, 40 px wide: the outline follows the
  // polyline simplified to 0.25 px, so it is small, and still the union's boundary.
  std::vector<Vec2> p;
  for (int i = 0; i < 4000; ++i) {
    const double x = 50.0 + 0.125 * i;
    p.emplace_back(x, 200.0 + 80.0 * std::sin(x / 40.0));
  }
  const ConstraintSet s =
      parse(doc(R"({"stroke": )" + point_list(p) + R"(, "width": 40, "scale": [1.3, 1]})"));
  const auto loops = item_outlines(s.items[0], kW, kH);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_LT(loops[0].size(), 1000u);
  for (size_t i = 0; i < loops[0].size(); ++i) {
    double d = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k + 1 < p.size(); k += 1)
      d = std::min(d, segment_distance(p[k], p[k + 1], loops[0][i]));
    EXPECT_GT(d, 20.0 - kOutlineDeviation - kStrokeSimplification - 1e-6) << i;
    EXPECT_LT(d, 20.0 + kStrokeSimplification + 1e-6) << i;
  }
}

TEST(RegionGeometry, SimplifiedPolylineStaysWithinTheTolerance) {
  std::mt19937 rng(5);
  std::normal_distribution<double> step(0.0, 0.3);
  std::vector<Vec2> p{Vec2(0, 0)};
  for (int i = 1; i < 3000; ++i)
    p.push_back(p.back() + Vec2(0.2, 0.0) + Vec2(step(rng), step(rng)));
  const std::vector<Vec2> q = simplify_polyline(p, 0.25);
  ASSERT_GE(q.size(), 2u);
  EXPECT_LT(q.size(), p.size() / 2);
  EXPECT_EQ(q.front(), p.front());
  EXPECT_EQ(q.back(), p.back());
  // Every input point within the tolerance of the result.
  for (const Vec2& x : p) {
    double d = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k + 1 < q.size(); ++k) d = std::min(d, segment_distance(q[k], q[k + 1], x));
    ASSERT_LE(d, 0.25 + 1e-12);
  }
}

TEST(ConstraintLimits, ManyPinsInOneRegionAreChecked) {
  // 1024 pins inside a rotation (distances kept): accepted; the same pins inside
  // a magnified disk contradict.
  std::vector<Vec2> pins;
  for (int i = 0; i < 1024; ++i) pins.emplace_back(200 + (i % 32) * 6.0, 100 + (i / 32) * 6.0);
  EXPECT_NO_THROW(parse(doc(R"({"polygon": [[190, 90], [400, 90], [400, 300], [190, 300]],
                                "stretch": [[0.6, -0.8], [0.8, 0.6]]})",
                            R"("pins": )" + point_list(pins) + ", ")));
  expect_refused(doc(R"({"polygon": [[190, 90], [400, 90], [400, 300], [190, 300]],
                         "scale": [1.5, 1.5]})",
                     R"("pins": )" + point_list(pins) + ", "),
                 {"pins[1]", "contradicts pins[0]"});
}

TEST(RegionGeometry, FirstSelfIntersectionMatchesBruteForce) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 100.0);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 3 + trial % 40;
    Loop poly;
    for (int i = 0; i < n; ++i) poly.emplace_back(u(rng), u(rng));
    size_t bi = 0, bj = 0;
    bool brute = false;
    for (size_t i = 0; i < poly.size() && !brute; ++i)
      for (size_t j = i + 2; j < poly.size(); ++j) {
        if (i == 0 && j == poly.size() - 1) continue;
        if (segments_intersect(poly[i], poly[(i + 1) % n], poly[j], poly[(j + 1) % n])) {
          bi = i;
          bj = j;
          brute = true;
          break;
        }
      }
    size_t gi = 0, gj = 0;
    ASSERT_EQ(first_self_intersection(poly, &gi, &gj), brute) << trial;
    if (brute) {
      EXPECT_EQ(gi, bi) << trial;
      EXPECT_EQ(gj, bj) << trial;
    }
  }
}

TEST(RegionGeometry, CandidatePairsContainEveryTouchingPair) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1000.0), len(0.5, 60.0), ang(0.0, 2 * kPi);
  std::vector<Vec2> a, b;
  for (int k = 0; k < 1500; ++k) {
    const Vec2 p(u(rng), u(rng));
    const double l = k % 100 == 0 ? 900.0 : len(rng), t = ang(rng);
    a.push_back(p);
    b.push_back(p + l * Vec2(std::cos(t), std::sin(t)));
  }
  // Shared end points and a collinear overlap.
  a.push_back(a[3]);
  b.push_back(Vec2(5, 5));
  a.push_back(Vec2(0, 500));
  b.push_back(Vec2(1000, 500));
  a.push_back(Vec2(200, 500));
  b.push_back(Vec2(300, 500));
  const auto pairs = segment_candidate_pairs(a, b);
  std::set<std::pair<int, int>> listed(pairs.begin(), pairs.end());
  EXPECT_EQ(listed.size(), pairs.size());  // no repeats
  size_t touching = 0;
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = i + 1; j < a.size(); ++j)
      if (segments_intersect(a[i], b[i], a[j], b[j])) {
        ++touching;
        EXPECT_TRUE(listed.count({static_cast<int>(i), static_cast<int>(j)})) << i << " " << j;
      }
  EXPECT_GT(touching, 100u);
  // Far fewer candidates than pairs: the grid does its job.
  EXPECT_LT(pairs.size(), a.size() * a.size() / 20);
}

TEST(RegionGeometry, WindingIndexMatchesWindingNumber) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-50.0, 650.0);
  const ConstraintSet s = parse(doc(
      R"({"stroke": [[40, 30], [560, 40], [550, 360], [60, 350], [300, 20], [310, 380]],
          "width": 40, "scale": [2, 1]})"));
  std::vector<std::vector<Loop>> cases = {{wavy_circle(300)},
                                          {stroke_curve(s.items[0].where.points, 20.0)},
                                          {stroke_curve(zigzag(400), 10.0)},
                                          item_outlines(s.items[0], kW, kH),
                                          {Loop{{10, 10}, {590, 10}, {590, 390}, {10, 390}},
                                           Loop{{100, 100}, {100, 300}, {500, 300}, {500, 100}}}};
  for (size_t c = 0; c < cases.size(); ++c) {
    const WindingIndex index(cases[c]);
    int nonzero = 0;
    for (int q = 0; q < 4000; ++q) {
      // Random points, and points exactly on loop vertices' coordinates.
      Vec2 p(u(rng), u(rng));
      if (q % 5 == 0) {
        const Loop& l = cases[c][q % cases[c].size()];
        p.y() = l[static_cast<size_t>(q) % l.size()].y();
      }
      // The winding number is defined off the curve only (a point on a
      // horizontal edge has none).
      bool on_curve = false;
      for (const Loop& l : cases[c])
        for (size_t i = 0; i < l.size() && !on_curve; ++i)
          on_curve = segment_distance(l[i], l[(i + 1) % l.size()], p) < 1e-9;
      if (on_curve) continue;
      int brute = 0;
      for (const Loop& l : cases[c]) brute += winding_number(l, p);
      ASSERT_EQ(index.winding(p), brute) << "case " << c << " point " << p.transpose();
      nonzero += brute != 0;
    }
    EXPECT_GT(nonzero, 0) << c;
  }
}
