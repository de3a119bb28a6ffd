#pragma once
// Running the frameview window from a test: a private Xvfb server with Mesa's software
// OpenGL, a scripted run, an interactive run driven by real X events (xdotool), the
// view the viewer prints (--print-view) and looking for colours in its screenshots.
// Where no X server can be started the callers skip with a message.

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
#include <sstream>
#include <string>
#include <thread>
#include <utility>

#include "app_runner.h"
#include "framefield/core/image.h"

namespace framefield::test {

inline const std::string kFrameviewImage = std::string(FRAMEFIELD_SOURCE_DIR) + "/images/astronaut.png";

inline bool on_path(const std::string& program) {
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
  Xvfb(const Xvfb&) = delete;
  Xvfb& operator=(const Xvfb&) = delete;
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

/// Runs frameview with `args` on the server (a hang ends after 300 s), in directory
/// `cwd` if given.
inline ViewerRun frameview(const Xvfb& x, const std::string& args, const std::string& cwd = "") {
  const std::string here = std::filesystem::current_path().string() + "/";
  const std::string out = here + unique_name("stdout.txt"), err = here + unique_name("stderr.txt");
  const std::string cmd = (cwd.empty() ? "" : "cd '" + cwd + "' && ") + x.env() + "timeout 300 " +
                          FRAMEFIELD_BIN_DIR + "/frameview " + args + " > " + out + " 2> " + err;
  const int status = std::system(cmd.c_str());
  ViewerRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text_file(out);
  r.err = read_text_file(err);
  return r;
}

/// The last "view S X Y" line printed: window = o + s * p.
struct View {
  double s = 0, x = 0, y = 0;
  std::pair<double, double> at(double px, double py) const { return {x + s * px, y + s * py}; }
};

inline View last_view(const std::string& out) {
  View v;
  std::istringstream lines(out);
  std::string word;
  while (lines >> word)
    if (word == "view") lines >> v.s >> v.x >> v.y;
  return v;
}

inline std::array<int, 3> pixel(const Image& img, double x, double y) {
  const std::int64_t ix = static_cast<std::int64_t>(std::floor(x)),
                     iy = static_cast<std::int64_t>(std::floor(y));
  const std::uint8_t* p = img.pixels<std::uint8_t>() + (iy * img.width + ix) * img.channels;
  return {p[0], p[1], p[2]};
}

/// True if some pixel within 2 px of (x, y) has the colour (within 40 per channel).
inline bool colour_near(const Image& img, double x, double y, std::array<int, 3> want) {
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx) {
      const auto p = pixel(img, x + dx, y + dy);
      if (std::abs(p[0] - want[0]) < 40 && std::abs(p[1] - want[1]) < 40 &&
          std::abs(p[2] - want[2]) < 40)
        return true;
    }
  return false;
}

inline const std::array<int, 3> kYellow{255, 230, 0}, kRed{235, 50, 50}, kGreen{50, 205, 50},
    kOrange{255, 140, 0};

/// frameview running on its own (with --print-view), driven by real X events.
class MouseSession {
 public:
  /// Starts `frameview args --print-view` (in directory `cwd` if given) and waits for its
  /// first view line, or without an image for its first Open dialog listing.
  MouseSession(const Xvfb& x, const std::string& args, const std::string& cwd = "")
      : x_(x),
        out_(std::filesystem::absolute(unique_name("mouse_stdout.txt")).string()),
        err_(std::filesystem::absolute(unique_name("mouse_stderr.txt")).string()) {
    pid_ = fork();
    if (pid_ == 0) {
      const std::string cmd = (cwd.empty() ? "" : "cd '" + cwd + "' && ") + x.env() +
                              "exec timeout 300 " + FRAMEFIELD_BIN_DIR + "/frameview " + args +
                              " --print-view > " + out_ + " 2> " + err_;
      execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    for (int i = 0; i < 600 && view_.s <= 0.0; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      const std::string out = read_text_file(out_);
      view_ = last_view(out);
      if (args.empty() && out.find("dialog-row") != std::string::npos) break;
    }
    window_ = "$(" + x.env() + "xdotool search --sync --name '^frameview$' | head -1)";
  }
  ~MouseSession() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      waitpid(pid_, nullptr, 0);
    }
  }
  MouseSession(const MouseSession&) = delete;
  MouseSession& operator=(const MouseSession&) = delete;

  const View& view() const { return view_; }
  std::string out() const { return read_text_file(out_); }
  std::string err() const { return read_text_file(err_); }
  const std::string& out_file() const { return out_; }
  const std::string& err_file() const { return err_; }
  /// The viewer's X window id (a shell expansion for xdotool's --window).
  const std::string& window() const { return window_; }

  /// Runs `xdotool args`; returns its exit code.
  int xdo(const std::string& args) const {
    return std::system((x_.env() + "xdotool " + args + " > /dev/null 2>&1").c_str());
  }
  /// The window position of image pixel (px, py), as "X Y" rounded to window pixels.
  std::string at(double px, double py) const {
    const auto p = view_.at(px, py);
    return std::to_string(static_cast<int>(std::lround(p.first))) + " " +
           std::to_string(static_cast<int>(std::lround(p.second)));
  }
  /// The image point a click aimed at (px, py) really lands on.
  std::pair<double, double> landing(double px, double py) const {
    const auto p = view_.at(px, py);
    return {(std::lround(p.first) - view_.x) / view_.s, (std::lround(p.second) - view_.y) / view_.s};
  }
  /// Moves the pointer over the window to image pixel (px, py), then runs `then`.
  int move(double px, double py, const std::string& then = "") const {
    return xdo("mousemove --window " + window_ + " " + at(px, py) + " sleep 0.3 " + then);
  }
  /// Waits (up to 120 s: a loaded machine draws few frames a second) until `file`
  /// holds `word` at least `count` times.
  bool wait_for(const std::string& file, const std::string& word, int count) const {
    for (int i = 0; i < 1200; ++i) {
      const std::string t = read_text_file(file);
      int n = 0;
      for (auto at = t.find(word); at != std::string::npos; at = t.find(word, at + 1)) ++n;
      if (n >= count) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return false;
  }
  /// Holds `keys` until `word` appears `count` times in `file` (a press and release
  /// between two frames would not be seen), then releases them.
  bool key_until(const std::string& keys, const std::string& file, const std::string& word,
                 int count) const {
    xdo("keydown " + keys);
    const bool seen = wait_for(file, word, count);
    xdo("keyup " + keys);
    return seen;
  }
  /// Presses Ctrl+Q and returns the exit code (-1 if it did not exit normally).
  int quit() {
    xdo("keydown ctrl+q");
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    xdo("keyup ctrl+q");
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

 private:
  const Xvfb& x_;
  std::string out_, err_, window_;
  pid_t pid_ = -1;
  View view_;
};

}  // namespace framefield::test
