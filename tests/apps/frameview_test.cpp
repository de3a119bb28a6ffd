// End-to-end tests of the frameview window under a private Xvfb server with Mesa's
// software OpenGL: scripted events, real mouse events (xdotool), the saved constraints
// (an exact round trip), the export (identical to framewarp on the saved file), the
// screenshots (the handles where they must be) and bad input. Where no X server can be
// started the tests skip with a message.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <set>
#include <string>
#include <thread>

#include "app_runner.h"
#include "framefield/imageio/image_io.h"
#include "framefield/warp2d/constraints.h"

namespace fs = std::filesystem;
namespace ff = framefield;
using framefield::test::read_text_file;
using framefield::test::unique_name;
using framefield::test::write_text_file;

namespace {

const std::string kBin = FRAMEFIELD_BIN_DIR;
const std::string kImage = std::string(FRAMEFIELD_SOURCE_DIR) + "/images/astronaut.png";

bool on_path(const std::string& program) {
  return std::system(("command -v " + program + " > /dev/null 2>&1").c_str()) == 0;
}

/// A private X server: Xvfb picks a free display number and tells it through a pipe.
class Xvfb {
 public:
  Xvfb() {
    if (!on_path("Xvfb")) {
      why_ = "Xvfb is not installed (scripts/setup.sh installs it)";
      return;
    }
    int fds[2];
    if (pipe(fds) != 0) {
      why_ = "no pipe";
      return;
    }
    pid_ = fork();
    if (pid_ == 0) {
      close(fds[0]);
      const std::string fd = std::to_string(fds[1]);
      const int null = open("/dev/null", O_WRONLY);
      dup2(null, 1);
      dup2(null, 2);
      execlp("Xvfb", "Xvfb", "-displayfd", fd.c_str(), "-screen", "0", "1600x1000x24",
             "-nolisten", "tcp", static_cast<char*>(nullptr));
      _exit(127);
    }
    close(fds[1]);
    std::string number;
    char c = 0;
    while (read(fds[0], &c, 1) == 1 && c != '\n') number += c;
    close(fds[0]);
    if (number.empty()) {
      why_ = "Xvfb did not start";
      stop();
      return;
    }
    display_ = ":" + number;
  }
  ~Xvfb() { stop(); }
  bool ok() const { return !display_.empty(); }
  const std::string& why() const { return why_; }
  /// The environment to run a client on this server with software OpenGL.
  /// Leak checking stays off for the viewer in sanitized builds: the X and Mesa
  /// libraries it loads keep allocations to the end (the library's own code is checked
  /// by every other test).
  std::string env() const {
    return "DISPLAY=" + display_ + " LIBGL_ALWAYS_SOFTWARE=1 ASAN_OPTIONS=\"${ASAN_OPTIONS:-}:detect_leaks=0\" ";
  }

 private:
  void stop() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      waitpid(pid_, nullptr, 0);
      pid_ = -1;
    }
  }
  pid_t pid_ = -1;
  std::string display_, why_;
};

struct ViewerRun {
  int code = -1;
  std::string out, err;
};

/// Runs frameview with `args` on the server (a hang ends after 300 s).
ViewerRun frameview(const Xvfb& x, const std::string& args) {
  const std::string out = unique_name("stdout.txt"), err = unique_name("stderr.txt");
  const std::string cmd = x.env() + "timeout 300 " + kBin + "/frameview " + args + " > " + out +
                          " 2> " + err;
  const int status = std::system(cmd.c_str());
  ViewerRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text_file(out);
  r.err = read_text_file(err);
  return r;
}

/// The last "view S X Y" line printed before `until` (or at all): window = o + s * p.
struct View {
  double s = 0, x = 0, y = 0;
  std::pair<double, double> at(double px, double py) const { return {x + s * px, y + s * py}; }
};

View last_view(const std::string& out) {
  View v;
  std::istringstream lines(out);
  std::string word;
  while (lines >> word)
    if (word == "view") lines >> v.s >> v.x >> v.y;
  return v;
}

std::array<int, 3> pixel(const ff::Image& img, double x, double y) {
  const std::int64_t ix = static_cast<std::int64_t>(std::floor(x)),
                     iy = static_cast<std::int64_t>(std::floor(y));
  const std::uint8_t* p = img.pixels<std::uint8_t>() + (iy * img.width + ix) * img.channels;
  return {p[0], p[1], p[2]};
}

/// True if some pixel within 2 px of (x, y) has the colour (within 40 per channel).
bool colour_near(const ff::Image& img, double x, double y, std::array<int, 3> want) {
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx) {
      const auto p = pixel(img, x + dx, y + dy);
      if (std::abs(p[0] - want[0]) < 40 && std::abs(p[1] - want[1]) < 40 &&
          std::abs(p[2] - want[2]) < 40)
        return true;
    }
  return false;
}

const std::array<int, 3> kYellow{255, 230, 0}, kRed{235, 50, 50}, kGreen{50, 205, 50};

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
  const std::string json = unique_name("mouse.json"), out = unique_name("mouse_stdout.txt"),
                    err = unique_name("mouse_stderr.txt");
  fs::remove(json);
  // The viewer runs on its own; xdotool clicks, drags, saves (Ctrl+S) and quits (Ctrl+Q).
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string cmd = x.env() + "exec timeout 300 " + kBin + "/frameview " + kImage +
                            " -c " + json + " --print-view > " + out + " 2> " + err;
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  View v;
  for (int i = 0; i < 600 && v.s <= 0.0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    v = last_view(read_text_file(out));
  }
  ASSERT_GT(v.s, 0.0) << read_text_file(err);
  const auto xdo = [&](const std::string& args) {
    return std::system((x.env() + "xdotool " + args + " > /dev/null 2>&1").c_str());
  };
  const std::string window = "$(" + x.env() + "xdotool search --sync --name '^frameview$' | head -1)";
  const auto at = [&](double px, double py) {
    const auto p = v.at(px, py);
    return std::to_string(static_cast<int>(std::lround(p.first))) + " " +
           std::to_string(static_cast<int>(std::lround(p.second)));
  };
  // Each step waits until the viewer has seen the previous one (a loaded machine draws
  // few frames a second).
  const auto wait_for = [&](const std::string& file, const std::string& word, int count) {
    for (int i = 0; i < 1200; ++i) {
      const std::string t = read_text_file(file);
      int n = 0;
      for (auto at = t.find(word); at != std::string::npos; at = t.find(word, at + 1)) ++n;
      if (n >= count) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return false;
  };
  // Where the click lands exactly (window pixels back to image pixels).
  const auto p0 = v.at(150, 150);
  const double cx = (std::lround(p0.first) - v.x) / v.s, cy = (std::lround(p0.second) - v.y) / v.s;
  EXPECT_EQ(xdo("mousemove --window " + window + " " + at(150, 150) + " sleep 0.3 click 1"), 0);
  ASSERT_TRUE(wait_for(out, "add", 1)) << read_text_file(out);
  EXPECT_EQ(xdo("mousemove --window " + window + " " + at(cx, cy) + " sleep 0.3 mousedown 1"), 0);
  ASSERT_TRUE(wait_for(out, "grab", 1)) << read_text_file(out);
  for (int k = 1; k <= 8; ++k)
    EXPECT_EQ(xdo("mousemove --window " + window + " " + at(cx + 8 * k, cy + 5 * k) + " sleep 0.2"), 0);
  EXPECT_EQ(xdo("mouseup 1"), 0);
  ASSERT_TRUE(wait_for(out, "release", 1)) << read_text_file(out);
  // Keys are held until the viewer has acted (a press and release between two frames
  // would not be seen).
  EXPECT_EQ(xdo("keydown ctrl+s"), 0);
  ASSERT_TRUE(wait_for(err, "saved", 1)) << read_text_file(err);
  xdo("keyup ctrl+s");
  EXPECT_EQ(xdo("keydown ctrl+q"), 0);
  int status = 0;
  waitpid(pid, &status, 0);
  xdo("keyup ctrl+q");
  ASSERT_TRUE(WIFEXITED(status)) << read_text_file(err);
  EXPECT_EQ(WEXITSTATUS(status), 0) << read_text_file(err);

  const std::string text = read_text_file(json);
  ASSERT_FALSE(text.empty()) << "nothing saved: " << read_text_file(err);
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
