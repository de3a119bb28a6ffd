// apply_warp_map: samples a source through a saved map (output pixel -> source position), with
// footprints from the map's central (or one-sided) differences, band by band on all cores.

#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <type_traits>

#include "framefield/core/error.h"
#include "framefield/core/storage.h"
#include "framefield/warp2d/detail/bilinear_alpha_u8.h"
#include "framefield/warp2d/detail/bilinear_u8.h"
#include "framefield/warp2d/detail/filter_kernels.h"
#include "framefield/warp2d/detail/warp_setup.h"
#include "framefield/warp2d/resample.h"

namespace framefield {
namespace {

using namespace detail;  // NOLINT(google-build-using-namespace): this file implements them
using raster::for_each_band;

/// Samples through a map; footprints from the map's central (or one-sided) differences.
struct MapShader {
  const Image& source;
  const WarpMap& map;
  const ResampleOptions& options;
  int threads;
  Image& out;

  template <class T, int C>
  void operator()() const {
    Source<T, C> s{source.pixels<T>(), source.width, source.height};
    constexpr int CO = Source<T, C>::CO;
    T* dst = out.pixels<T>();
    const i64 W = map.width, H = map.height;
    const float* xy = map.xy.data();
    const bool aa = options.antialias;
    dispatch_kernel(options.interpolation, [&](auto kernel) {
      using Kernel = decltype(kernel);
      const i64 bands = (H + kBandRows - 1) / kBandRows;
      for_each_band(bands, threads, [&](i64 band) {
        const i64 j0 = band * kBandRows, j1 = std::min(H, j0 + kBandRows);
        std::int32_t tap_xy[2 * kMaxFixedTaps];
#if defined(__SSE2__)
        i64 alpha_xy[2 * kMaxFixedTaps];
#endif
        FixedTaps taps;  // of the footprint taps_key (na, nb, quantised axes)
        std::array<std::int32_t, 6> taps_key{};
        constexpr double kQuantum = 1.0 / (16 * kFrac);
        constexpr double kFarAxis = 1e6;
        auto quantise = [&](double v) {
          return static_cast<std::int32_t>(std::floor(v / kQuantum + 0.5));
        };
        for (i64 j = j0; j < j1; ++j) {
          const float* row = xy + j * W * 2;
          T* o = dst + j * W * CO;
          for (i64 i = 0; i < W; ++i, o += CO) {
            const float x = row[2 * i], y = row[2 * i + 1];
            if (std::isnan(x) || std::isnan(y)) {
              Source<T, C>::zero(o);
              continue;
            }
            Footprint f{x, y, 0, 0, 0, 0, 1, 1};
            if constexpr (Kernel::N > 1) {
              if (aa) {
                auto diff = [&](const float* prev, const float* next, double& dx, double& dy) {
                  const bool p = prev && !std::isnan(prev[0]) && !std::isnan(prev[1]);
                  const bool n = next && !std::isnan(next[0]) && !std::isnan(next[1]);
                  if (p && n) {
                    dx = 0.5 * (double(next[0]) - prev[0]);
                    dy = 0.5 * (double(next[1]) - prev[1]);
                  } else if (n) {
                    dx = double(next[0]) - x;
                    dy = double(next[1]) - y;
                  } else if (p) {
                    dx = double(x) - prev[0];
                    dy = double(y) - prev[1];
                  }
                };
                diff(i > 0 ? row + 2 * (i - 1) : nullptr, i + 1 < W ? row + 2 * (i + 1) : nullptr,
                     f.ax, f.ay);
                diff(j > 0 ? row + 2 * i - 2 * W : nullptr,
                     j + 1 < H ? row + 2 * i + 2 * W : nullptr, f.bx, f.by);
                f.na = footprint_taps(f.ax * f.ax + f.ay * f.ay, true);
                f.nb = footprint_taps(f.bx * f.bx + f.by * f.by, true);
              }
            }
            if constexpr (std::is_same_v<T, std::uint8_t> && !Source<T, C>::has_alpha &&
                          std::is_same_v<Kernel, LinearKernel>) {
              i64 X = 0, Y = 0;
              const int na = f.na, nb = f.nb;  // both >= 1; tested in registers (no stall)
              if ((na | nb) == 1) {
                if (fixed_position(f.x, X) && fixed_position(f.y, Y)) {
                  bilinear_u8<C>(s, X, Y, o);
                  continue;
                }
              } else if (std::abs(f.ax) + std::abs(f.ay) + std::abs(f.bx) + std::abs(f.by) <
                         kFarAxis) {
                // Axes quantised to 1/16 of the tap grid (a map's differences vary in the last
                // float bits): neighbours then share their taps, which are built once.
                const std::array<std::int32_t, 6> key{
                    f.na, f.nb, quantise(f.ax), quantise(f.ay), quantise(f.bx), quantise(f.by)};
                if (key != taps_key) {
                  taps_key = key;
                  if (!build_fixed_taps(key[2] * kQuantum, key[3] * kQuantum, key[4] * kQuantum,
                                        key[5] * kQuantum, f.na, f.nb, tap_xy, taps)) {
                    taps.n = 0;
                  }
                }
                if (taps.n > 0 && fixed_position(f.x, X) && fixed_position(f.y, Y)) {
                  supersample_u8<C>(s, X, Y, taps, o);
                  continue;
                }
              }
            }
#if defined(__SSE2__)
            if constexpr (std::is_same_v<T, std::uint8_t> && Source<T, C>::has_alpha &&
                          std::is_same_v<Kernel, LinearKernel>) {
              const int n = f.na * f.nb;
              if (n <= kMaxFixedTaps &&
                  alpha_path_fits(f.x, f.y, f.na * (std::abs(f.ax) + std::abs(f.bx)),
                                  f.na * (std::abs(f.ay) + std::abs(f.by)), f.nb * std::abs(f.bx),
                                  f.nb * std::abs(f.by))) {
                if (n == 1) {
                  alpha_pixel_u8<C>(s, alpha_fixed(f.x), alpha_fixed(f.y), o);
                } else {
                  build_alpha_taps(f.ax, f.ay, f.bx, f.by, f.na, f.nb, alpha_xy);
                  alpha_footprint_u8<C>(s, alpha_fixed(f.x), alpha_fixed(f.y), alpha_xy, f.na, f.nb,
                                        o);
                }
                continue;
              }
            }
#endif
            shade_pixel<Kernel>(s, f, o);
          }
        }
      });
    });
  }
};

}  // namespace

Image apply_warp_map(const Image& source, const WarpMap& map, const ResampleOptions& options) {
  constexpr const char* fn = "apply_warp_map";
  options.validate();
  check_source(fn, source);
  if (source.width != map.source_width || source.height != map.source_height) {
    throw InvalidInput(std::string(fn) + ": the map was made for a " +
                       std::to_string(map.source_width) + " x " +
                       std::to_string(map.source_height) + " source, the image is " +
                       std::to_string(source.width) + " x " + std::to_string(source.height));
  }
  const std::optional<std::size_t> floats = checked_product({map.width, map.height, 2});
  if (map.width <= 0 || map.height <= 0 || !floats || map.xy.size() != *floats) {
    throw InvalidInput(std::string(fn) + ": map of " + std::to_string(map.width) + " x " +
                       std::to_string(map.height) + " pixels holds " +
                       std::to_string(map.xy.size()) + " floats");
  }
  const int threads = resolve_threads(options.threads, fn);
  Image out;
  reshape_output(out, map.width, map.height, output_channels(source.channels), source.type);
  dispatch_pixel(source, MapShader{source, map, options, threads, out});
  return out;
}

}  // namespace framefield
