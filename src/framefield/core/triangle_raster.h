#pragma once
/// \file triangle_raster.h
/// The low-level triangle rasteriser shared by the 2D warp (warp2d/) and the hatching and CPU
/// renderer (render/): bands of rows shaded in parallel, faces binned by the bands their rows
/// touch, and exact scan conversion of a triangle into pixel-centre spans.
///
/// Coordinates are pixels on a raster whose pixel (i, j) has its centre at (i + 0.5, j + 0.5)
/// (docs/conventions.md), x right, y down. Scan conversion snaps the vertices to a grid of
/// 1/kSub pixel and evaluates the edge functions in 64-bit integers, so it is exact: with the
/// top-left fill rule two triangles sharing an edge cover each pixel centre on it exactly once.
/// Derivations and the choice of the grid: docs/resampling.md.

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace framefield {
namespace raster {

using i64 = std::int64_t;

constexpr int kSubBits = 8;               ///< fixed-point sub-pixel precision of scan conversion
constexpr i64 kSub = i64{1} << kSubBits;  ///< one pixel in fixed point
constexpr i64 kHalf = kSub / 2;           ///< pixel-centre offset in fixed point
/// Largest distance (pixels) of a vertex from the raster origin: keeps every edge-function
/// product below 2^61 so the integer arithmetic is exact. Callers refuse or cull beyond it.
constexpr double kMaxCoord = double(i64{1} << 21);

/// A coordinate (pixels) on the grid of 1/kSub pixel where scan conversion snaps vertices;
/// coordinates at kMaxCoord or beyond are returned as they are.
inline double snap_to_subpixel(double v) {
  return std::abs(v) < kMaxCoord ? std::round(v * double(kSub)) / double(kSub) : v;
}

/// floor(a / b) for b > 0.
inline i64 floor_div(i64 a, i64 b) {
  i64 q = a / b;
  if ((a % b != 0) && (a < 0)) --q;
  return q;
}
/// ceil(a / b) for b > 0.
inline i64 ceil_div(i64 a, i64 b) {
  return -floor_div(-a, b);
}

/// Worker threads for `threads` (0: all cores) over `bands` bands: in [1, max(1, bands)].
inline int band_threads(int threads, i64 bands) {
  const i64 n = threads > 0 ? threads : static_cast<i64>(std::thread::hardware_concurrency());
  return static_cast<int>(std::clamp<i64>(n, 1, std::max<i64>(1, bands)));
}

/// Runs fn(band) for every band in [0, bands) on band_threads(threads, bands) threads (the
/// caller's among them), bands taken in increasing order as threads become free. The first
/// exception thrown by fn is rethrown on the caller once every thread has stopped (the bands
/// not yet started are skipped).
template <class Fn>
void for_each_band(i64 bands, int threads, Fn&& fn) {
  std::atomic<i64> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&]() {
    try {
      for (i64 b = next.fetch_add(1); b < bands; b = next.fetch_add(1)) fn(b);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      next = bands;
    }
  };
  const int n = band_threads(threads, bands);
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(n - 1));
  for (int t = 1; t < n; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

/// Items per band of rows, as compressed rows: the items of band b are
/// item[offset[b]] .. item[offset[b + 1] - 1], in increasing item order.
struct BandBins {
  i64 bands = 0;
  std::vector<std::size_t> offset;  ///< bands + 1 entries
  std::vector<std::uint32_t> item;
};

/// Bins n items (n < 2^32) into the bands of `band_rows` rows of a raster of `height` rows.
/// rows(k, first, last) gives the inclusive row range of item k, already clipped to
/// [0, height); first > last: the item is in no band.
template <class Rows>
BandBins bin_by_band(std::size_t n, i64 band_rows, i64 height, Rows&& rows) {
  BandBins b;
  b.bands = (height + band_rows - 1) / band_rows;
  b.offset.assign(static_cast<std::size_t>(b.bands) + 1, 0);
  for (std::size_t k = 0; k < n; ++k) {
    i64 first = 0, last = -1;
    rows(k, first, last);
    if (first > last) continue;
    for (i64 band = first / band_rows; band <= last / band_rows; ++band) {
      ++b.offset[static_cast<std::size_t>(band) + 1];
    }
  }
  for (std::size_t i = 1; i < b.offset.size(); ++i) b.offset[i] += b.offset[i - 1];
  b.item.resize(b.offset.back());
  std::vector<std::size_t> fill(b.offset.begin(), b.offset.end() - 1);
  for (std::size_t k = 0; k < n; ++k) {
    i64 first = 0, last = -1;
    rows(k, first, last);
    if (first > last) continue;
    for (i64 band = first / band_rows; band <= last / band_rows; ++band) {
      b.item[fill[static_cast<std::size_t>(band)]++] = static_cast<std::uint32_t>(k);
    }
  }
  return b;
}

/// A triangle ready for exact scan conversion: fixed-point vertices (1/kSub pixel) in positive
/// orientation (y down: all edge functions positive inside), which edges own the pixel centres
/// on them (top-left rule), and its candidate rows.
struct Triangle {
  std::array<i64, 3> X{}, Y{};     ///< fixed-point vertices, positive orientation (y down)
  std::array<bool, 3> top_left{};  ///< edge k (vertex k -> k + 1) owns pixel centres on it
  i64 row_begin = 0, row_end = 0;  ///< candidate rows [begin, end), clipped to the raster
};

/// Sets up t for the triangle (x[k], y[k]) (pixels, |coordinate| <= kMaxCoord: the caller
/// checks) on a raster of `height` rows. When the vertices had to be reordered to make the
/// orientation positive, vertices 1 and 2 are swapped in x and y too and `flipped` is set.
/// \return false when the triangle covers no pixel centre of the rows (degenerate after
///   snapping, or outside them); x, y, flipped are then unspecified.
inline bool setup_triangle(std::array<double, 3>& x, std::array<double, 3>& y, i64 height,
                           Triangle& t, bool& flipped) {
  for (int k = 0; k < 3; ++k) {
    t.X[k] = std::llround(x[k] * double(kSub));
    t.Y[k] = std::llround(y[k] * double(kSub));
  }
  const i64 area2 = (t.X[1] - t.X[0]) * (t.Y[2] - t.Y[0]) - (t.Y[1] - t.Y[0]) * (t.X[2] - t.X[0]);
  if (area2 == 0) return false;  // degenerate after snapping: covers no pixel centre
  flipped = area2 < 0;
  if (flipped) {  // make the orientation positive (interior: all edge functions > 0)
    std::swap(t.X[1], t.X[2]);
    std::swap(t.Y[1], t.Y[2]);
    std::swap(x[1], x[2]);
    std::swap(y[1], y[2]);
  }
  for (int k = 0; k < 3; ++k) {
    const int k1 = (k + 1) % 3;
    const i64 ex = t.X[k1] - t.X[k], ey = t.Y[k1] - t.Y[k];
    // The two triangles sharing an edge see it in opposite directions, so exactly one owns it.
    t.top_left[k] = ey < 0 || (ey == 0 && ex > 0);
  }
  const i64 ymin = std::min({t.Y[0], t.Y[1], t.Y[2]}), ymax = std::max({t.Y[0], t.Y[1], t.Y[2]});
  t.row_begin = std::max<i64>(0, ceil_div(ymin - kHalf, kSub));
  t.row_end = std::min<i64>(height, floor_div(ymax - kHalf, kSub) + 1);
  return t.row_begin < t.row_end;
}

/// Pixel-centre span [i0, i1) of t on row j (top-left rule), clipped to [0, width); empty when
/// i0 == i1.
inline void row_span(const Triangle& t, i64 j, i64 width, i64& i0, i64& i1) {
  const i64 py = j * kSub + kHalf;
  i64 lo = 0, hi = width;
  for (int k = 0; k < 3 && lo < hi; ++k) {
    const int k1 = k == 2 ? 0 : k + 1;
    const i64 ex = t.X[k1] - t.X[k], ey = t.Y[k1] - t.Y[k];
    // E(i) = ex * (py - Yk) - ey * (i * kSub + kHalf - Xk) must be >= tmin.
    const i64 tmin = t.top_left[k] ? 0 : 1;
    const i64 c = ex * (py - t.Y[k]) - ey * (kHalf - t.X[k]);
    if (ey == 0) {
      if (c < tmin) hi = lo;
    } else if (ey > 0) {  // c - ey * kSub * i >= tmin  <=>  i <= (c - tmin) / (ey * kSub)
      hi = std::min(hi, floor_div(c - tmin, ey * kSub) + 1);
    } else {  // i >= (tmin - c) / (-ey * kSub)
      lo = std::max(lo, ceil_div(tmin - c, -ey * kSub));
    }
  }
  i0 = lo;
  i1 = std::max(lo, hi);
}

/// Scan-converts triangles band by band (`band_rows` rows each) on a width x height raster:
/// shade(tri, row, i0, i1) for every non-empty span, the triangles of a band in increasing
/// order. begin_band(r0, r1) runs first for every band of rows [r0, r1), and end_band(r0, r1)
/// last, on the thread that shades it. Tri derives from Triangle. Threads as for_each_band.
template <class Tri, class BeginBand, class Shade, class EndBand>
void rasterize(const std::vector<Tri>& tris, i64 width, i64 height, i64 band_rows, int threads,
               BeginBand&& begin_band, Shade&& shade, EndBand&& end_band) {
  const BandBins bins =
      bin_by_band(tris.size(), band_rows, height, [&](std::size_t k, i64& first, i64& last) {
        first = tris[k].row_begin;
        last = tris[k].row_end - 1;
      });
  for_each_band(bins.bands, threads, [&](i64 band) {
    const i64 r0 = band * band_rows, r1 = std::min(height, r0 + band_rows);
    begin_band(r0, r1);
    for (std::size_t n = bins.offset[band]; n < bins.offset[band + 1]; ++n) {
      const Tri& t = tris[bins.item[n]];
      const i64 j0 = std::max(r0, t.row_begin), j1 = std::min(r1, t.row_end);
      for (i64 j = j0; j < j1; ++j) {
        i64 i0 = 0, i1 = 0;
        row_span(t, j, width, i0, i1);
        if (i0 < i1) shade(t, j, i0, i1);
      }
    }
    end_band(r0, r1);
  });
}

}  // namespace raster
}  // namespace framefield
