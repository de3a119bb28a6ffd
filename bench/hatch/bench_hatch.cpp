// Benchmark of framewarp's --hatch pictures on a photo: images/coffee.png upscaled
// (bilinear) to W x H with coffee_anisotropic.json scaled to it. Times, best of the
// repeats, against the warp itself measured in the same run (solve + render), and
// against per-pixel shading (every pixel evaluating the stroke texture around it,
// HatchShader::shade) on the same picture and field.
//
// usage: bench_hatch [width (2048)] [height (1152)] [repeats (3)] [--no-per-pixel]

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include "framefield/deform/frame_deformer.h"
#include "framefield/warp2d/frame_warp.h"
#include "framefield/imageio/image_io.h"
#include "framefield/render/deformed_hatch.h"
#include "framefield/render/hatch.h"
#include "framefield/render/hatch_shading.h"
#include "framefield/render/hatch_uv.h"

namespace ff = framefield;
using Clock = std::chrono::steady_clock;

namespace {

// Wall and processor seconds (all threads) of a stretch of work; the processor time
// is what a shared machine's load changes least.
struct Timer {
  Clock::time_point wall = Clock::now();
  std::clock_t cpu = std::clock();
};
struct Seconds {
  double wall = 1e30, cpu = 1e30;
  void keep_best(const Timer& t) {
    wall = std::min(wall, std::chrono::duration<double>(Clock::now() - t.wall).count());
    cpu = std::min(cpu, static_cast<double>(std::clock() - t.cpu) / CLOCKS_PER_SEC);
  }
};

// Bilinear upscaling of an 8-bit image to w x h (pixel centres aligned).
ff::Image upscale(const ff::Image& src, std::int64_t w, std::int64_t h) {
  ff::Image out(w, h, src.channels, ff::PixelType::u8);
  const std::uint8_t* s = src.pixels<std::uint8_t>();
  std::uint8_t* o = out.pixels<std::uint8_t>();
  const int c = src.channels;
  for (std::int64_t y = 0; y < h; ++y)
    for (std::int64_t x = 0; x < w; ++x) {
      const double sx = std::clamp((x + 0.5) * src.width / w - 0.5, 0.0, src.width - 1.0);
      const double sy = std::clamp((y + 0.5) * src.height / h - 0.5, 0.0, src.height - 1.0);
      const std::int64_t x0 = static_cast<std::int64_t>(sx), y0 = static_cast<std::int64_t>(sy);
      const std::int64_t x1 = std::min(x0 + 1, src.width - 1),
                         y1 = std::min(y0 + 1, src.height - 1);
      const double ax = sx - x0, ay = sy - y0;
      for (int k = 0; k < c; ++k) {
        auto at = [&](std::int64_t i, std::int64_t j) {
          return double(s[(j * src.width + i) * c + k]);
        };
        const double v = (1 - ay) * ((1 - ax) * at(x0, y0) + ax * at(x1, y0)) +
                         ay * ((1 - ax) * at(x0, y1) + ax * at(x1, y1));
        o[(y * w + x) * c + k] = static_cast<std::uint8_t>(std::lround(v));
      }
    }
  return out;
}

// Both framewarp pictures: the field over the source, the deformed field over the output.
void hatch_pair(const ff::Image& source, const ff::Image& warped, const ff::WarpSolution& s,
                const ff::Canvas& canvas, const ff::HatchOptions& o, ff::Image& field_picture,
                ff::Image& warped_picture) {
  field_picture = ff::hatch_image(source, s.mesh, s.field, o);
  warped_picture = ff::hatch_deformed_image(
      warped, s.mesh, s.deformation.V, s.field,
      ff::Vec2(canvas.origin_x, canvas.origin_y), o);
}

// The ink of every pixel by HatchShader::shade at its centre (the per-pixel baseline),
// composited as hatch_image does for an opaque RGB background.
ff::Image per_pixel_hatch(const ff::Image& bg, const ff::TriMesh& mesh, const ff::FrameField& field,
                          const ff::HatchOptions& o) {
  const ff::HatchUV uv = ff::hatch_uv(mesh, field, o.spacing);
  const ff::HatchShader shader(o);
  const std::int64_t W = bg.width, H = bg.height;
  std::vector<ff::HatchInk> ink(bg.pixel_count());
  for (int f = 0; f < mesh.num_faces(); ++f) {
    ff::Vec2 p[3];
    for (int i = 0; i < 3; ++i) p[i] = mesh.V.row(mesh.F(f, i)).head<2>().transpose();
    ff::Mat2 E;
    E << p[1] - p[0], p[2] - p[0];
    if (E.determinant() == 0.0) continue;
    const ff::Mat2 Einv = E.inverse();
    ff::Mat2 A[2];
    ff::Vec2 uv0[2];
    for (int l = 0; l < 2; ++l) {
      const ff::MatXd& U = uv.layer[l].UV;
      ff::Mat2 D;
      D << U(f, 2) - U(f, 0), U(f, 4) - U(f, 0), U(f, 3) - U(f, 1), U(f, 5) - U(f, 1);
      A[l] = D * Einv;
      uv0[l] = ff::Vec2(U(f, 0), U(f, 1));
    }
    const ff::Vec2 lo = p[0].cwiseMin(p[1]).cwiseMin(p[2]), hi = p[0].cwiseMax(p[1]).cwiseMax(p[2]);
    for (std::int64_t y = std::max<std::int64_t>(0, std::floor(lo(1) - 0.5));
         y <= std::min<std::int64_t>(H - 1, std::ceil(hi(1) - 0.5)); ++y)
      for (std::int64_t x = std::max<std::int64_t>(0, std::floor(lo(0) - 0.5));
           x <= std::min<std::int64_t>(W - 1, std::ceil(hi(0) - 0.5)); ++x) {
        const ff::Vec2 q(x + 0.5, y + 0.5), b = Einv * (q - p[0]);
        if (b(0) < -1e-9 || b(1) < -1e-9 || b(0) + b(1) > 1.0 + 1e-9) continue;
        const ff::Vec2 u[2] = {uv0[0] + A[0] * (q - p[0]), uv0[1] + A[1] * (q - p[0])};
        ink[static_cast<size_t>(y * W + x)] = shader.shade(u, A);
      }
  }
  ff::Image out(W, H, 3, ff::PixelType::u8);
  for (size_t i = 0; i < ink.size(); ++i) {
    double rgb[3];
    for (int c = 0; c < 3; ++c) rgb[c] = bg.pixels<std::uint8_t>()[3 * i + c] / 255.0;
    shader.composite(ink[i], rgb);
    for (int c = 0; c < 3; ++c)
      out.pixels<std::uint8_t>()[3 * i + c] =
          static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(rgb[c], 0.0, 1.0)));
  }
  return out;
}

int max_difference(const ff::Image& a, const ff::Image& b) {
  int worst = 0;
  for (size_t i = 0; i < a.data.size(); ++i)
    worst = std::max(worst, std::abs(a.data[i] - b.data[i]));
  return worst;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::vector<std::string> args;
    bool per_pixel = true;
    for (int i = 1; i < argc; ++i) {
      if (std::strcmp(argv[i], "--no-per-pixel") == 0)
        per_pixel = false;
      else
        args.push_back(argv[i]);
    }
    const std::int64_t w = args.size() > 0 ? std::atoll(args[0].c_str()) : 2048;
    const std::int64_t h = args.size() > 1 ? std::atoll(args[1].c_str()) : 1152;
    const int repeats = args.size() > 2 ? std::max(1, std::atoi(args[2].c_str())) : 3;

    const std::string root = FRAMEFIELD_SOURCE_DIR;
    const ff::Image coffee = ff::read_image(root + "/images/coffee.png");
    const ff::Image photo = upscale(coffee, w, h);
    // coffee_anisotropic.json: a disk at (290, 150), radius 100, 1.8 x 0.8 at 30 degrees.
    const double sx = double(w) / coffee.width, sy = double(h) / coffee.height;
    const std::string json = "{\"version\": 1, \"constraints\": [{\"point\": [" +
                             std::to_string(290 * sx) + ", " + std::to_string(150 * sy) +
                             "], \"radius\": " + std::to_string(100 * std::sqrt(sx * sy)) +
                             ", \"scale\": [1.8, 0.8], \"angle_deg\": 30}]}";
    const ff::ConstraintSet constraints =
        ff::parse_constraints(json, "bench", double(w), double(h));
    ff::HatchOptions all_cores = ff::picture_hatch_options(w, h), one_core = all_cores;
    one_core.threads = 1;

    Seconds warp, hatch, hatch1, source1, reference;
    int triangles = 0, difference = 0;
    for (int r = 0; r < repeats; ++r) {
      Timer t;
      ff::WarpSolution s = ff::solve_warp(double(w), double(h), constraints);
      const ff::Canvas canvas = ff::warp_canvas(s, ff::WarpOptions::CanvasMode::bbox);
      const ff::Image warped = ff::render_warp(photo, s, canvas);
      warp.keep_best(t);
      triangles = s.mesh.num_faces();

      ff::Image a, b;
      t = Timer();
      hatch_pair(photo, warped, s, canvas, all_cores, a, b);
      hatch.keep_best(t);
      t = Timer();
      hatch_pair(photo, warped, s, canvas, one_core, a, b);
      hatch1.keep_best(t);
      t = Timer();
      const ff::Image fast = ff::hatch_image(photo, s.mesh, s.field, one_core);
      source1.keep_best(t);
      if (per_pixel) {
        t = Timer();
        const ff::Image slow = per_pixel_hatch(photo, s.mesh, s.field, one_core);
        reference.keep_best(t);
        difference = max_difference(fast, slow);
      }
    }
    std::printf(
        "bench_hatch: coffee.png upscaled to %lld x %lld, %d triangles, spacing %.1f px, "
        "best of %d (wall s, processor s)\n",
        static_cast<long long>(w), static_cast<long long>(h), triangles, all_cores.spacing,
        repeats);
    std::printf("  warp (solve + render):            %6.3f  %6.3f\n", warp.wall, warp.cpu);
    std::printf("  hatch, both pictures, all cores:  %6.3f  %6.3f  (%.2fx the warp's wall time)\n",
                hatch.wall, hatch.cpu, hatch.wall / warp.wall);
    std::printf(
        "  hatch, both pictures, one thread: %6.3f  %6.3f  (%.2fx the warp's processor "
        "time)\n",
        hatch1.wall, hatch1.cpu, hatch1.cpu / warp.cpu);
    if (per_pixel)
      std::printf(
          "  field picture, one thread:        %6.3f  %6.3f\n"
          "  the same by per-pixel shading:    %6.3f  %6.3f  (%.1fx; largest difference "
          "%d / 255)\n",
          source1.wall, source1.cpu, reference.wall, reference.cpu, reference.cpu / source1.cpu,
          difference);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_hatch: %s\n", e.what());
    return 1;
  }
}
