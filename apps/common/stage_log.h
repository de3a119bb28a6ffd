#pragma once
/// \file stage_log.h
/// Stage reports of the library (the `progress` callbacks of the options) printed by a
/// command line: with -v a line as each stage starts; on a terminal a progress bar for a
/// stage that runs longer than a second, erased when it ends.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>

namespace framefield::app {

struct StageLog {
  std::string app = "framefield";  ///< prefix of the -v lines
  bool verbose = false, bar = false;
  std::string stage;
  double start = 0.0;
  int drawn = -1;  // percentage on screen, -1: none

  static double now() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }

  static void callback(const char* stage, double fraction, void* user) {
    static_cast<StageLog*>(user)->update(stage, fraction);
  }

  void update(const char* name, double fraction) {
    if (stage != name) {
      clear();
      stage = name;
      start = now();
      if (verbose) std::fprintf(stderr, "%s: %s\n", app.c_str(), name);
    }
    if (fraction >= 1.0) {
      clear();
      return;
    }
    const int percent = static_cast<int>(100.0 * std::max(0.0, fraction));
    if (!bar || percent == drawn || now() - start < 1.0) return;
    const int filled = percent * 30 / 100;
    std::fprintf(stderr, "\r  %-11s [%s%s] %3d%%", name, std::string(filled, '#').c_str(),
                 std::string(30 - filled, ' ').c_str(), percent);
    std::fflush(stderr);
    drawn = percent;
  }

  void clear() {
    if (drawn >= 0) std::fprintf(stderr, "\r\033[K");
    drawn = -1;
  }
};

}  // namespace framefield::app
