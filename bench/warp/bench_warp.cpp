// End-to-end benchmark of the 2D pipeline on a large image: a W x W RGB picture
// with 10 constraints, timed per stage, with and without reading and writing
// uncompressed PPM files. Figures are printed as ratios against baselines
// measured in the same process: a raw PPM read + write of the same bytes (the
// I/O floor) and one memory copy of the decoded image (the bandwidth floor).
//
// usage: bench_warp [width (4096)] [repeats (3)] [workdir (.)]

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "framefield/warp2d/frame_warp.h"
#include "framefield/imageio/image_io.h"

namespace ff = framefield;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

ff::Image make_picture(std::int64_t w) {
  ff::Image img(w, w, 3, ff::PixelType::u8);
  std::uint8_t* p = img.pixels<std::uint8_t>();
  for (std::int64_t y = 0; y < w; ++y)
    for (std::int64_t x = 0; x < w; ++x, p += 3) {
      const double u = static_cast<double>(x) / w, v = static_cast<double>(y) / w;
      p[0] = static_cast<std::uint8_t>(255 * u);
      p[1] = static_cast<std::uint8_t>(255 * v);
      p[2] = static_cast<std::uint8_t>(127.5 + 127.5 * std::sin(40 * u) * std::cos(40 * v));
    }
  return img;
}

std::string constraints_json(double w) {
  // Ten constraints of every kind the format offers, spread over the picture.
  const double s = w / 4096.0;
  auto pt = [&](double x, double y) {
    return "[" + std::to_string(x * s) + ", " + std::to_string(y * s) + "]";
  };
  std::string j = R"({"version": 1, "constraints": [)";
  j += R"({"point": )" + pt(800, 800) + R"(, "radius": )" + std::to_string(300 * s) +
       R"(, "scale": [1.6, 1.6]},)";
  j += R"({"point": )" + pt(2000, 700) + R"(, "radius": )" + std::to_string(280 * s) +
       R"(, "scale": [0.7, 0.7]},)";
  j += R"({"point": )" + pt(3200, 800) + R"(, "radius": )" + std::to_string(320 * s) +
       R"(, "scale": [1.8, 0.8], "angle_deg": 30},)";
  j += R"({"point": )" + pt(800, 2000) + R"(, "radius": )" + std::to_string(300 * s) +
       R"(, "scale": [1, 1], "shear": 0.4},)";
  j += R"({"point": )" + pt(2000, 2000) + R"(, "radius": )" + std::to_string(250 * s) +
       R"(, "stretch": [[1.3, 0.1], [0.0, 1.1]]},)";
  j += R"({"point": )" + pt(3200, 2000) + R"(, "radius": )" + std::to_string(260 * s) +
       R"(, "scale": [1.2, 0.9], "angle_deg": -45},)";
  j += R"({"polygon": [)" + pt(500, 2900) + "," + pt(1200, 2900) + "," + pt(1200, 3500) + "," +
       pt(500, 3500) + R"(], "scale": [1.4, 1.0]},)";
  j += R"({"polygon": [)" + pt(1700, 2900) + "," + pt(2400, 3000) + "," + pt(2200, 3600) + "," +
       pt(1600, 3400) + R"(], "scale": [0.8, 1.2]},)";
  j += R"({"stroke": [)" + pt(2800, 2800) + "," + pt(3200, 3200) + "," + pt(3600, 3500) +
       R"(], "width": )" + std::to_string(200 * s) + R"(, "scale": [1.0, 1.0], "scale_end": [1.6, 1.0]},)";
  j += R"({"point": )" + pt(2000, 3800) + R"(, "radius": )" + std::to_string(150 * s) +
       R"(, "scale": [1.3, 1.3]}]})";
  return j;
}

/// Raw PPM (P6) read and write of the same number of bytes: the I/O floor.
double raw_ppm_roundtrip(const std::string& in_path, const std::string& out_path) {
  const auto t0 = Clock::now();
  std::ifstream in(in_path, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream out(out_path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  return since(t0);
}

}  // namespace

int main(int argc, char** argv) {
  const std::int64_t w = argc > 1 ? std::atoll(argv[1]) : 4096;
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 3;
  const std::string dir = argc > 3 ? argv[3] : ".";
  const std::string in_ppm = dir + "/bench_warp_in.ppm", out_ppm = dir + "/bench_warp_out.ppm",
                    raw_ppm = dir + "/bench_warp_raw.ppm";

  const ff::Image picture = make_picture(w);
  ff::write_image(in_ppm, picture);
  const ff::ConstraintSet constraints =
      ff::parse_constraints(constraints_json(static_cast<double>(w)), "bench", w, w);

  double best_total = 1e30, best_io_total = 1e30, best_floor_io = 1e30, best_copy = 1e30;
  ff::WarpTimings best_stages;
  int triangles = 0;
  double E_d = 0.0, worst = 0.0;
  int flipped = 0;
  for (int r = 0; r < repeats; ++r) {
    // Floors.
    best_floor_io = std::min(best_floor_io, raw_ppm_roundtrip(in_ppm, raw_ppm));
    {
      const auto t0 = Clock::now();
      std::vector<std::uint8_t> copy(picture.data);
      best_copy = std::min(best_copy, since(t0));
      if (copy[copy.size() / 2] == 1) std::printf(" ");
    }
    // Warp with files.
    const auto t_io = Clock::now();
    const ff::Image source = ff::read_image(in_ppm);
    const double read_s = since(t_io);
    const auto t0 = Clock::now();
    ff::WarpSolution s = ff::solve_warp(static_cast<double>(w), static_cast<double>(w), constraints);
    const ff::Canvas canvas = ff::warp_canvas(s, ff::WarpOptions::CanvasMode::source);
    const ff::Image out = ff::render_warp(source, s, canvas);
    const double total = since(t0);
    const auto t_w = Clock::now();
    ff::write_image(out_ppm, out);
    const double write_s = since(t_w);
    if (total < best_total) {
      best_total = total;
      best_stages = s.timings;
    }
    best_io_total = std::min(best_io_total, total + read_s + write_s);
    triangles = s.mesh.num_faces();
    E_d = s.deformation.E_d;
    flipped = s.deformation.flipped_triangles;
    worst = 0.0;
    for (const auto& rep : s.reports) worst = std::max(worst, rep.error);
  }
  std::remove(in_ppm.c_str());
  std::remove(out_ppm.c_str());
  std::remove(raw_ppm.c_str());

  std::printf("bench_warp: %lld x %lld RGB u8, 10 constraints, %d triangles, best of %d\n",
              static_cast<long long>(w), static_cast<long long>(w), triangles, repeats);
  std::printf("  E_d %.4f, flipped %d, worst constraint error %.2f%%\n", E_d, flipped,
              100.0 * worst);
  std::printf("  stages: triangulate %.3f s, interpolate %.3f s, deform %.3f s, resample %.3f s\n",
              best_stages.triangulate, best_stages.interpolate, best_stages.deform,
              best_stages.resample);
  std::printf("  warp, no file I/O:      %.3f s  (%.1fx the memory-copy floor of %.3f s)\n",
              best_total, best_total / best_copy, best_copy);
  std::printf("  warp with PPM in + out: %.3f s  (%.2fx the raw PPM read+write floor of %.3f s)\n",
              best_io_total, best_io_total / best_floor_io, best_floor_io);
  return 0;
}
