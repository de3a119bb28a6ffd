// The overlays and dialogs of the frameview window (under a private Xvfb, skipped where
// none can be started): the hatching of the field on the source and on the warped view
// (paper §4: dense where the field asks to grow, square and even once warped), and the
// Open dialog.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "framefield/imageio/image_io.h"
#include "framefield/warp2d/constraints.h"
#include "frameview_runner.h"

namespace fs = std::filesystem;
namespace ff = framefield;
using namespace framefield::test;

namespace {

double luminance(const std::array<int, 3>& p) { return 0.3 * p[0] + 0.59 * p[1] + 0.11 * p[2]; }

/// The distances in window pixels between consecutive hatch lines crossing the segment
/// from (x0, y0) to (x1, y1) (window pixels, axis-aligned): the runs of pixels that are
/// dark with the hatching and clearly lighter without it.
std::vector<double> line_gaps(const ff::Image& on, const ff::Image& off, double x0, double y0,
                              double x1, double y1) {
  const int n = static_cast<int>(std::lround(std::max(std::abs(x1 - x0), std::abs(y1 - y0))));
  std::vector<double> centres, gaps;
  int run_start = -1;
  for (int i = 0; i <= n + 1; ++i) {
    bool ink = false;
    if (i <= n) {
      const double x = x0 + (x1 - x0) * i / n, y = y0 + (y1 - y0) * i / n;
      const double a = luminance(pixel(on, x, y)), b = luminance(pixel(off, x, y));
      ink = a < 80.0 && b - a > 40.0;
    }
    if (ink && run_start < 0) run_start = i;
    if (!ink && run_start >= 0) {
      centres.push_back(0.5 * (run_start + i - 1));
      run_start = -1;
    }
  }
  for (size_t k = 1; k < centres.size(); ++k) gaps.push_back(centres[k] - centres[k - 1]);
  return gaps;
}

/// The dominant line spacing (window pixels) over 9 parallel segments through the
/// square of half size `half` (image pixels) about (cx, cy), along x (crossing the
/// lines along y) or along y: the gap with the most gaps within 1.5 px of it. (The
/// hatching's seams run along its lines and widen one gap here and there: a mean or a
/// median would count them.) 0 if no line was found.
double dominant_spacing(const ff::Image& on, const ff::Image& off, const View& v, double pane_x,
                        double cx, double cy, double half, bool along_x) {
  std::vector<double> gaps;
  for (int k = -4; k <= 4; ++k) {
    const double o = 0.1 * half * k + 4.0;  // off the handles' arrows through the centre
    const auto a = along_x ? v.at(cx - half, cy + o) : v.at(cx + o, cy - half);
    const auto b = along_x ? v.at(cx + half, cy + o) : v.at(cx + o, cy + half);
    const std::vector<double> g = line_gaps(on, off, a.first + pane_x, a.second, b.first + pane_x, b.second);
    gaps.insert(gaps.end(), g.begin(), g.end());
  }
  double best = 0.0;
  long best_count = 0;
  for (double g : gaps) {
    const long count = std::count_if(gaps.begin(), gaps.end(), [&](double h) { return std::abs(h - g) <= 1.5; });
    if (count > best_count) best = g, best_count = count;
  }
  return best;
}

double printed(const std::string& out, const std::string& word) {
  std::istringstream lines(out);
  std::string w;
  double value = 0.0;
  while (lines >> w)
    if (w == word) lines >> value;
  return value;
}

}  // namespace

TEST(FrameviewOverlay, TheHatchingIsDenseWhereTheFieldGrowsAndSquareOnceWarped) {
  Xvfb x;
  if (!x.ok()) GTEST_SKIP() << "no display server: " << x.why();
  const std::string on = unique_name("hatch_on.png"), off = unique_name("hatch_off.png");
  const std::string script = write_text_file(unique_name("hatch.txt"),
                                             "add-point 256 256 110\nwait\n"
                                             "screenshot " + on + "\n"
                                             "key h\nwait\n"
                                             "screenshot " + off + "\nquit\n");
  // A plain light grey picture, so that every line shows.
  const std::string grey = unique_name("grey.png");
  ff::Image g(512, 512, 3, ff::PixelType::u8);
  std::fill(g.data.begin(), g.data.end(), std::uint8_t{190});
  ff::write_image(grey, g);
  const ViewerRun r = frameview(x, grey + " --print-view --script " + script);
  ASSERT_EQ(r.code, 0) << r.err;
  const View v = last_view(r.out);
  const double spacing = printed(r.out, "hatch");  // image pixels for a unit frame
  ASSERT_GT(v.s, 0.0) << r.out;
  ASSERT_GT(spacing, 0.0) << r.out;
  const ff::Image a = ff::read_image(on), b = ff::read_image(off);
  const double unit = spacing * v.s;          // window pixels between lines of a unit frame
  const double warped_x = (1280.0 - 340.0) / 2;  // the warped pane starts there (panel 340 px)

  // The source view: inside the disk the field asks for 1.5 x 1.5, so the lines along
  // both directions are 1.5 times closer than a unit frame's.
  for (bool along_x : {true, false}) {
    const double s = dominant_spacing(a, b, v, 0.0, 256, 256, 70, along_x);
    EXPECT_NEAR(s, unit / 1.5, 0.15 * unit / 1.5) << "source, along " << (along_x ? "x" : "y");
  }
  // The warped view: the warp grew the disk by 1.5, so the carried field is a unit
  // cross field there: square cells of the unit spacing.
  for (bool along_x : {true, false}) {
    const double s = dominant_spacing(a, b, v, warped_x, 256, 256, 90, along_x);
    EXPECT_NEAR(s, unit, 0.15 * unit) << "warped, along " << (along_x ? "x" : "y");
  }
  // A picture compared with itself shows no lines (the measure sees only the hatching).
  EXPECT_TRUE(line_gaps(a, a, 0, 400, 1280 - 340, 400).empty());
}

namespace {

/// The entries of every "dialog DIR : ENTRY ..." line printed, in order.
std::vector<std::pair<std::string, std::string>> listings(const std::string& out) {
  std::vector<std::pair<std::string, std::string>> found;
  std::istringstream lines(out);
  std::string line;
  while (std::getline(lines, line))
    if (line.rfind("dialog ", 0) == 0) {
      const auto colon = line.find(" :");
      found.emplace_back(line.substr(7, colon - 7), line.substr(colon + 2));
    }
  return found;
}

}  // namespace

TEST(FrameviewOverlay, TheOpenDialogListsFiltersEntersAndOpens) {
  Xvfb x;
  if (!x.ok()) GTEST_SKIP() << "no display server: " << x.why();
  // A directory with a folder of files; the viewer starts there without a file.
  const fs::path root = fs::absolute(unique_name("dialog"));
  fs::remove_all(root);
  fs::create_directories(root / "pics" / "deeper");
  fs::copy_file(kFrameviewImage, root / "pics" / "astronaut.png");
  write_text_file((root / "pics" / "notes.txt").string(), "not openable\n");
  write_text_file((root / "pics" / "c.json").string(),
                  "{\"version\": 1, \"constraints\": [{\"point\": [100, 100], \"radius\": 30, "
                  "\"scale\": [1.2, 1.2]}]}\n");
  const std::string saved = (root / "saved.json").string(), shot = (root / "dialog.png").string();
  const std::string script = write_text_file((root / "script.txt").string(),
                                             "pick pics\n"
                                             "screenshot " + shot + "\n"
                                             "dialog-filter json\n"
                                             "dialog-filter all\n"
                                             "dialog-filter openable\n"
                                             "pick astronaut.png\n"
                                             "wait\n"
                                             "key ctrl+o\n"
                                             "pick c.json\n"
                                             "wait\n"
                                             "save " + saved + "\n"
                                             "quit\n");
  const ViewerRun r = frameview(x, "--print-view --script " + script, root.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto l = listings(r.out);
  ASSERT_EQ(l.size(), 6u) << r.out;
  const std::string pics = (root / "pics").string();
  // Shown on start, in the current directory (the script is not an image or .json).
  EXPECT_EQ(l[0].first, root.string());
  EXPECT_EQ(l[0].second, " ../ pics/") << r.out;
  // Entered; images and .json only, directories first.
  EXPECT_EQ(l[1].first, pics);
  EXPECT_EQ(l[1].second, " ../ deeper/ astronaut.png c.json");
  EXPECT_EQ(l[2].second, " ../ deeper/ c.json");
  EXPECT_EQ(l[3].second, " ../ deeper/ astronaut.png c.json notes.txt");
  EXPECT_EQ(l[4].second, " ../ deeper/ astronaut.png c.json");
  // Ctrl+O opens it again in the image's directory.
  EXPECT_EQ(l[5].first, pics);
  EXPECT_NE(r.err.find("opened '" + pics + "/astronaut.png'"), std::string::npos) << r.err;
  // The constraints picked from it are the session's: saved back as they were.
  const ff::ConstraintSet set = ff::read_constraints(saved, 512, 512);
  ASSERT_EQ(set.items.size(), 1u) << read_text_file(saved);
  EXPECT_EQ(set.items[0].where.points[0], ff::Vec2(100, 100));
  EXPECT_EQ(set.items[0].scale, ff::Vec2(1.2, 1.2));
  // The screenshot shows the dialog: the window's title bar colour in its middle.
  const ff::Image s = ff::read_image(shot);
  EXPECT_TRUE(colour_near(s, 640, 152, {41, 74, 122})) << "no dialog title bar in the middle";

  // A name the dialog does not list is an error, not a crash.
  const std::string bad = write_text_file((root / "bad.txt").string(), "pick pics\npick notes.txt\nquit\n");
  const ViewerRun b = frameview(x, "--script " + bad, root.string());
  EXPECT_EQ(b.code, 2) << b.err;
  EXPECT_NE(b.err.find("pick: the Open dialog lists no 'notes.txt' in '" + pics + "'"), std::string::npos)
      << b.err;
}

// Issue 9: a real double click (xdotool, two clicks of the left button on the row) in the
// Open dialog opens the file: the viewer starts without one, lists its directory, and
// after the double click on the image's row shows the image.
TEST(FrameviewOverlay, ARealDoubleClickInTheOpenDialogOpensTheImage) {
  Xvfb x;
  if (!x.ok()) GTEST_SKIP() << "no display server: " << x.why();
  if (!on_path("xdotool")) GTEST_SKIP() << "xdotool is not installed (scripts/setup.sh installs it)";
  const fs::path root = fs::absolute(unique_name("double_click"));
  fs::remove_all(root);
  fs::create_directories(root / "sub");
  fs::copy_file(kFrameviewImage, root / "astronaut.png");
  MouseSession m(x, "", root.string());
  const std::string& out = m.out_file();
  ASSERT_TRUE(m.wait_for(out, "dialog-row astronaut.png", 1)) << m.out() << m.err();
  EXPECT_EQ(m.view().s, 0.0) << "an image was shown before the double click";
  // The row's centre, as the dialog drew it (window pixels).
  float rx = -1.0f, ry = -1.0f;
  std::istringstream lines(m.out());
  for (std::string line; std::getline(lines, line);) {
    std::istringstream words(line);
    std::string tag, name;
    float px = 0.0f, py = 0.0f;
    if (words >> tag >> name >> px >> py && tag == "dialog-row" && name == "astronaut.png")
      rx = px, ry = py;
  }
  ASSERT_GT(rx, 0.0f) << m.out();
  const std::string at = std::to_string(std::lround(rx)) + " " + std::to_string(std::lround(ry));
  // One click only selects the row (ImGui needs the two clicks in separate frames within
  // 0.3 s; a machine too loaded for that gets a few more tries, each a real double click).
  const std::string opened = "astronaut.png': 512 x 512";
  bool open = false;
  for (int attempt = 0; attempt < 5 && !open; ++attempt) {
    EXPECT_EQ(m.xdo("mousemove --window " + m.window() + " " + at +
                    " sleep 0.5 click --repeat 2 --delay 120 1"),
              0);
    for (int i = 0; i < 40 && !open; ++i) {
      open = m.err().find(opened) != std::string::npos;
      if (!open) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }
  ASSERT_TRUE(open) << m.err();
  // Shown: the image is fitted to the window (a view line) and the dialog is gone.
  ASSERT_TRUE(m.wait_for(out, "view ", 1)) << m.out();
  EXPECT_EQ(m.quit(), 0) << m.err();
  EXPECT_GT(last_view(m.out()).s, 0.0) << m.out();
}
