// End-to-end tests of the frameview window under a private Xvfb server with Mesa's
// software OpenGL: scripted events, real mouse events (xdotool), the saved constraints
// (an exact round trip), the export (identical to framewarp on the saved file), the
// screenshots (the handles where they must be) and bad input. Where no X server can be
// started the tests skip with a message.

#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>

#include "frameview_runner.h"
#include "framefield/imageio/image_io.h"
#include "framefield/warp2d/constraints.h"

namespace fs = std::filesystem;
namespace ff = framefield;
using namespace framefield::test;

namespace {

const std::string kImage = kFrameviewImage;

}  // namespace

TEST(Frameview, ScriptEditsSavesExportsAndDrawsTheHandles) {
  Xvfb x;
  if (!x.ok()) GTEST_SKIP() << "no display server: " << x.why();
  const std::string json = unique_name("c.json"), exported = unique_name("warped.png"),
                    shot = unique_name("shot.png");
  for (const auto& f : {json, exported, shot}) fs::remove(f);
  const std::string script = write_text_file(unique_name("script.txt"),
                                             "add-point 200 150 60\n"
                                             "wait\n"
                                             "drag 200 150 240 180\n"
                                             "wait\n"
                                             "set-scale 0 1.8 1.4\n"
                                             "wait\n"
                                             "screenshot " + shot + "\n"
                                             "save " + json + "\n"
                                             "export " + exported + "\n"
                                             "quit\n");
  const ViewerRun r = frameview(x, kImage + " --print-view --script " + script);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("error"), std::string::npos) << r.err;

  // The saved file: the edited constraint, and an exact round trip.
  const std::string text = read_text_file(json);
  const ff::ConstraintSet set = ff::parse_constraints(text, json, 512, 512);
  ASSERT_EQ(set.items.size(), 1u);
  const ff::ConstraintItem& item = set.items[0];
  EXPECT_EQ(item.where.kind, ff::ConstraintRegion::Kind::disk);
  EXPECT_NEAR(item.where.points[0].x(), 240.0, 1e-9);
  EXPECT_NEAR(item.where.points[0].y(), 180.0, 1e-9);
  EXPECT_EQ(item.where.radius, 60.0);
  EXPECT_EQ(item.scale, ff::Vec2(1.8, 1.4));
  EXPECT_EQ(ff::constraints_to_json(set), text);

  // The export is framewarp's output on the saved file, pixel for pixel.
  const std::string reference = unique_name("framewarp.png");
  const ff::test::Outcome fw =
      ff::test::run_app("framewarp", kImage + " -c " + json + " -o " + reference + " -q");
  ASSERT_EQ(fw.code, 0) << fw.err;
  const ff::Image a = ff::read_image(exported), b = ff::read_image(reference);
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  EXPECT_EQ(a.channels, b.channels);
  EXPECT_TRUE(a.data == b.data) << "the export differs from framewarp's output";

  // The screenshot: not blank, the handles where the constraint is.
  const ff::Image s = ff::read_image(shot);
  ASSERT_EQ(s.width, 1280);
  ASSERT_EQ(s.height, 800);
  std::set<int> colours;
  for (std::size_t i = 0; i < s.pixel_count(); i += 97) {
    const std::uint8_t* p = s.pixels<std::uint8_t>() + i * s.channels;
    colours.insert(p[0] << 16 | p[1] << 8 | p[2]);
  }
  EXPECT_GT(colours.size(), 500u) << "the screenshot looks blank";
  const View v = last_view(r.out);
  ASSERT_GT(v.s, 0.0) << r.out;
  const auto c = v.at(240, 180), u = v.at(240 + 60 * 1.8, 180), w = v.at(240, 180 + 60 * 1.4);
  EXPECT_TRUE(colour_near(s, c.first, c.second, kYellow)) << "no centre handle";
  EXPECT_TRUE(colour_near(s, u.first, u.second, kRed)) << "no first arrow";
  EXPECT_TRUE(colour_near(s, w.first, w.second, kGreen)) << "no second arrow";
  // Nowhere else: the far corner of the image shows no handle colour.
  const auto far = v.at(480, 480);
  EXPECT_FALSE(colour_near(s, far.first, far.second, kYellow));
}

TEST(Frameview, RealMouseEventsAddAndDragAPoint) {
  Xvfb x;
  if (!x.ok()) GTEST_SKIP() << "no display server: " << x.why();
  if (!on_path("xdotool")) GTEST_SKIP() << "xdotool is not installed (scripts/setup.sh installs it)";
  const std::string json = unique_name("mouse.json");
  fs::remove(json);
  // The viewer runs on its own; xdotool clicks, drags, saves (Ctrl+S) and quits (Ctrl+Q).
  MouseSession m(x, kImage + " -c " + json);
  const View v = m.view();
  ASSERT_GT(v.s, 0.0) << m.err();
  // Each step waits until the viewer has seen the previous one (a loaded machine draws
  // few frames a second). Where the click lands exactly (window pixels back to image
  // pixels):
  const auto [cx, cy] = m.landing(150, 150);
  EXPECT_EQ(m.move(150, 150, "click 1"), 0);
  ASSERT_TRUE(m.wait_for(m.out_file(), "add", 1)) << m.out();
  EXPECT_EQ(m.move(cx, cy, "mousedown 1"), 0);
  ASSERT_TRUE(m.wait_for(m.out_file(), "grab", 1)) << m.out();
  for (int k = 1; k <= 8; ++k) EXPECT_EQ(m.move(cx + 8 * k, cy + 5 * k), 0);
  EXPECT_EQ(m.xdo("mouseup 1"), 0);
  ASSERT_TRUE(m.wait_for(m.out_file(), "release", 1)) << m.out();
  ASSERT_TRUE(m.key_until("ctrl+s", m.err_file(), "saved", 1)) << m.err();
  EXPECT_EQ(m.quit(), 0) << m.err();

  const std::string text = read_text_file(json);
  ASSERT_FALSE(text.empty()) << "nothing saved: " << m.err();
  const ff::ConstraintSet set = ff::parse_constraints(text, json, 512, 512);
  ASSERT_EQ(set.items.size(), 1u) << text;
  // Added where clicked, then moved by the drag's 64 x 40 image pixels (each mouse
  // position is rounded to a window pixel: 1 / scale image pixels).
  const double tol = 1.0 / v.s + 1e-9;
  EXPECT_NEAR(set.items[0].where.points[0].x(), cx + 64.0, tol);
  EXPECT_NEAR(set.items[0].where.points[0].y(), cy + 40.0, tol);
}

TEST(Frameview, BadInputIsAMessageNotACrash) {
  Xvfb x;
  if (!x.ok()) GTEST_SKIP() << "no display server: " << x.why();
  const std::string shot = unique_name("bad_shot.png");
  const std::string script = write_text_file(unique_name("bad_script.txt"), "wait\nscreenshot " + shot + "\nquit\n");

  // An unreadable image: the window opens, shows the message, exits 2 under --script.
  const std::string bad_image = write_text_file(unique_name("not_an_image.png"), "no pixels here");
  ViewerRun r = frameview(x, bad_image + " --script " + script);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("frameview: error:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(bad_image), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(shot)) << "no screenshot of the message";

  // Bad JSON: named with its line, the image still shown.
  const std::string bad_json = write_text_file(unique_name("bad.json"), "{ \"version\": 1,\n  nope }");
  r = frameview(x, kImage + " -c " + bad_json + " --script " + script);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(bad_json), std::string::npos) << r.err;

  // A script with an unknown command: refused before the window opens.
  const std::string bad_script = write_text_file(unique_name("unknown.txt"), "wait\nfly 1 2\n");
  r = frameview(x, kImage + " --script " + bad_script);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(bad_script + ":2: unknown command 'fly'"), std::string::npos) << r.err;
}
