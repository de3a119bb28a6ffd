#include "framefield/warp2d/constraints.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "framefield/core/error.h"
#include "framefield/core/frame.h"
#include "framefield/core/primitives.h"

using namespace framefield;

namespace {

constexpr double kW = 200.0;
constexpr double kH = 120.0;

ConstraintSet parse(const std::string& json) {
  return parse_constraints(json, "c.json", kW, kH);
}

// Parses `json` and expects InvalidInput whose message contains `expected`.
void expect_invalid(const std::string& json, const std::string& expected) {
  try {
    parse(json);
    ADD_FAILURE() << "no exception for " << json;
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos)
        << "message: " << e.what() << "\nexpected to contain: " << expected;
  }
}

// A document with the given items.
std::string doc(const std::string& items, const std::string& extra = "") {
  return R"({"version": 1, )" + extra + R"("constraints": [)" + items + "]}";
}

void expect_mat(const Mat2& A, const Mat2& B, double tol = 1e-12) {
  EXPECT_LE((A - B).cwiseAbs().maxCoeff(), tol) << "got\n" << A << "\nexpected\n" << B;
}

Mat2 mat(double a, double b, double c, double d) {
  Mat2 M;
  M << a, b, c, d;
  return M;
}

}  // namespace

// ---------------------------------------------------------------------------
// Bad input: every path names the source, the item and the field.

TEST(ConstraintsBadInput, MalformedJsonGivesLineAndColumn) {
  expect_invalid("{\n  \"version\": 1,\n  \"constraints\": [}\n",
                 "c.json: malformed JSON at line 3, column 19");
  expect_invalid("", "c.json: malformed JSON at line 1");
  expect_invalid(R"({"version": 1, "constraints": [{"point": [NaN, 1]}]})", "malformed JSON");
}

TEST(ConstraintsBadInput, RootMustBeAnObject) {
  expect_invalid("[1, 2]", "c.json: the document must be a JSON object (got an array)");
}

TEST(ConstraintsBadInput, Version) {
  expect_invalid(R"({"constraints": []})", "c.json: version: missing");
  expect_invalid(R"({"version": 2, "constraints": []})", "c.json: version: must be 1 (got 2)");
  expect_invalid(R"({"version": "1", "constraints": []})",
                 "c.json: version: must be 1 (got \"1\")");
}

TEST(ConstraintsBadInput, UnknownKeysAnywhere) {
  expect_invalid(R"({"version": 1, "constraints": [], "colour": 3})",
                 "c.json: colour: unknown key");
  expect_invalid(doc(R"({"point": [10, 10], "radius": 5, "scale": [2, 2], "radious": 3})"),
                 "c.json: constraints[0].radious: unknown key");
}

TEST(ConstraintsBadInput, ConstraintsMissingOrNotAnArray) {
  expect_invalid(R"({"version": 1})", "c.json: constraints: missing");
  expect_invalid(R"({"version": 1, "constraints": {}})",
                 "c.json: constraints: must be an array (got an object)");
  expect_invalid(doc("3"), "c.json: constraints[0]: must be an object (got a number)");
}

TEST(ConstraintsBadInput, NonNumbersAndNonFinite) {
  expect_invalid(doc(R"({"point": [10, 10], "radius": "5", "scale": [2, 2]})"),
                 "c.json: constraints[0].radius: must be a number (got a string)");
  expect_invalid(doc(R"({"point": [10, 10], "radius": 5, "scale": [2, true]})"),
                 "c.json: constraints[0].scale[1]: must be a number (got a boolean)");
  expect_invalid(doc(R"({"point": [10, 10], "radius": 1e999, "scale": [2, 2]})"),
                 "c.json: constraints[0].radius: must be finite (got 1e999 at line 1, column 66");
  expect_invalid(doc(R"({"point": [10, 10], "radius": 5, "scale": [-1e400, 2]})"),
                 "c.json: constraints[0].scale[0]: must be finite (got -1e400");
  expect_invalid(doc(R"({"point": [10, 10], "radius": 5, "scale": [2, 2], "angle_deg": null})"),
                 "c.json: constraints[0].angle_deg: must be a number (got null)");
  expect_invalid(doc(R"({"point": [10], "radius": 5, "scale": [2, 2]})"),
                 "c.json: constraints[0].point: must be an array of 2 numbers (got 1 entries)");
}

TEST(ConstraintsBadInput, ScaleMustBePositive) {
  const std::string ok = R"({"point": [10, 10], "radius": 5, "scale": [2, 2]}, )";
  try {
    parse_constraints(doc(ok + ok + R"({"point": [10, 10], "radius": 5, "scale": [2, -1]})"),
                      "constraints.json", kW, kH);
    ADD_FAILURE() << "no exception";
  } catch (const InvalidInput& e) {
    EXPECT_STREQ(e.what(), "constraints.json: constraints[2].scale[1]: must be > 0 (got -1)");
  }
  expect_invalid(doc(R"({"point": [10, 10], "radius": 5, "scale": [0, 1]})"),
                 "c.json: constraints[0].scale[0]: must be > 0 (got 0)");
  expect_invalid(doc(R"({"stroke": [[10, 10], [20, 10]], "width": 5, "scale": [1, 1],
                         "scale_end": [1, 0]})"),
                 "c.json: constraints[0].scale_end[1]: must be > 0 (got 0)");
}

TEST(ConstraintsBadInput, DeterminantMustBePositive) {
  expect_invalid(doc(R"({"point": [10, 10], "radius": 5, "stretch": [[1, 0], [0, -1]]})"),
                 "c.json: constraints[0].stretch: determinant must be > 0 (got -1)");
  expect_invalid(doc(R"({"point": [10, 10], "radius": 5, "stretch": [[1, 2], [2, 4]]})"),
                 "c.json: constraints[0].stretch: determinant must be > 0 (got 0)");
  // Frame vectors v = (0, 1), w = (1, 0): a reflection.
  expect_invalid(doc(R"({"point": [10, 10], "radius": 5, "frame": [[0, 1], [1, 0]]})"),
                 "c.json: constraints[0].frame: determinant must be > 0 (got -1)");
  expect_invalid(doc(R"({"point": [10, 10], "radius": 5, "stretch": [[1, 0]]})"),
                 "c.json: constraints[0].stretch: must be a 2x2 array");
}

TEST(ConstraintsBadInput, PolygonVertexCount) {
  expect_invalid(doc(R"({"polygon": [], "scale": [2, 2]})"),
                 "c.json: constraints[0].polygon: a polygon needs at least 3 vertices (got 0)");
  expect_invalid(doc(R"({"polygon": [[1, 1], [5, 1]], "scale": [2, 2]})"),
                 "c.json: constraints[0].polygon: a polygon needs at least 3 vertices (got 2)");
  // Explicitly closed: the repeated first vertex does not count.
  expect_invalid(doc(R"({"polygon": [[1, 1], [5, 1], [1, 1]], "scale": [2, 2]})"),
                 "at least 3 vertices (got 2)");
}

TEST(ConstraintsBadInput, SelfIntersectingPolygon) {
  expect_invalid(doc(R"({"polygon": [[10, 10], [50, 50], [50, 10], [10, 50]], "scale": [2, 2]})"),
                 "c.json: constraints[0].polygon: is self-intersecting: edge 0");
  // Collinear vertices folding back onto an edge.
  expect_invalid(doc(R"({"polygon": [[10, 10], [50, 10], [30, 10]], "scale": [2, 2]})"),
                 "c.json: constraints[0].polygon: is self-intersecting");
  // A vertex touching another edge.
  expect_invalid(
      doc(R"({"polygon": [[10, 10], [50, 10], [50, 50], [30, 10], [10, 50]], "scale": [2, 2]})"),
      "c.json: constraints[0].polygon: is self-intersecting");
  expect_invalid(doc(R"({"polygon": [[10, 10], [50, 10], [50, 10], [10, 50]], "scale": [2, 2]})"),
                 "c.json: constraints[0].polygon[2]: repeats vertex 1");
}

TEST(ConstraintsBadInput, StrokeNeedsTwoDistinctPoints) {
  expect_invalid(doc(R"({"stroke": [[10, 10]], "width": 4, "scale": [2, 1]})"),
                 "c.json: constraints[0].stroke: a stroke needs at least 2 points (got 1)");
  expect_invalid(doc(R"({"stroke": [[10, 10], [20, 10], [20, 10]], "width": 4, "scale": [2, 1]})"),
                 "c.json: constraints[0].stroke[2]: repeats the previous point");
}

TEST(ConstraintsBadInput, RegionsOutsideTheImage) {
  expect_invalid(
      doc(R"({"point": [201, 10], "radius": 5, "scale": [2, 2]})"),
      "c.json: constraints[0].point: (201, 10) is outside the image [0, 200] x [0, 120]");
  expect_invalid(doc(R"({"polygon": [[10, 10], [50, 10], [50, -5]], "scale": [2, 2]})"),
                 "c.json: constraints[0].polygon[2]: (50, -5) is outside the image");
  expect_invalid(doc(R"({"stroke": [[10, 10], [10, 130]], "width": 4, "scale": [2, 1]})"),
                 "c.json: constraints[0].stroke[1]: (10, 130) is outside the image");
  // A disk whose circle crosses the border is fine (clipped), and so is a point on it.
  EXPECT_NO_THROW(parse(doc(R"({"point": [2, 3], "radius": 30, "scale": [2, 2]})")));
  EXPECT_NO_THROW(parse(doc(R"({"point": [200, 120], "radius": 30, "scale": [2, 2]})")));
}

TEST(ConstraintsBadInput, RadiusAndWidth) {
  expect_invalid(doc(R"({"point": [10, 10], "radius": 0, "scale": [2, 2]})"),
                 "c.json: constraints[0].radius: must be > 0 (got 0)");
  expect_invalid(doc(R"({"point": [10, 10], "scale": [2, 2]})"),
                 "c.json: constraints[0].radius: missing");
  expect_invalid(doc(R"({"stroke": [[10, 10], [20, 10]], "width": -3, "scale": [2, 1]})"),
                 "c.json: constraints[0].width: must be > 0 (got -3)");
  expect_invalid(doc(R"({"stroke": [[10, 10], [20, 10]], "scale": [2, 1]})"),
                 "c.json: constraints[0].width: missing");
  expect_invalid(doc(R"({"polygon": [[1, 1], [5, 1], [5, 5]], "radius": 3, "scale": [2, 1]})"),
                 "c.json: constraints[0].radius: only allowed with \"point\"");
}

TEST(ConstraintsBadInput, ExactlyOneWhereAndOneWhat) {
  expect_invalid(doc(R"({"point": [10, 10], "radius": 5, "scale": [2, 2],
                         "stretch": [[2, 0], [0, 2]]})"),
                 "c.json: constraints[0]: needs exactly one of \"stretch\", \"scale\", \"frame\" "
                 "(got \"stretch\" and \"scale\")");
  expect_invalid(
      doc(R"({"point": [10, 10], "radius": 5})"),
      "c.json: constraints[0]: needs one of \"stretch\", \"scale\", \"frame\" (got none)");
  expect_invalid(doc(R"({"scale": [2, 2]})"),
                 "c.json: constraints[0]: needs one of \"point\", \"polygon\", \"stroke\"");
  expect_invalid(doc(R"({"point": [10, 10], "radius": 5, "polygon": [[1, 1], [5, 1], [5, 5]],
                         "scale": [2, 2]})"),
                 "needs exactly one of \"point\", \"polygon\", \"stroke\" (got 2)");
  expect_invalid(doc(R"({"point": [10, 10], "radius": 5, "stretch": [[2, 0], [0, 2]],
                         "angle_deg": 3})"),
                 "c.json: constraints[0].angle_deg: only allowed with \"scale\"");
  expect_invalid(doc(R"({"point": [10, 10], "radius": 5, "scale": [2, 2], "scale_end": [1, 1]})"),
                 "c.json: constraints[0].scale_end: only allowed with \"stroke\"");
}

TEST(ConstraintsBadInput, Border) {
  expect_invalid(doc("", R"("border": "zero", )"),
                 "c.json: border: must be \"fixed\", \"identity\" or \"free\" (got \"zero\")");
}

TEST(ConstraintsBadInput, PinsOutsideTheImage) {
  expect_invalid(doc("", R"("pins": [[10, 10], [-1, 5]], )"),
                 "c.json: pins[1]: (-1, 5) is outside the image");
  expect_invalid(doc(R"({"point": [10, 10], "radius": 5, "scale": [2, 2], "pins": [[10, 121]]})"),
                 "c.json: constraints[0].pins[0]: (10, 121) is outside the image");
}

TEST(ConstraintsBadInput, ContradictingPins) {
  // Both pins in a disk magnified 2x: their distance would double.
  expect_invalid(doc(R"({"point": [50, 50], "radius": 20, "scale": [2, 2],
                         "pins": [[45, 50]]})",
                     R"("pins": [[55, 50]], )"),
                 "c.json: constraints[0].pins[0]: (45, 50) contradicts pins[0] (55, 50): both lie "
                 "in constraints[0], whose stretch changes their distance by a factor 2");
  // Along a stroke scaled 2x along its tangent.
  expect_invalid(doc(R"({"stroke": [[10, 60], [100, 60]], "width": 10, "scale": [2, 1],
                         "pins": [[20, 60], [40, 61]]})"),
                 "c.json: constraints[0].pins[1]: (40, 61) contradicts constraints[0].pins[0]");
  // Across that stroke the scale is 1: no contradiction.
  EXPECT_NO_THROW(parse(doc(R"({"stroke": [[10, 60], [100, 60]], "width": 10, "scale": [2, 1],
                                "pins": [[20, 57], [20, 63]]})")));
  // A rotation keeps distances; 0.5% is within the tolerance; pins in different regions are free.
  EXPECT_NO_THROW(
      parse(doc(R"({"point": [50, 50], "radius": 20, "stretch": [[0.6, -0.8], [0.8, 0.6]],
                                "pins": [[45, 50], [55, 50]]},
                               {"point": [150, 50], "radius": 20, "scale": [1.005, 1.005],
                                "pins": [[145, 50], [155, 50]]},
                               {"point": [100, 100], "radius": 5, "scale": [3, 3],
                                "pins": [[100, 100]]})")));
}

TEST(ConstraintsBadInput, DuplicatePinsAreMerged) {
  const ConstraintSet s =
      parse(doc(R"({"point": [50, 50], "radius": 20, "scale": [2, 2], "pins": [[45, 50]]})",
                R"("pins": [[45, 50], [45, 50], [5, 5]], )"));
  ASSERT_EQ(s.pins.size(), 2u);
  EXPECT_EQ(s.pins[0], Vec2(45, 50));
  EXPECT_EQ(s.pins[1], Vec2(5, 5));
}

TEST(ConstraintsBadInput, UnreadableFileIsAnIoError) {
  EXPECT_THROW(read_constraints("/nonexistent/dir/c.json", kW, kH), IoError);
  EXPECT_THROW(parse_constraints(doc(""), "c.json", 0.0, 10.0), InvalidInput);
}

// ---------------------------------------------------------------------------
// Parsing of every where / what form.

TEST(ConstraintsParse, ScaleAngleShear) {
  const ConstraintSet s = parse(doc(R"(
    {"point": [10, 10], "radius": 5, "scale": [2, 1], "angle_deg": 90},
    {"point": [10, 10], "radius": 5, "scale": [2, 3], "shear": 0.5},
    {"point": [10, 10], "radius": 5, "scale": [2, 1], "angle_deg": 45, "shear": 1},
    {"point": [10, 10], "radius": 5, "scale": [1.5, 0.5]})"));
  ASSERT_EQ(s.items.size(), 4u);
  expect_mat(s.items[0].stretch, mat(1, 0, 0, 2));
  expect_mat(s.items[1].stretch, mat(2, 0.5, 0, 3));
  // R(45) [[2, 1], [0, 1]] R(45)^T, worked by hand.
  expect_mat(s.items[2].stretch, mat(1.0, 1.0, 0.0, 2.0));
  expect_mat(s.items[3].stretch, mat(1.5, 0, 0, 0.5));
  EXPECT_EQ(s.items[0].form, ConstraintItem::Form::scale);
  EXPECT_EQ(s.items[0].angle_deg, 90.0);
  EXPECT_EQ(s.items[1].shear, 0.5);
  EXPECT_EQ(s.border, ConstraintSet::Border::fixed);  // the default
  EXPECT_EQ(s.source, "c.json");
}

TEST(ConstraintsParse, StretchIsRowMajorAndFrameListsColumns) {
  const ConstraintSet s = parse(doc(R"(
    {"polygon": [[10, 10], [60, 10], [60, 40]], "stretch": [[2, 1], [0.5, 3]]},
    {"polygon": [[10, 10], [60, 10], [60, 40]], "frame": [[2, 0], [1, 4]]})",
                                    R"("border": "free", )"));
  ASSERT_EQ(s.items.size(), 2u);
  EXPECT_EQ(s.items[0].form, ConstraintItem::Form::stretch);
  expect_mat(s.items[0].stretch, mat(2, 1, 0.5, 3), 0.0);
  // v = (2, 0), w = (1, 4) are the columns; S = frame^-1.
  EXPECT_EQ(s.items[1].form, ConstraintItem::Form::frame);
  expect_mat(s.items[1].frame, mat(2, 1, 0, 4), 0.0);
  expect_mat(s.items[1].stretch, mat(0.5, -0.125, 0, 0.25));
  expect_mat(item_stretch(s.items[1]) * s.items[1].frame, Mat2::Identity());
  EXPECT_EQ(s.border, ConstraintSet::Border::free);
}

TEST(ConstraintsParse, Regions) {
  const ConstraintSet s = parse(doc(R"(
    {"point": [100, 60], "radius": 25, "scale": [2, 2]},
    {"polygon": [[10, 10], [60, 10], [60, 40], [10, 10]], "scale": [2, 2]},
    {"stroke": [[120, 20], [160, 40], [180, 90]], "width": 12, "scale": [2, 1],
     "scale_end": [1, 3]})"));
  ASSERT_EQ(s.items.size(), 3u);
  EXPECT_EQ(s.items[0].where.kind, ConstraintRegion::Kind::disk);
  EXPECT_EQ(s.items[0].where.points.at(0), Vec2(100, 60));
  EXPECT_EQ(s.items[0].where.radius, 25.0);
  EXPECT_EQ(s.items[1].where.kind, ConstraintRegion::Kind::polygon);
  EXPECT_EQ(s.items[1].where.points.size(), 3u);  // the closing vertex is dropped
  EXPECT_EQ(s.items[2].where.kind, ConstraintRegion::Kind::stroke);
  EXPECT_EQ(s.items[2].where.width, 12.0);
  EXPECT_TRUE(s.items[2].has_scale_end);
  expect_mat(item_stretch(s.items[2], 0.0), mat(2, 0, 0, 1));
  expect_mat(item_stretch(s.items[2], 0.5), mat(1.5, 0, 0, 2));
  expect_mat(item_stretch(s.items[2], 1.0), mat(1, 0, 0, 3));
}

TEST(ConstraintsParse, ReadsAFileAndRoundTrips) {
  const std::string path =
      std::string(FRAMEFIELD_SOURCE_DIR) + "/tests/data/image/constraints_example.json";
  const ConstraintSet a = read_constraints(path, kW, kH);
  EXPECT_EQ(a.source, path);
  ASSERT_EQ(a.items.size(), 4u);
  ASSERT_EQ(a.pins.size(), 3u);  // (10, 10) is listed twice
  const ConstraintSet b = parse_constraints(constraints_to_json(a), "again.json", kW, kH);
  ASSERT_EQ(b.items.size(), a.items.size());
  EXPECT_EQ(b.border, a.border);
  ASSERT_EQ(b.pins.size(), a.pins.size());
  for (size_t i = 0; i < a.pins.size(); ++i) EXPECT_EQ(b.pins[i], a.pins[i]);
  for (size_t k = 0; k < a.items.size(); ++k) {
    const ConstraintItem &x = a.items[k], &y = b.items[k];
    EXPECT_EQ(x.where.kind, y.where.kind);
    EXPECT_EQ(x.where.points, y.where.points);
    EXPECT_EQ(x.where.radius, y.where.radius);
    EXPECT_EQ(x.where.width, y.where.width);
    EXPECT_EQ(x.form, y.form);
    EXPECT_EQ(x.stretch, y.stretch);
    EXPECT_EQ(x.frame, y.frame);
    EXPECT_EQ(x.scale, y.scale);
    EXPECT_EQ(x.angle_deg, y.angle_deg);
    EXPECT_EQ(x.shear, y.shear);
    EXPECT_EQ(x.has_scale_end, y.has_scale_end);
    EXPECT_EQ(x.scale_end, y.scale_end);
    EXPECT_EQ(x.pins, y.pins);
  }
  EXPECT_EQ(constraints_to_json(b), constraints_to_json(a));
}

TEST(ConstraintsParse, RoundTripKeepsFullPrecision) {
  ConstraintSet s;
  ConstraintItem item;
  item.where.kind = ConstraintRegion::Kind::disk;
  item.where.points = {Vec2(1.0 / 3.0, 2.0 / 7.0)};
  item.where.radius = std::sqrt(2.0);
  item.stretch = mat(1.1, 0.1 / 3.0, -0.2, std::exp(0.1));
  s.items.push_back(item);
  const ConstraintSet t = parse_constraints(constraints_to_json(s), "x.json", kW, kH);
  ASSERT_EQ(t.items.size(), 1u);
  EXPECT_EQ(t.items[0].where.points[0], item.where.points[0]);
  EXPECT_EQ(t.items[0].where.radius, item.where.radius);
  EXPECT_EQ(t.items[0].stretch, item.stretch);
}

// ---------------------------------------------------------------------------
// Outlines

namespace {

double polygon_area(const std::vector<Vec2>& p) {
  double a = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const Vec2 &u = p[i], &v = p[(i + 1) % p.size()];
    a += u.x() * v.y() - u.y() * v.x();
  }
  return 0.5 * a;
}

double distance_to_polyline(const std::vector<Vec2>& s, const Vec2& p) {
  double best = 1e300;
  for (size_t i = 0; i + 1 < s.size(); ++i) {
    const Vec2 d = s[i + 1] - s[i];
    const double t = std::clamp((p - s[i]).dot(d) / d.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (s[i] + t * d - p).norm());
  }
  return best;
}

}  // namespace

TEST(ConstraintsOutlines, DiskIsARegularPolygonWithinHalfAPixel) {
  for (double r : {2.0, 25.0, 400.0}) {
    const ConstraintSet s = parse_constraints(
        doc(R"({"point": [500, 500], "radius": )" + std::to_string(r) + R"(, "scale": [2, 2]})"),
        "c.json", 1000, 1000);
    const auto out = constraint_outlines(s, 1000, 1000);
    ASSERT_EQ(out.size(), 1u);
    const size_t n = out[0].size();
    EXPECT_GE(n, 8u);
    for (const Vec2& p : out[0]) EXPECT_NEAR((p - Vec2(500, 500)).norm(), r, 1e-9);
    const double sagitta = r * (1.0 - std::cos(kPi / n));
    EXPECT_LE(sagitta, 0.5);
    EXPECT_GT(polygon_area(out[0]), 0.0);  // counter-clockwise
  }
}

TEST(ConstraintsOutlines, DiskIsClippedToTheImage) {
  const ConstraintSet s = parse(doc(R"({"point": [5, 60], "radius": 20, "scale": [2, 2]})"));
  const auto out = constraint_outlines(s, kW, kH);
  ASSERT_EQ(out.size(), 1u);
  int on_border = 0;
  for (const Vec2& p : out[0]) {
    EXPECT_GE(p.x(), 0.0);
    EXPECT_LE((p - Vec2(5, 60)).norm(), 20.0 + 1e-9);
    on_border += p.x() == 0.0;
  }
  EXPECT_EQ(on_border, 2);
  // Area of the clipped disk: circle minus the segment cut off at x = 0.
  const double r = 20, h = 5, segment = r * r * std::acos(h / r) - h * std::sqrt(r * r - h * h);
  EXPECT_NEAR(polygon_area(out[0]), kPi * r * r - segment, 0.02 * kPi * r * r);
}

TEST(ConstraintsOutlines, StraightStrokeIsACapsule) {
  const ConstraintSet s =
      parse(doc(R"({"stroke": [[40, 60], [140, 60]], "width": 20, "scale": [2, 1]})"));
  const auto out = constraint_outlines(s, kW, kH);
  ASSERT_EQ(out.size(), 1u);
  for (const Vec2& p : out[0])
    EXPECT_NEAR(distance_to_polyline(s.items[0].where.points, p), 10.0, 1e-9);
  // Rectangle plus two half 10-gons (10 segments per circle of radius 10).
  EXPECT_NEAR(std::abs(polygon_area(out[0])), 100 * 20 + 5 * 100 * std::sin(2 * kPi / 10), 1e-6);
}

TEST(ConstraintsOutlines, BentStrokeOutlineIsTheBoundaryOfTheUnion) {
  // A sharp V and a smooth arc of many short segments: no outline point may lie
  // inside the region (the inner sides of the joins are cut away).
  std::string arc = "[";
  for (int i = 0; i <= 40; ++i) {
    const double a = kPi * i / 40.0;
    arc += (i ? ", [" : "[") + std::to_string(100 + 40 * std::cos(a)) + ", " +
           std::to_string(100 - 40 * std::sin(a)) + "]";
  }
  arc += "]";
  const ConstraintSet s =
      parse(doc(R"({"stroke": [[20, 20], [60, 100], [70, 20]], "width": 16, "scale": [2, 1]},
                                       {"stroke": )" +
                arc + R"(, "width": 12, "scale": [2, 1]})"));
  for (int k = 0; k < 2; ++k) {
    const auto out = item_outlines(s.items[k], kW, kH);
    ASSERT_EQ(out.size(), 1u) << "item " << k;
    const double r = 0.5 * s.items[k].where.width;
    for (const Vec2& p : out[0]) {
      if (p.x() == 0.0 || p.y() == 0.0 || p.x() == kW || p.y() == kH) continue;
      // The outline follows the polyline simplified to kStrokeSimplification.
      const double d = distance_to_polyline(s.items[k].where.points, p);
      EXPECT_GT(d, r - 0.5 - kStrokeSimplification - 1e-9) << "item " << k << " point "
                                                            << p.transpose();
      EXPECT_LT(d, r + kStrokeSimplification + 1e-6) << "item " << k << " point "
                                                     << p.transpose();
    }
    // Area agrees with a pixel count of the exact region (up to the polygonisation).
    double count = 0;
    for (double y = 0.25; y < kH; y += 0.5)
      for (double x = 0.25; x < kW; x += 0.5)
        count += distance_to_polyline(s.items[k].where.points, Vec2(x, y)) <= r ? 0.25 : 0.0;
    EXPECT_NEAR(std::abs(polygon_area(out[0])), count, 0.03 * count) << "item " << k;
  }
}

TEST(ConstraintsOutlines, ClosedStrokeRingHasAHole) {
  const ConstraintSet s = parse(doc(
      R"({"stroke": [[40, 30], [120, 30], [120, 90], [40, 90], [40, 30]], "width": 10, "scale": [2, 1]})"));
  const auto out = constraint_outlines(s, kW, kH);
  ASSERT_EQ(out.size(), 2u);
  // One loop counter-clockwise (outer), one clockwise (hole).
  EXPECT_LT(polygon_area(out[0]) * polygon_area(out[1]), 0.0);
}

// ---------------------------------------------------------------------------
// assign_constraints on a regular grid (10 px squares split into triangles).

namespace {

Vec2 centroid(const TriMesh& m, int f) {
  Vec2 c = Vec2::Zero();
  for (int i = 0; i < 3; ++i) c += m.V.row(m.F(f, i)).head<2>().transpose();
  return c / 3.0;
}

bool touches_border(const TriMesh& m, int f) {
  for (int i = 0; i < 3; ++i) {
    const double x = m.V(m.F(f, i), 0), y = m.V(m.F(f, i), 1);
    if (x == 0 || y == 0 || x == kW || y == kH) return true;
  }
  return false;
}

}  // namespace

TEST(ConstraintsAssign, BorderIdentityKeepsTheBorder) {
  const TriMesh m = make_grid(20, 12, kW, kH);
  const ConstraintSet s = parse(doc(R"({"point": [100, 60], "radius": 25, "scale": [2, 2]})"));
  const FaceStretch fs = assign_constraints(m, s, kW, kH);
  std::vector<int> item(m.num_faces(), -2);
  for (size_t i = 0; i < fs.faces.size(); ++i) {
    item[fs.faces[i]] = fs.item[i];
    if (fs.item[i] == -1) expect_mat(fs.stretch[i], Mat2::Identity(), 0.0);
    if (fs.item[i] == 0) expect_mat(fs.stretch[i], 2.0 * Mat2::Identity());
    if (i > 0) {
      EXPECT_LT(fs.faces[i - 1], fs.faces[i]);
    }
  }
  int in_disk = 0;
  for (int f = 0; f < m.num_faces(); ++f) {
    const bool disk = (centroid(m, f) - Vec2(100, 60)).norm() < 24.0;  // well inside
    const bool out = (centroid(m, f) - Vec2(100, 60)).norm() > 25.0;
    if (disk) {
      EXPECT_EQ(item[f], 0) << f;
    }
    in_disk += item[f] == 0;
    if (out) {
      EXPECT_EQ(item[f], touches_border(m, f) ? -1 : -2) << f;
    }
  }
  EXPECT_GT(in_disk, 30);  // the disk covers ~39 faces of 50 px^2
}

TEST(ConstraintsAssign, ItemsWinOverTheBorderAndLaterItemsWin) {
  const TriMesh m = make_grid(20, 12, kW, kH);
  const ConstraintSet s = parse(doc(R"({"point": [0, 0], "radius": 50, "scale": [2, 2]},
                                       {"polygon": [[0, 0], [30, 0], [30, 30], [0, 30]], "scale": [3, 3]})"));
  const FaceStretch fs = assign_constraints(m, s, kW, kH);
  for (size_t i = 0; i < fs.faces.size(); ++i) {
    const Vec2 c = centroid(m, fs.faces[i]);
    if (c.x() < 30 && c.y() < 30) {
      EXPECT_EQ(fs.item[i], 1);
      expect_mat(fs.stretch[i], 3.0 * Mat2::Identity());
    } else if (c.norm() < 49) {
      EXPECT_EQ(fs.item[i], 0);
    } else if (c.norm() > 50) {
      EXPECT_EQ(fs.item[i], -1);
    }
  }
}

TEST(ConstraintsAssign, BorderFreeOnlyUsesTheItems) {
  const TriMesh m = make_grid(20, 12, kW, kH);
  const ConstraintSet s =
      parse(doc(R"({"point": [100, 60], "radius": 25, "scale": [2, 2]})", R"("border": "free", )"));
  const FaceStretch fs = assign_constraints(m, s, kW, kH);
  ASSERT_FALSE(fs.faces.empty());
  for (size_t i = 0; i < fs.faces.size(); ++i) {
    EXPECT_EQ(fs.item[i], 0);
    EXPECT_LT((centroid(m, fs.faces[i]) - Vec2(100, 60)).norm(), 25.0);
  }
  const ConstraintSet none = parse(doc("", R"("border": "free", )"));
  EXPECT_TRUE(assign_constraints(m, none, kW, kH).faces.empty());
}

TEST(ConstraintsAssign, StrokeStretchFollowsTheTangent) {
  const TriMesh m = make_grid(40, 24, kW, kH);
  const ConstraintSet s = parse(doc(R"(
      {"stroke": [[30, 10], [30, 110]], "width": 16, "scale": [2, 1]},
      {"stroke": [[80, 20], [160, 100]], "width": 16, "scale": [2, 1]})",
                                    R"("border": "free", )"));
  const FaceStretch fs = assign_constraints(m, s, kW, kH);
  int n0 = 0, n1 = 0;
  for (size_t i = 0; i < fs.faces.size(); ++i) {
    if (fs.item[i] == 0) {
      // Vertical stroke: 2x along y.
      expect_mat(fs.stretch[i], mat(1, 0, 0, 2));
      ++n0;
    } else {
      ASSERT_EQ(fs.item[i], 1);
      // Diagonal stroke at 45 degrees: R(45) diag(2, 1) R(45)^T.
      expect_mat(fs.stretch[i], mat(1.5, 0.5, 0.5, 1.5));
      ++n1;
    }
  }
  EXPECT_GT(n0, 50);
  EXPECT_GT(n1, 50);
}

TEST(ConstraintsAssign, StrokeScaleIsInterpolatedAlongTheArcLength) {
  const TriMesh m = make_grid(40, 24, kW, kH);
  // An L: 80 px along x, then 80 px along y; the scale goes from 1 to 3 along it.
  const ConstraintSet s = parse(doc(R"(
      {"stroke": [[20, 20], [100, 20], [100, 100]], "width": 10, "scale": [1, 1],
       "scale_end": [3, 1]})",
                                    R"("border": "free", )"));
  const FaceStretch fs = assign_constraints(m, s, kW, kH);
  int checked = 0;
  for (size_t i = 0; i < fs.faces.size(); ++i) {
    const Vec2 c = centroid(m, fs.faces[i]);
    if (c.x() > 22 && c.x() < 95) {  // first leg, tangent +x
      const double t = (c.x() - 20) / 160.0;
      expect_mat(fs.stretch[i], mat(1 + 2 * t, 0, 0, 1), 1e-9);
      ++checked;
    } else if (c.y() > 25 && c.y() < 98) {  // second leg, tangent +y
      const double t = (80 + c.y() - 20) / 160.0;
      expect_mat(fs.stretch[i], mat(1, 0, 0, 1 + 2 * t), 1e-9);
      ++checked;
    }
  }
  EXPECT_GT(checked, 60);
}

TEST(ConstraintsAssign, PinsNeedAVertexWithinHalfAPixel) {
  const TriMesh m = make_grid(20, 12, kW, kH);
  const ConstraintSet ok = parse(doc("", R"("pins": [[10.3, 19.8], [200, 120]], )"));
  const FaceStretch fs = assign_constraints(m, ok, kW, kH);
  ASSERT_EQ(fs.pin_vertex.size(), 2u);
  EXPECT_EQ(m.V.row(fs.pin_vertex[0]).head<2>().transpose(), Vec2(10, 20));
  EXPECT_EQ(m.V.row(fs.pin_vertex[1]).head<2>().transpose(), Vec2(200, 120));
  const ConstraintSet bad = parse(doc("", R"("pins": [[10, 10], [15, 15]], )"));
  try {
    assign_constraints(m, bad, kW, kH);
    ADD_FAILURE() << "no exception";
  } catch (const InvalidInput& e) {
    EXPECT_NE(
        std::string(e.what()).find("c.json: pins[1] (15, 15) has no mesh vertex within 0.5 px"),
        std::string::npos)
        << e.what();
  }
}
