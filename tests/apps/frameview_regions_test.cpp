// Polygon regions and strokes in the frameview window (under a private Xvfb, skipped
// where none can be started): drawn by script and by real mouse and key events
// (xdotool), finished by Enter, a double click or a click on the first vertex,
// cancelled by Esc, their vertices dragged; checked in the saved constraints file.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "framefield/imageio/image_io.h"
#include "framefield/warp2d/constraints.h"
#include "frameview_runner.h"

namespace fs = std::filesystem;
namespace ff = framefield;
using namespace framefield::test;
using Kind = ff::ConstraintRegion::Kind;

namespace {

void expect_point(const ff::Vec2& p, double x, double y, double tol) {
  EXPECT_NEAR(p.x(), x, tol);
  EXPECT_NEAR(p.y(), y, tol);
}

}  // namespace

TEST(FrameviewRegions, ScriptDrawsPolygonsAndStrokesAndDragsTheirVertices) {
  Xvfb x;
  if (!x.ok()) GTEST_SKIP() << "no display server: " << x.why();
  const std::string json = unique_name("regions.json"), shot = unique_name("regions.png");
  fs::remove(json);
  const std::string script = write_text_file(unique_name("regions.txt"),
                                             "add-polygon 100 100 220 110 200 230 90 200\n"
                                             "wait\n"
                                             "drag 220 110 260 120\n"  // a vertex of it
                                             "wait\n"
                                             "add-stroke 20 300 60 420 80\n"
                                             "wait\n"
                                             "key s\n"  // the stroke tool: clicks, then Enter
                                             "click 300 300\n"
                                             "click 400 320\n"
                                             "click 450 420\n"
                                             "key enter\n"
                                             "key s\n"
                                             "key g\n"  // a polygon closed on its first vertex
                                             "click 50 350\n"
                                             "click 150 350\n"
                                             "click 100 450\n"
                                             "click 50 350\n"
                                             "click 300 150\n"  // cancelled by Esc
                                             "click 350 160\n"
                                             "key escape\n"
                                             "click 300 40\n"  // ended by a double click
                                             "click 400 40\n"
                                             "click 350 90\n"
                                             "key backspace\n"  // drops (350, 90)
                                             "click 380 80\n"
                                             "double-click 380 80\n"
                                             "wait\n"
                                             "screenshot " + shot + "\n"
                                             "save " + json + "\n"
                                             "quit\n");
  const ViewerRun r = frameview(x, kFrameviewImage + " --print-view --script " + script);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("error"), std::string::npos) << r.err;

  const std::string text = read_text_file(json);
  const ff::ConstraintSet set = ff::parse_constraints(text, json, 512, 512);
  EXPECT_EQ(ff::constraints_to_json(set), text);
  ASSERT_EQ(set.items.size(), 5u) << text;
  // add-polygon, its second vertex dragged by (40, 10): exact numbers.
  const ff::ConstraintRegion& a = set.items[0].where;
  EXPECT_EQ(a.kind, Kind::polygon);
  ASSERT_EQ(a.points.size(), 4u);
  EXPECT_EQ(a.points[0], ff::Vec2(100, 100));
  expect_point(a.points[1], 260, 120, 1e-9);
  EXPECT_EQ(a.points[2], ff::Vec2(200, 230));
  EXPECT_EQ(set.items[0].scale, ff::Vec2(1.5, 1.5));
  // add-stroke: width first.
  const ff::ConstraintRegion& b = set.items[1].where;
  EXPECT_EQ(b.kind, Kind::stroke);
  EXPECT_EQ(b.width, 20.0);
  ASSERT_EQ(b.points.size(), 2u);
  EXPECT_EQ(b.points[1], ff::Vec2(420, 80));
  EXPECT_EQ(set.items[1].scale, ff::Vec2(1.5, 1.0));
  // The tools (clicks go through the window's coordinates: near, not exact).
  const ff::ConstraintRegion& c = set.items[2].where;
  EXPECT_EQ(c.kind, Kind::stroke);
  ASSERT_EQ(c.points.size(), 3u);
  expect_point(c.points[2], 450, 420, 1e-6);
  EXPECT_GT(c.width, 0.0);
  const ff::ConstraintRegion& d = set.items[3].where;
  EXPECT_EQ(d.kind, Kind::polygon);
  ASSERT_EQ(d.points.size(), 3u) << "the closing click added a vertex";
  expect_point(d.points[2], 100, 450, 1e-6);
  const ff::ConstraintRegion& e = set.items[4].where;
  EXPECT_EQ(e.kind, Kind::polygon);
  ASSERT_EQ(e.points.size(), 3u);
  expect_point(e.points[0], 300, 40, 1e-6);
  expect_point(e.points[2], 380, 80, 1e-6);

  // The last polygon is selected: its vertices are drawn as handles.
  const ff::Image s = ff::read_image(shot);
  const View v = last_view(r.out);
  ASSERT_GT(v.s, 0.0) << r.out;
  for (const ff::Vec2& p : e.points) {
    const auto w = v.at(p.x(), p.y());
    EXPECT_TRUE(colour_near(s, w.first, w.second, kOrange)) << "no vertex handle at " << p.transpose();
  }
  const auto far = v.at(480, 480);
  EXPECT_FALSE(colour_near(s, far.first, far.second, kOrange));
}

TEST(FrameviewRegions, ARegionTheFileFormatRefusesIsAMessage) {
  Xvfb x;
  if (!x.ok()) GTEST_SKIP() << "no display server: " << x.why();
  const std::string json = unique_name("refused.json");
  fs::remove(json);
  // A bow tie crosses itself; a stroke needs two points (the parser checks the count).
  const std::string script = write_text_file(unique_name("refused.txt"),
                                             "add-polygon 100 100 200 200 200 100 100 200\n"
                                             "key g\nclick 10 10\nclick 20 20\nkey enter\n"
                                             "save " + json + "\nquit\n");
  const ViewerRun r = frameview(x, kFrameviewImage + " --script " + script);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("script line 1: add-polygon:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("self-intersecting"), std::string::npos) << r.err;
  const ff::ConstraintSet set = ff::read_constraints(json, 512, 512);
  EXPECT_TRUE(set.items.empty()) << read_text_file(json);

  const std::string odd = write_text_file(unique_name("odd.txt"), "add-stroke 10 1 2 3 4 5\n");
  const ViewerRun o = frameview(x, kFrameviewImage + " --script " + odd);
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_NE(o.err.find(odd + ":1: add-stroke: the points need an x and a y each"), std::string::npos)
      << o.err;
}

TEST(FrameviewRegions, RealMouseAndKeysDrawAPolygonAndAStrokeAndDragAVertex) {
  Xvfb x;
  if (!x.ok()) GTEST_SKIP() << "no display server: " << x.why();
  if (!on_path("xdotool")) GTEST_SKIP() << "xdotool is not installed (scripts/setup.sh installs it)";
  const std::string json = unique_name("mouse_regions.json");
  fs::remove(json);
  MouseSession m(x, kFrameviewImage + " -c " + json);
  const View v = m.view();
  ASSERT_GT(v.s, 0.0) << m.err();
  const std::string& out = m.out_file();
  const double tol = 1.0 / v.s + 1e-9;

  // G, three clicks, Enter.
  ASSERT_TRUE(m.key_until("g", out, "tool polygon", 1)) << m.out();
  const double poly[3][2] = {{120, 120}, {260, 130}, {180, 260}};
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(m.move(poly[k][0], poly[k][1], "click 1"), 0);
    ASSERT_TRUE(m.wait_for(out, k == 0 ? " add" : " vertex", k == 0 ? 1 : k)) << m.out();
  }
  ASSERT_TRUE(m.key_until("Return", out, "finished polygon", 1)) << m.out();
  // S, two clicks, Enter: the stroke is selected, then its end is dragged by (30, 40).
  ASSERT_TRUE(m.key_until("s", out, "tool stroke", 1)) << m.out();
  EXPECT_EQ(m.move(320, 300, "click 1"), 0);
  ASSERT_TRUE(m.wait_for(out, " add", 2)) << m.out();
  EXPECT_EQ(m.move(420, 360, "click 1"), 0);
  ASSERT_TRUE(m.wait_for(out, " vertex", 3)) << m.out();
  ASSERT_TRUE(m.key_until("Return", out, "finished stroke", 1)) << m.out();
  const auto [ex, ey] = m.landing(420, 360);
  EXPECT_EQ(m.move(ex, ey, "mousedown 1"), 0);
  ASSERT_TRUE(m.wait_for(out, "grab", 1)) << m.out();
  for (int k = 1; k <= 5; ++k) EXPECT_EQ(m.move(ex + 6 * k, ey + 8 * k), 0);
  EXPECT_EQ(m.xdo("mouseup 1"), 0);
  ASSERT_TRUE(m.wait_for(out, "release", 1)) << m.out();
  ASSERT_TRUE(m.key_until("ctrl+s", m.err_file(), "saved", 1)) << m.err();
  EXPECT_EQ(m.quit(), 0) << m.err();

  const std::string text = read_text_file(json);
  ASSERT_FALSE(text.empty()) << "nothing saved: " << m.err();
  const ff::ConstraintSet set = ff::parse_constraints(text, json, 512, 512);
  ASSERT_EQ(set.items.size(), 2u) << text;
  const ff::ConstraintRegion& p = set.items[0].where;
  EXPECT_EQ(p.kind, Kind::polygon);
  ASSERT_EQ(p.points.size(), 3u) << text;
  for (int k = 0; k < 3; ++k) expect_point(p.points[k], poly[k][0], poly[k][1], tol);
  const ff::ConstraintRegion& s = set.items[1].where;
  EXPECT_EQ(s.kind, Kind::stroke);
  ASSERT_EQ(s.points.size(), 2u) << text;
  expect_point(s.points[0], 320, 300, tol);
  expect_point(s.points[1], ex + 30, ey + 40, tol);
}
