// warp_image: the rasteriser shades the spans of every face directly from the source (no map),
// band by band on all cores, with the fast 8-bit paths where they apply and the antialiased
// outline. Pipeline and derivations: docs/resampling.md.

#include <cstring>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "framefield/core/error.h"
#include "framefield/warp2d/detail/bilinear_alpha_u8.h"
#include "framefield/warp2d/detail/bilinear_u8.h"
#include "framefield/warp2d/detail/filter_kernels.h"
#include "framefield/warp2d/detail/outline_coverage.h"
#include "framefield/warp2d/detail/warp_setup.h"
#include "framefield/warp2d/resample.h"

namespace framefield {
namespace {

using namespace detail;  // NOLINT(google-build-using-namespace): this file implements them

/// Finishes the outline pixels of rows [r0, r1) (of `W` pixels at `dst`): a pixel whose
/// centre no face covered is shaded through the nearest outline face (its colour continues the
/// image's edge), then every outline pixel's alpha is multiplied by its coverage.
/// Kept out of line: it is cold (a few pixels per row), and inlined it costs the hot loops of the
/// band their registers.
template <class Kernel, class T, int C>
[[gnu::noinline]] void shade_outline(const Source<T, C>& s, const Outline& outline, i64 r0, i64 r1,
                                     i64 W, T* dst) {
  using S = Source<T, C>;
  const std::size_t first = outline.row_offset[static_cast<std::size_t>(r0)];
  const std::size_t last = outline.row_offset[static_cast<std::size_t>(r1)];
  for (std::size_t k = first; k < last; ++k) {
    const OutlineCell& c = outline.cells[k];
    if (c.shaded && c.coverage == 1.0f) continue;
    T* o = dst + (i64{c.y} * W + c.x) * S::CO;
    if (!c.shaded) {
      if (c.coverage == 0.0f || !outline.edge_map_ok[c.edge]) continue;
      const FaceMap& m = outline.edge_map[c.edge];
      Footprint f{0, 0, m.ax, m.ay, m.bx, m.by, m.taps_a, m.taps_b};
      f.x = m.ox + double(c.x) * m.ax + double(c.y) * m.bx;
      f.y = m.oy + double(c.x) * m.ay + double(c.y) * m.by;
      shade_pixel<Kernel>(s, f, o);
    }
    if (c.coverage < 1.0f) S::cover(o, c.coverage);
  }
}

/// Warps with the rasteriser shading spans directly (no map).
struct WarpShader {
  const Image& source;
  const std::vector<RasterTri>& tris;
  const Canvas& canvas;
  Interpolation interpolation;
  int threads;
  Outline* outline;  ///< null: alpha is 1 where a face covers the pixel centre, else 0
  Image& out;

  template <class T, int C>
  void operator()() const {
    Source<T, C> s{source.pixels<T>(), source.width, source.height};
    constexpr int CO = Source<T, C>::CO;
    T* dst = out.pixels<T>();
    const i64 W = canvas.width;
    dispatch_kernel(interpolation, [&](auto kernel) {
      using Kernel = decltype(kernel);
      // The footprint taps of every filtered face, for the integer path (n = 0: float path).
      std::vector<FixedTaps> face_taps;
      std::vector<std::int32_t> tap_xy;
      if constexpr (std::is_same_v<T, std::uint8_t> && !Source<T, C>::has_alpha &&
                    std::is_same_v<Kernel, LinearKernel>) {
        std::size_t total = 0;
        for (const RasterTri& t : tris) {
          const int n = t.taps_a * t.taps_b;
          if (n > 1 && n <= kMaxFixedTaps) total += static_cast<std::size_t>(2 * n);
        }
        if (total > 0) {
          face_taps.resize(tris.size());
          tap_xy.resize(total);
          std::int32_t* xy = tap_xy.data();
          for (std::size_t k = 0; k < tris.size(); ++k) {
            const RasterTri& t = tris[k];
            const int n = t.taps_a * t.taps_b;
            if (n > 1 && n <= kMaxFixedTaps) {
              build_fixed_taps(t.ax, t.ay, t.bx, t.by, t.taps_a, t.taps_b, xy, face_taps[k]);
              xy += 2 * n;
            }
          }
        }
      }
#if defined(__SSE2__)
      // The footprint taps of every filtered face, for the alpha path (npos: float path).
      constexpr bool alpha_path = std::is_same_v<T, std::uint8_t> && Source<T, C>::has_alpha &&
                                  std::is_same_v<Kernel, LinearKernel>;
      constexpr std::size_t npos = std::numeric_limits<std::size_t>::max();
      std::vector<std::size_t> alpha_first;
      std::vector<i64> alpha_xy;
      if constexpr (alpha_path) {
        std::size_t total = 0;
        for (const RasterTri& t : tris) {
          const int n = t.taps_a * t.taps_b;
          if (n > 1 && n <= kMaxFixedTaps) total += static_cast<std::size_t>(2 * n);
        }
        if (total > 0) {
          alpha_first.assign(tris.size(), npos);
          alpha_xy.resize(total);
          std::size_t at = 0;
          for (std::size_t k = 0; k < tris.size(); ++k) {
            const RasterTri& t = tris[k];
            const int n = t.taps_a * t.taps_b;
            if (n > 1 && n <= kMaxFixedTaps &&
                alpha_path_fits(0.0, 0.0, t.ax * t.taps_a, t.ay * t.taps_a, t.bx * t.taps_b,
                                t.by * t.taps_b)) {
              build_alpha_taps(t.ax, t.ay, t.bx, t.by, t.taps_a, t.taps_b, alpha_xy.data() + at);
              alpha_first[k] = at;
              at += static_cast<std::size_t>(2 * n);
            }
          }
        }
      }
#endif
      auto clear = [&](i64 r0, i64 r1) {  // outside the mesh: transparent black
        std::memset(dst + r0 * W * CO, 0, static_cast<std::size_t>((r1 - r0) * W * CO) * sizeof(T));
      };
      auto shade_span = [&](const RasterTri& t, i64 j, i64 i0, i64 i1) {
        T* o = dst + (j * W + i0) * CO;
        Footprint f{0, 0, t.ax, t.ay, t.bx, t.by, t.taps_a, t.taps_b};
        const double rx = t.ox + double(j) * t.bx, ry = t.oy + double(j) * t.by;
        if constexpr (std::is_same_v<T, std::uint8_t> && !Source<T, C>::has_alpha &&
                      std::is_same_v<Kernel, LinearKernel>) {
          const FixedTaps* taps = nullptr;
          if (t.taps_a > 1 || t.taps_b > 1) {
            taps = &face_taps[static_cast<std::size_t>(&t - tris.data())];
          }
          if ((!taps || taps->n > 0) &&
              bilinear_u8_span<C>(s, rx + double(i0) * t.ax, ry + double(i0) * t.ay, t.ax, t.ay,
                                  i1 - i0, taps, o)) {
            return;
          }
        }
#if defined(__SSE2__)
        if constexpr (alpha_path) {
          const double x0 = rx + double(i0) * t.ax, y0 = ry + double(i0) * t.ay;
          const double x1 = rx + double(i1) * t.ax, y1 = ry + double(i1) * t.ay;
          const double ex = std::abs(t.ax) + std::abs(t.bx), ey = std::abs(t.ay) + std::abs(t.by);
          const int n = t.taps_a * t.taps_b;
          const i64* xy = nullptr;
          if (n > 1) {
            const std::size_t k = static_cast<std::size_t>(&t - tris.data());
            if (!alpha_first.empty() && alpha_first[k] != npos)
              xy = alpha_xy.data() + alpha_first[k];
          }
          if ((n == 1 || xy) &&
              alpha_path_fits(x0, y0, kMaxTapsPerAxis * ex, kMaxTapsPerAxis * ey, 0, 0) &&
              alpha_path_fits(x1, y1, kMaxTapsPerAxis * ex, kMaxTapsPerAxis * ey, 0, 0)) {
            auto round = [](double v) {  // half away from zero, as llround
              return static_cast<i64>(v < 0.0 ? v - 0.5 : v + 0.5);
            };
            i64 X = alpha_fixed(x0), Y = alpha_fixed(y0);
            const i64 DX = round(t.ax * kAlphaOne), DY = round(t.ay * kAlphaOne);
            if (xy) {
              for (i64 i = i0; i < i1; ++i, X += DX, Y += DY, o += CO) {
                alpha_footprint_u8<C>(s, X, Y, xy, t.taps_a, t.taps_b, o);
              }
            } else {
              for (i64 i = i0; i < i1; ++i, X += DX, Y += DY, o += CO) {
                alpha_pixel_u8<C>(s, X, Y, o);
              }
            }
            return;
          }
        }
#endif
        for (i64 i = i0; i < i1; ++i, o += CO) {
          f.x = rx + double(i) * t.ax;
          f.y = ry + double(i) * t.ay;
          shade_pixel<Kernel>(s, f, o);
        }
      };
      if (!outline) {
        rasterize(tris, canvas, threads, clear, shade_span);
        return;
      }
      rasterize(
          tris, canvas, threads, clear,
          [&](const RasterTri& t, i64 j, i64 i0, i64 i1) {
            outline->mark(j, i0, i1);
            shade_span(t, j, i0, i1);
          },
          [&](i64 r0, i64 r1) { shade_outline<Kernel>(s, *outline, r0, r1, W, dst); });
    });
  }
};

}  // namespace

Image warp_image(const Image& source, const MatXd& source_pos, const MatXd& deformed_pos,
                 const MatXi& F, const Canvas& canvas, const ResampleOptions& options) {
  constexpr const char* fn = "warp_image";
  options.validate();
  check_source(fn, source);
  const MeshInput mesh{source_pos, deformed_pos, F};
  check_mesh(fn, mesh);
  check_canvas(fn, canvas);
  const int threads = resolve_threads(options.threads, fn);
  const bool aa = options.antialias && options.interpolation != Interpolation::nearest;
  const std::vector<RasterTri> tris = setup_faces(fn, mesh, canvas, aa);
  Outline outline;
  if (options.coverage_alpha) outline = trace_outline(mesh, canvas, aa);
  Image out;
  reshape_output(out, canvas.width, canvas.height, output_channels(source.channels), source.type);
  dispatch_pixel(source, WarpShader{source, tris, canvas, options.interpolation, threads,
                                    outline.empty() ? nullptr : &outline, out});
  return out;
}

}  // namespace framefield
