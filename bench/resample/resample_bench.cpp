// Resampling benchmark.
//
//   resample_bench [size] [runs] [threads]
//     A size x size RGB u8 image (default 4096) warped through a deformed grid mesh with a bulge:
//     framefield's warp_image (rasterise + sample, no map) against cv::remap INTER_LINEAR on the
//     same float map, best of `runs` (default 5) in one process, and the ratio. threads 0 = all
//     cores for both. FRAMEFIELD_BENCH_CPU_TIME=1 reports process CPU time instead of wall time.
//     Then the same for an RGBA u8 image (premultiplied alpha) against cv::remap on 4 channels.
//     Both also time the coverage alpha of the outline against the binary outline (alpha 0 or
//     1), measured alternately in the same run.
//   resample_bench --end-to-end in.png out.png
//     read_image -> warp_image -> write_image with the same kind of mesh; the time of each
//     stage and the peak resident memory against the decoded input.

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <functional>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "framefield/imageio/image_io.h"
#include "framefield/warp2d/resample.h"

namespace ff = framefield;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Wall time, or with FRAMEFIELD_BENCH_CPU_TIME set the process CPU time (less sensitive to other
/// processes on a shared machine; use it with one thread).
bool g_cpu_time = false;

double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

double best_ms(int runs, const std::function<void()>& fn) {
  double best = std::numeric_limits<double>::infinity();
  for (int r = 0; r < runs; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = cpu_seconds();
    fn();
    best = std::min(best, 1e3 * (g_cpu_time ? cpu_seconds() - c0 : seconds_since(t0)));
  }
  return best;
}

/// Best times of two variants measured alternately (a, b, a, b, ...), so that a change of load
/// on a shared machine hits both alike.
void best_ms_alternating(int runs, const std::function<void()>& fa, const std::function<void()>& fb,
                         double& a, double& b) {
  a = b = std::numeric_limits<double>::infinity();
  for (int r = 0; r < runs; ++r) {
    a = std::min(a, best_ms(1, fa));
    b = std::min(b, best_ms(1, fb));
  }
}

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

/// A 64 x 64 cell grid over the image, deformed by a smooth bulge (magnified centre, squeezed
/// ring) plus a gentle swirl; the border moves a little too.
struct Mesh {
  ff::MatXd source, deformed;
  ff::MatXi F;
};
Mesh bulge_mesh(std::int64_t w, std::int64_t h) {
  const int n = 64;
  Mesh m;
  m.source.resize((n + 1) * (n + 1), 2);
  m.deformed.resize(m.source.rows(), 2);
  const double cx = 0.45 * w, cy = 0.55 * h, sigma = 0.18 * std::min(w, h);
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      const double x = double(w) * i / n, y = double(h) * j / n;
      const double dx = x - cx, dy = y - cy, r2 = dx * dx + dy * dy;
      const double k = 1.0 + 0.6 * std::exp(-r2 / (2 * sigma * sigma));
      const double a = 0.25 * std::exp(-r2 / (8 * sigma * sigma));
      const double ca = std::cos(a), sa = std::sin(a);
      const int v = j * (n + 1) + i;
      m.source.row(v) << x, y;
      m.deformed.row(v) << cx + k * (ca * dx - sa * dy), cy + k * (sa * dx + ca * dy);
    }
  }
  m.F.resize(2 * n * n, 3);
  int f = 0;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      m.F.row(f++) << a, b, d;
      m.F.row(f++) << a, d, c;
    }
  }
  return m;
}

ff::Image test_image(std::int64_t w, std::int64_t h) {
  ff::Image im(w, h, 3, ff::PixelType::u8);
  std::uint8_t* p = im.pixels<std::uint8_t>();
  for (std::int64_t y = 0; y < h; ++y) {
    for (std::int64_t x = 0; x < w; ++x, p += 3) {
      p[0] = std::uint8_t((x * 255) / w);
      p[1] = std::uint8_t((y * 255) / h);
      p[2] = std::uint8_t(((x / 64 + y / 64) % 2) * 200 + ((x * 7 + y * 13) & 31));
    }
  }
  return im;
}

/// test_image with an alpha channel: opaque, graded and fully transparent regions.
ff::Image test_image_rgba(std::int64_t w, std::int64_t h) {
  const ff::Image rgb = test_image(w, h);
  ff::Image im(w, h, 4, ff::PixelType::u8);
  const std::uint8_t* s = rgb.pixels<std::uint8_t>();
  std::uint8_t* p = im.pixels<std::uint8_t>();
  for (std::int64_t y = 0; y < h; ++y) {
    for (std::int64_t x = 0; x < w; ++x, s += 3, p += 4) {
      p[0] = s[0];
      p[1] = s[1];
      p[2] = s[2];
      const std::int64_t band = (x + y) * 4 / (w + h);  // opaque, graded, transparent, graded
      p[3] = band == 0 ? 255 : band == 2 ? 0 : std::uint8_t(((x * 3 + y * 5) / 7) & 255);
    }
  }
  return im;
}

int compare(std::int64_t size, int runs, int threads) {
  if (threads > 0) cv::setNumThreads(threads);
  const ff::Image src = test_image(size, size);
  const Mesh mesh = bulge_mesh(size, size);
  const ff::Canvas canvas = ff::bounding_canvas(mesh.deformed);
  std::printf("source %lld x %lld RGB u8, %lld faces, canvas %lld x %lld, %u hardware threads\n",
              (long long)size, (long long)size, (long long)mesh.F.rows(), (long long)canvas.width,
              (long long)canvas.height, std::thread::hardware_concurrency());

  ff::ResampleOptions aa;  // the default: bilinear, antialiased, coverage alpha on the outline
  aa.threads = threads;
  ff::ResampleOptions plain = aa;
  plain.antialias = false;
  ff::ResampleOptions binary = aa;  // the outline stair-stepped (alpha 0 or 1)
  binary.coverage_alpha = false;
  // Every run of ours returns a new image (the previous one freed first), so its first-touch
  // page faults are timed; OpenCV is timed both into its previous dst ("reused") and into a new
  // one ("fresh").
  ff::Image out;
  const auto warp = [&](const ff::Image& in, const ff::ResampleOptions& o) {
    return [&, o] {
      out = ff::Image();
      out = ff::warp_image(in, mesh.source, mesh.deformed, mesh.F, canvas, o);
    };
  };
  const double t_warp = best_ms(runs, warp(src, aa));
  ff::write_image("resample_bench_warp.png", out);
  const double t_plain = best_ms(runs, warp(src, plain));
  // The cost of the outline's coverage alpha: the default against the binary outline.
  double t_cov = 0.0, t_binary = 0.0;
  best_ms_alternating(runs, warp(src, aa), warp(src, binary), t_cov, t_binary);
  std::size_t outline_px = 0;
  {
    const ff::Image a = ff::warp_image(src, mesh.source, mesh.deformed, mesh.F, canvas, aa);
    const ff::Image b = ff::warp_image(src, mesh.source, mesh.deformed, mesh.F, canvas, binary);
    for (std::size_t p = 0; p < a.pixel_count(); ++p) {
      outline_px += a.data[4 * p + 3] != b.data[4 * p + 3];
    }
  }
  ff::WarpMap map;
  const double t_raster = best_ms(runs, [&] {
    map = ff::WarpMap();
    map = ff::rasterize_warp_map(mesh.source, mesh.deformed, mesh.F, canvas, size, size, threads);
  });
  const auto apply = [&](const ff::ResampleOptions& o) {
    return [&, o] {
      out = ff::Image();
      out = ff::apply_warp_map(src, map, o);
    };
  };
  const double t_apply = best_ms(runs, apply(plain));
  const double t_apply_aa = best_ms(runs, apply(aa));

  // OpenCV on the same map; NaN (outside) becomes a far-away position -> constant border.
  std::vector<float> cv_xy(map.xy);
  std::size_t outside = 0;
  for (float& v : cv_xy) {
    if (std::isnan(v)) {
      v = -1e4f;
      ++outside;
    } else {
      v -= 0.5f;  // OpenCV's pixel centres are at integers
    }
  }
  const cv::Mat cv_src(static_cast<int>(size), static_cast<int>(size), CV_8UC3,
                       const_cast<std::uint8_t*>(src.pixels<std::uint8_t>()));
  const cv::Mat cv_map(static_cast<int>(map.height), static_cast<int>(map.width), CV_32FC2,
                       cv_xy.data());
  cv::Mat cv_dst;
  const double t_cv = best_ms(runs, [&] {
    cv::remap(cv_src, cv_dst, cv_map, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  });
  const double t_cv_fresh = best_ms(runs, [&] {
    cv_dst.release();
    cv::remap(cv_src, cv_dst, cv_map, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  });

  // Agreement with OpenCV where both are inside and the warp magnifies (no filtering there).
  double diff = 0.0;
  std::size_t n = 0;
  const ff::Image plain_out =
      ff::warp_image(src, mesh.source, mesh.deformed, mesh.F, canvas, plain);
  for (std::int64_t y = 0; y < canvas.height; ++y) {
    for (std::int64_t x = 0; x < canvas.width; ++x) {
      const std::size_t p = std::size_t(y * canvas.width + x);
      if (std::isnan(map.xy[2 * p]) || map.xy[2 * p] < 2 || map.xy[2 * p + 1] < 2 ||
          map.xy[2 * p] > size - 2 || map.xy[2 * p + 1] > size - 2) {
        continue;
      }
      const std::uint8_t* a = plain_out.pixels<std::uint8_t>() + 4 * p;
      const std::uint8_t* b = cv_dst.ptr<std::uint8_t>(int(y)) + 3 * x;
      for (int c = 0; c < 3; ++c) diff += std::abs(int(a[c]) - int(b[c]));
      n += 3;
    }
  }
  // How much of the output is shrunk (footprint taps > 1 from the map's central differences).
  std::size_t covered = 0, shrunk = 0, taps = 0;
  for (std::int64_t y = 1; y + 1 < canvas.height; ++y) {
    for (std::int64_t x = 1; x + 1 < canvas.width; ++x) {
      const float* m = map.xy.data() + 2 * (y * canvas.width + x);
      const float* l = m - 2;
      const float* r = m + 2;
      const float* u = m - 2 * canvas.width;
      const float* d = m + 2 * canvas.width;
      if (std::isnan(l[0]) || std::isnan(r[0]) || std::isnan(u[0]) || std::isnan(d[0])) continue;
      const double ea = 0.5 * std::hypot(r[0] - l[0], r[1] - l[1]);
      const double eb = 0.5 * std::hypot(d[0] - u[0], d[1] - u[1]);
      const int na = ea > 1.001 ? int(std::ceil(ea - 1e-3)) : 1;
      const int nb = eb > 1.001 ? int(std::ceil(eb - 1e-3)) : 1;
      ++covered;
      shrunk += na * nb > 1;
      taps += std::size_t(na * nb);
    }
  }
  std::printf("shrunk (filtered) pixels %.1f%%, mean taps per pixel %.2f\n",
              100.0 * double(shrunk) / double(covered), double(taps) / double(covered));
  const double mpix = double(canvas.width) * double(canvas.height) / 1e6;
  auto row = [&](const char* name, double ms, double ref) {
    std::printf("  %-34s %8.1f  %8.1f  %5.2f\n", name, ms, mpix / ms * 1e3, ms / ref);
  };
  std::printf("%s, threads %d (0 = all)\n", g_cpu_time ? "process CPU time" : "wall time", threads);
  std::printf("best of %d runs                       ms    Mpix/s  ratio to cv::remap\n", runs);
  row("cv::remap INTER_LINEAR (reused)", t_cv, t_cv);
  row("cv::remap INTER_LINEAR (fresh)", t_cv_fresh, t_cv_fresh);
  std::printf("ours against cv::remap (reused), then (fresh)\n");
  row("warp_image default AA", t_warp, t_cv);
  row("warp_image default AA", t_warp, t_cv_fresh);
  row("warp_image antialias off", t_plain, t_cv);
  row("warp_image antialias off", t_plain, t_cv_fresh);
  row("apply_warp_map AA off", t_apply, t_cv);
  row("apply_warp_map AA", t_apply_aa, t_cv);
  std::printf("  %-34s %8.1f  (fresh map, for --map-out only)\n", "rasterize_warp_map", t_raster);
  std::printf("coverage alpha on the outline (%zu pixels with fractional alpha, %.3f%%):\n",
              outline_px, 100.0 * double(outline_px) / (mpix * 1e6));
  std::printf("  %-34s %8.1f  %8.1f  ratio to binary outline %5.3f\n",
              "warp_image default (coverage)", t_cov, mpix / t_cov * 1e3, t_cov / t_binary);
  std::printf("  %-34s %8.1f  %8.1f\n", "warp_image binary outline", t_binary,
              mpix / t_binary * 1e3);
  std::printf("outside pixels %.1f%%; mean |ours - OpenCV| inside %.3f levels (8-bit)\n",
              100.0 * double(outside) / double(cv_xy.size()),
              diff / double(std::max<std::size_t>(n, 1)));

  // RGBA u8 (the premultiplied-alpha fast path) against cv::remap on 4 channels, same map.
  const ff::Image rgba = test_image_rgba(size, size);
  const cv::Mat cv_rgba(static_cast<int>(size), static_cast<int>(size), CV_8UC4,
                        const_cast<std::uint8_t*>(rgba.pixels<std::uint8_t>()));
  cv::Mat cv_dst4;
  const double t_cv4 = best_ms(runs, [&] {
    cv::remap(cv_rgba, cv_dst4, cv_map, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  });
  const double t_rgba = best_ms(runs, warp(rgba, aa));
  const double t_rgba_plain = best_ms(runs, warp(rgba, plain));
  double t_rgba_cov = 0.0, t_rgba_binary = 0.0;
  best_ms_alternating(runs, warp(rgba, aa), warp(rgba, binary), t_rgba_cov, t_rgba_binary);
  std::printf("RGBA u8 (premultiplied alpha), same map\n");
  row("cv::remap INTER_LINEAR 4ch (reused)", t_cv4, t_cv4);
  row("warp_image RGBA default AA", t_rgba, t_cv4);
  row("warp_image RGBA AA off", t_rgba_plain, t_cv4);
  std::printf("  %-34s %8.1f  %8.1f  ratio to binary outline %5.3f\n",
              "warp_image RGBA default (coverage)", t_rgba_cov, mpix / t_rgba_cov * 1e3,
              t_rgba_cov / t_rgba_binary);
  std::printf("  %-34s %8.1f  %8.1f\n", "warp_image RGBA binary outline", t_rgba_binary,
              mpix / t_rgba_binary * 1e3);
  std::printf("peak RSS %.0f MB (source %.0f MB)\n", peak_rss_mb(), src.data.size() / 1048576.0);
  return 0;
}

int end_to_end(const std::string& in, const std::string& out_path) {
  auto t0 = std::chrono::steady_clock::now();
  const ff::Image src = ff::read_image(in);
  const double t_read = seconds_since(t0);
  const double rss_read = peak_rss_mb();
  const Mesh mesh = bulge_mesh(src.width, src.height);
  t0 = std::chrono::steady_clock::now();
  ff::Image out =
      ff::warp_image(src, mesh.source, mesh.deformed, mesh.F, ff::bounding_canvas(mesh.deformed));
  const double t_warp = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  ff::write_image(out_path, out);
  const double t_write = seconds_since(t0);
  const double decoded = src.data.size() / 1048576.0;
  std::printf("%lld x %lld x %d: read %.0f ms, warp %.0f ms, write %.0f ms\n", (long long)src.width,
              (long long)src.height, src.channels, 1e3 * t_read, 1e3 * t_warp, 1e3 * t_write);
  std::printf("decoded input %.0f MB, peak RSS after read %.0f MB, overall %.0f MB = %.2fx input\n",
              decoded, rss_read, peak_rss_mb(), peak_rss_mb() / decoded);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc == 4 && std::strcmp(argv[1], "--end-to-end") == 0) return end_to_end(argv[2], argv[3]);
    const std::int64_t size = argc > 1 ? std::atoll(argv[1]) : 4096;
    const int runs = argc > 2 ? std::atoi(argv[2]) : 5;
    const int threads = argc > 3 ? std::atoi(argv[3]) : 0;
    g_cpu_time = std::getenv("FRAMEFIELD_BENCH_CPU_TIME") != nullptr;
    return compare(size, runs, threads);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "resample_bench: %s\n", e.what());
    return 1;
  }
}
