// Live-editing benchmark of frameview: a 1-megapixel photo (astronaut.png scaled to
// 1024 x 1024), a mesh of about 10k triangles, and a replayed drag.
//
// 1. The live object alone (LiveWarp): a point constraint is dragged by 150 px (a centre
//    drag: the faces' owners change, the field's interpolation is refactored, the
//    deformer kept), its arrow is dragged (values only) and its radius ring (the disk grows
//    from 140 to 200 px: faces are added), one event every 1/60 s;
//    printed are the updates per second (results of a new revision during the drag; the
//    refinements of a capped preview are counted apart) and the latency from an
//    event to the first result that includes it, against the baseline of a whole
//    solve_warp per event measured in the same run.
//    Then the field alone for the same centre drag on the same mesh: a FrameFieldInterpolator
//    built for each event's faces (the batch path) against one MovingFrameFieldInterpolator
//    (a numeric refactorisation per event), per-event median times and the largest
//    difference of the two fields.
// 2. The window (if xvfb-run is installed): frameview under Xvfb with Mesa's software
//    OpenGL replays the same drag from a script, one event a frame; printed are the
//    frames, the results shown per second and the latency from event to drawn frame.
//
// usage: bench_viewer [workdir (.)] [events (60)]

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "framefield/core/frame.h"
#include "framefield/field/frame_field_interpolation_moving.h"
#include "framefield/imageio/image_io.h"
#include "framefield/warp2d/live_warp.h"
#include "frameview_scene.h"

namespace ff = framefield;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// Bilinear 2x upscale of an 8-bit image.
ff::Image upscale2(const ff::Image& s) {
  ff::Image d(2 * s.width, 2 * s.height, s.channels, ff::PixelType::u8);
  const int c = s.channels;
  for (std::int64_t y = 0; y < d.height; ++y)
    for (std::int64_t x = 0; x < d.width; ++x) {
      const double sx = std::clamp((x + 0.5) / 2 - 0.5, 0.0, double(s.width - 1));
      const double sy = std::clamp((y + 0.5) / 2 - 0.5, 0.0, double(s.height - 1));
      const std::int64_t x0 = std::int64_t(sx), y0 = std::int64_t(sy);
      const std::int64_t x1 = std::min(x0 + 1, s.width - 1), y1 = std::min(y0 + 1, s.height - 1);
      const double fx = sx - x0, fy = sy - y0;
      for (int k = 0; k < c; ++k) {
        const auto at = [&](std::int64_t xx, std::int64_t yy) {
          return double(s.pixels<std::uint8_t>()[(yy * s.width + xx) * c + k]);
        };
        const double v = (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x1, y0)) +
                         fy * ((1 - fx) * at(x0, y1) + fx * at(x1, y1));
        d.pixels<std::uint8_t>()[(y * d.width + x) * c + k] = std::uint8_t(std::lround(v));
      }
    }
  return d;
}

ff::ConstraintSet point_set(double x, double y, double r, double sx, double sy) {
  return ff::test::point_scene(x, y, r, sx, sy, "bench");
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5))];
}

/// Replays `events` sets at 60 Hz; returns (updates per second, median and p90 latency).
struct DragFigures {
  double updates_per_second = 0, latency_median = 0, latency_p90 = 0, seconds = 0;
  double cpu_per_update = 0;  ///< process CPU seconds per update (all threads)
  int updates = 0;      ///< results of a new revision seen during the replay
  int refinements = 0;  ///< results that refined a capped preview (not counted as updates)
};

/// CPU seconds of this process (all threads): on a machine shared with other jobs the
/// wall-clock rate depends on the load, this does much less.
double cpu_seconds() { return double(std::clock()) / CLOCKS_PER_SEC; }

DragFigures replay(ff::LiveWarp& live, const std::vector<ff::ConstraintSet>& events) {
  std::vector<double> sent;
  std::vector<std::uint64_t> revisions;
  std::vector<double> latency;
  const auto t0 = Clock::now();
  const double c0 = cpu_seconds();
  size_t answered = 0;  // events whose latency is known
  std::shared_ptr<const ff::LiveResult> last = live.latest();
  int updates = 0, refinements = 0;
  const auto poll = [&] {
    auto r = live.latest();
    if (r && r != last) {
      (r->refined ? refinements : updates) += 1;
      last = r;
      const double now = since(t0);
      while (answered < revisions.size() && revisions[answered] <= r->revision)
        latency.push_back(now - sent[answered++]);
    }
  };
  for (size_t i = 0; i < events.size(); ++i) {
    const double due = i / 60.0;
    while (since(t0) < due) {
      poll();
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    sent.push_back(since(t0));
    revisions.push_back(live.submit(events[i], ff::LiveEdit::drag));
  }
  while (answered < revisions.size()) {
    poll();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  DragFigures f;
  f.seconds = since(t0);
  f.updates = updates;
  f.refinements = refinements;
  f.updates_per_second = f.updates / f.seconds;
  f.cpu_per_update = (cpu_seconds() - c0) / std::max(1, f.updates);
  f.latency_median = percentile(latency, 0.5);
  f.latency_p90 = percentile(latency, 0.9);
  return f;
}

/// CPU seconds of the finished child processes (user + system).
double children_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double load_average() {
  std::ifstream in("/proc/loadavg");
  double l = -1.0;
  in >> l;
  return l;
}

/// Largest difference of two fields: cross angles modulo pi/2, tensor entries.
double field_difference(const ff::FrameField& a, const ff::FrameField& b) {
  double d = (a.W - b.W).cwiseAbs().maxCoeff();
  for (int f = 0; f < a.size(); ++f)
    d = std::max(d, std::abs(ff::wrap_centered(a.theta(f) - b.theta(f), 0.5 * ff::kPi)));
  return d;
}

/// The field of each centre-drag event on one mesh: the batch interpolator built per event
/// against the moving one.
void field_per_event(const ff::TriMesh& mesh, const std::vector<ff::ConstraintSet>& events,
                     double w, double h, const ff::InterpolationOptions& options) {
  auto shared = std::make_shared<const ff::TriMesh>(mesh);
  std::vector<ff::FrameConstraints> sets;
  for (const ff::ConstraintSet& set : events)
    sets.push_back(ff::frame_constraints_from_stretch(mesh, ff::assign_constraints(mesh, set, w, h)));
  std::vector<double> batch, moving;  // wall seconds per event
  double batch_cpu = 0.0, moving_cpu = 0.0, difference = 0.0;
  auto t0 = Clock::now();
  ff::MovingFrameFieldInterpolator interpolator(shared, options);
  const double setup = since(t0);
  for (const ff::FrameConstraints& c : sets) {
    t0 = Clock::now();
    double c0 = cpu_seconds();
    const ff::FrameField a = ff::FrameFieldInterpolator(mesh, c.faces, options).interpolate(c.frames);
    batch_cpu += cpu_seconds() - c0;
    batch.push_back(since(t0));
    t0 = Clock::now();
    c0 = cpu_seconds();
    const ff::FrameField b = interpolator.interpolate(c);
    moving_cpu += cpu_seconds() - c0;
    moving.push_back(since(t0));
    difference = std::max(difference, field_difference(a, b));
  }
  const double n = double(sets.size());
  std::printf("  field per centre-drag event (%zu events, %d refactorisations, %s): FrameFieldInterpolator "
              "built per event %.1f ms wall (median), %.1f ms CPU (mean); MovingFrameFieldInterpolator "
              "%.1f ms wall, %.1f ms CPU (%.1fx less CPU; set-up once %.1f ms wall); fields differ by at "
              "most %.1e\n",
              sets.size(), interpolator.refactorisations(),
              interpolator.flat() ? "flat: one real system" : "three systems", 1000 * percentile(batch, 0.5),
              1000 * batch_cpu / n, 1000 * percentile(moving, 0.5), 1000 * moving_cpu / n,
              batch_cpu / std::max(1e-9, moving_cpu), 1000 * setup, difference);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : ".";
  const int events = argc > 2 ? std::max(2, std::atoi(argv[2])) : 60;
  try {
    const ff::Image photo = upscale2(ff::read_image(std::string(FRAMEFIELD_SOURCE_DIR) + "/images/astronaut.png"));
    const double w = double(photo.width), h = double(photo.height);
    std::printf("bench_viewer: %lld x %lld photo, load average %.1f on %u cores\n",
                static_cast<long long>(photo.width), static_cast<long long>(photo.height),
                load_average(), std::thread::hardware_concurrency());

    ff::LiveWarpOptions options;
    options.warp.triangulate.target_triangles = 10000;
    // Baseline: the whole pipeline afresh for one event (what a viewer without the live
    // object would run per event).
    auto t0 = Clock::now();
    const double c0 = cpu_seconds();
    const ff::WarpSolution fresh = ff::solve_warp(w, h, point_set(450, 300, 140, 1.5, 1.5), options.warp);
    const double baseline = since(t0), baseline_cpu = cpu_seconds() - c0;
    std::printf("  %d triangles; baseline solve_warp per event: %.3f s wall, %.3f s CPU\n",
                fresh.mesh.num_faces(), baseline, baseline_cpu);

    ff::LiveWarp live(w, h, options);
    live.submit(point_set(450, 300, 140, 1.5, 1.5), ff::LiveEdit::commit);
    live.wait_idle(600);
    std::vector<ff::ConstraintSet> centre, arrow, ring;
    for (int i = 1; i <= events; ++i) {
      const double t = double(i) / events;
      centre.push_back(point_set(450 + 150 * t, 300 + 90 * t, 140, 1.5, 1.5));
      arrow.push_back(point_set(600, 390, 140, 1.5 + 0.5 * t, 1.5 - 0.4 * t));
      ring.push_back(point_set(600, 390, 140 + 60 * t, 2.0, 1.1));
    }
    const DragFigures a = replay(live, centre);
    live.submit(centre.back(), ff::LiveEdit::commit);
    live.wait_idle(600);
    const DragFigures b = replay(live, arrow);
    live.submit(arrow.back(), ff::LiveEdit::commit);
    live.wait_idle(600);
    const DragFigures c = replay(live, ring);
    for (const auto& [name, f] : {std::pair{"centre drag (faces move)", a}, std::pair{"arrow drag (values only)", b},
                                  std::pair{"ring drag (faces grow)", c}})
      std::printf("  LiveWarp %-26s %3d updates (+%d refinements) in %.2f s: %.1f updates/s (%.1fx the "
                  "baseline), latency median %.0f ms, p90 %.0f ms; %.0f ms CPU per update (%.1fx less "
                  "than the baseline: %.1f updates per CPU second)\n",
                  name, f.updates, f.refinements, f.seconds, f.updates_per_second,
                  f.updates_per_second * baseline,
                  1000 * f.latency_median, 1000 * f.latency_p90, 1000 * f.cpu_per_update,
                  baseline_cpu / f.cpu_per_update, 1.0 / f.cpu_per_update);

    field_per_event(fresh.mesh, centre, w, h, options.warp.interpolation);

    // The window, if a virtual display can be had.
    if (std::system("command -v xvfb-run > /dev/null 2>&1") != 0) {
      std::printf("  window: skipped (xvfb-run is not installed)\n");
      return 0;
    }
    const std::string image = dir + "/bench_viewer_photo.png", script = dir + "/bench_viewer_script.txt",
                      stats = dir + "/bench_viewer_stats.json";
    ff::write_image(image, photo);
    std::ofstream(script) << "add-point 450 300 140\nwait\ndrag 450 300 600 390 " << events
                          << "\nwait\nquit\n";
    const std::string cmd = "LIBGL_ALWAYS_SOFTWARE=1 xvfb-run -a -s '-screen 0 1600x1000x24' " +
                            std::string(FRAMEFIELD_BIN_DIR) + "/frameview " + image +
                            " --triangles 10000 --script " + script + " --stats " + stats +
                            " > /dev/null 2>&1";
    t0 = Clock::now();
    const double child_cpu0 = children_cpu_seconds();
    const int rc = std::system(cmd.c_str());
    const double total = since(t0), window_cpu = children_cpu_seconds() - child_cpu0;
    std::ifstream in(stats);
    if (rc != 0 || !in) {
      std::printf("  window: frameview failed (exit %d)\n", rc);
      return 1;
    }
    const nlohmann::json j = nlohmann::json::parse(in);
    const std::vector<double> lat = j["latency_seconds"].get<std::vector<double>>();
    const double span = j["last_shown"].get<double>() - j["first_edit"].get<double>();
    // Results shown from the first drag event on (the first one solved the added point).
    const int shown = std::max(0, j["results_shown"].get<int>() - 2);
    const int frames = j["frames"].get<int>();
    std::printf("  window (llvmpipe): %d frames in %.1f s, %.1f s CPU (frameview, Xvfb: %.0f ms per "
                "frame); drag (one event a frame): %d results shown in %.2f s: %.1f updates/s, "
                "event-to-frame latency median %.0f ms, p90 %.0f ms\n",
                frames, total, window_cpu, 1000 * window_cpu / std::max(1, frames), shown, span,
                span > 0 ? shown / span : 0.0, 1000 * percentile(lat, 0.5), 1000 * percentile(lat, 0.9));
    std::printf("  load average at the end %.1f\n", load_average());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_viewer: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
