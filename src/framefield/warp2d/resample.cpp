// Rasterising a deformed image mesh and resampling the source through it.
//
// Pipeline (no full-size map on the default path):
//  1. every face is set up once: fixed-point vertices for exact scan conversion, the affine map
//     output pixel -> source position (barycentric interpolation written as an affine map), and
//     the number of footprint taps along each output axis (from the constant inverse Jacobian);
//  2. faces are binned into bands of output rows;
//  3. threads take bands; for every face of a band and every row, the pixel-centre span is found
//     with exact integer edge functions (top-left fill rule) and shaded at once.
// Sampling is done in premultiplied alpha in float, and stored back unpremultiplied. 8-bit
// bilinear sampling has faster paths: integer for opaque images, SSE2 with alpha.

#include "framefield/warp2d/resample.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <thread>
#include <type_traits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "framefield/core/error.h"
#include "framefield/core/storage.h"

namespace framefield {
namespace {

using i64 = std::int64_t;

constexpr int kSubBits = 8;               // fixed-point sub-pixel precision of the rasteriser
constexpr i64 kSub = i64{1} << kSubBits;  // one pixel in fixed point
constexpr i64 kHalf = kSub / 2;           // pixel-centre offset in fixed point
/// Largest distance (pixels) of a vertex from the canvas origin: keeps every edge-function
/// product below 2^61 so the integer arithmetic is exact.
constexpr double kMaxCoord = double(i64{1} << 21);
constexpr i64 kBandRows = 16;
constexpr int kMaxTapsPerAxis = 64;
/// Fractions closer than this to a tap are snapped to it, so a position on a pixel centre copies
/// that pixel exactly (identity warps are bit-exact, also for float and alpha).
constexpr double kSnap = 1e-4;

/// A coordinate on the rasteriser's grid of 1/kSub pixel (where it snaps vertices for scan
/// conversion; far coordinates, which it refuses or culls, are left as they are).
double snap_to_subpixel(double v) {
  return std::abs(v) < kMaxCoord ? std::round(v * double(kSub)) / double(kSub) : v;
}

i64 floor_div(i64 a, i64 b) {  // b > 0
  i64 q = a / b;
  if ((a % b != 0) && (a < 0)) --q;
  return q;
}
i64 ceil_div(i64 a, i64 b) {
  return -floor_div(-a, b);
}

int resolve_threads(int threads, const char* fn) {
  if (threads < 0) {
    throw InvalidInput(std::string(fn) + ": threads must be >= 0, got " + std::to_string(threads));
  }
  if (threads == 0) threads = static_cast<int>(std::thread::hardware_concurrency());
  return std::max(1, threads);
}

/// Runs fn(band) for band in [0, bands) on `threads` threads (the caller's included).
template <class Fn>
void for_each_band(i64 bands, int threads, Fn&& fn) {
  const int n = static_cast<int>(std::min<i64>(threads, std::max<i64>(bands, 1)));
  std::atomic<i64> next{0};
  auto work = [&]() {
    for (i64 b = next.fetch_add(1); b < bands; b = next.fetch_add(1)) fn(b);
  };
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(n - 1));
  for (int t = 1; t < n; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
}

/// Taps along one footprint axis of squared length `len2` (source pixels^2): ceil(length), so
/// taps are at most one source pixel apart; 1 when the axis is not shrunk.
inline int footprint_taps(double len2, bool antialias) {
  constexpr double one = (1.0 + 1e-3) * (1.0 + 1e-3);
  if (!antialias || !(len2 > one)) return 1;
  const double e = std::sqrt(len2) - 1e-3;  // > 1
  if (!(e < kMaxTapsPerAxis)) return kMaxTapsPerAxis;
  const int n = static_cast<int>(e);  // ceil(e) without a library call
  return double(n) < e ? n + 1 : n;
}

// ---------------------------------------------------------------------------------------------
// Rasteriser

/// The affine map of a face from output pixels to source positions, and its footprint.
struct FaceMap {
  double ox = 0, oy = 0;                  ///< source position of the centre of pixel (0, 0)
  double ax = 0, ay = 0, bx = 0, by = 0;  ///< source step per output pixel along x and along y
  int taps_a = 1, taps_b = 1;             ///< footprint taps along the output x and y axes
};

/// A face ready for scan conversion, in canvas-relative coordinates.
struct RasterTri : FaceMap {
  std::array<i64, 3> X{}, Y{};     ///< fixed-point vertices, positive orientation (y down)
  std::array<bool, 3> top_left{};  ///< edge k (vertex k -> k + 1) owns pixel centres on it
  i64 row_begin = 0, row_end = 0;  ///< candidate rows [begin, end), clipped to the canvas
};

struct MeshInput {
  const MatXd& source_pos;
  const MatXd& deformed_pos;
  const MatXi& F;
};

void check_mesh(const char* fn, const MeshInput& m) {
  const std::string f(fn);
  if (m.source_pos.cols() != 2 && m.source_pos.cols() != 3) {
    throw InvalidInput(f + ": source_pos must be #V x 2 or #V x 3, got " +
                       std::to_string(m.source_pos.cols()) + " columns");
  }
  if (m.deformed_pos.cols() != 2 && m.deformed_pos.cols() != 3) {
    throw InvalidInput(f + ": deformed_pos must be #V x 2 or #V x 3, got " +
                       std::to_string(m.deformed_pos.cols()) + " columns");
  }
  if (m.source_pos.rows() != m.deformed_pos.rows()) {
    throw InvalidInput(f + ": source_pos has " + std::to_string(m.source_pos.rows()) +
                       " rows but deformed_pos has " + std::to_string(m.deformed_pos.rows()));
  }
  if (m.F.rows() > 0 && m.F.cols() != 3) {
    throw InvalidInput(f + ": F must be #F x 3, got " + std::to_string(m.F.cols()) + " columns");
  }
  const Eigen::Index nv = m.source_pos.rows();
  for (Eigen::Index v = 0; v < nv; ++v) {
    for (int c = 0; c < 2; ++c) {
      if (!std::isfinite(m.source_pos(v, c))) {
        throw InvalidInput(f + ": source_pos of vertex " + std::to_string(v) + " is not finite");
      }
      if (!std::isfinite(m.deformed_pos(v, c))) {
        throw InvalidInput(f + ": deformed_pos of vertex " + std::to_string(v) + " is not finite");
      }
    }
  }
  for (Eigen::Index t = 0; t < m.F.rows(); ++t) {
    for (int k = 0; k < 3; ++k) {
      if (m.F(t, k) < 0 || m.F(t, k) >= nv) {
        throw InvalidInput(f + ": F(" + std::to_string(t) + ", " + std::to_string(k) +
                           ") = " + std::to_string(m.F(t, k)) +
                           " is not a vertex index (#V = " + std::to_string(nv) + ")");
      }
    }
  }
}

void check_canvas(const char* fn, const Canvas& canvas) {
  if (canvas.width <= 0 || canvas.height <= 0) {
    throw InvalidInput(std::string(fn) + ": empty canvas " + std::to_string(canvas.width) + " x " +
                       std::to_string(canvas.height));
  }
  if (canvas.width > i64{1} << 21 || canvas.height > i64{1} << 21) {
    throw InvalidInput(std::string(fn) + ": canvas " + std::to_string(canvas.width) + " x " +
                       std::to_string(canvas.height) + " exceeds 2097152 pixels on a side");
  }
  if (!std::isfinite(canvas.origin_x) || !std::isfinite(canvas.origin_y)) {
    throw InvalidInput(std::string(fn) + ": canvas origin is not finite");
  }
}

/// The map of the face with vertices v at canvas-relative deformed positions (dx, dy): source
/// position s = s0 + A (d - d0), A = S D^-1. False when the face is degenerate.
bool face_map(const MeshInput& m, const std::array<int, 3>& v, const std::array<double, 3>& dx,
              const std::array<double, 3>& dy, bool antialias, FaceMap& r) {
  const double d00 = dx[1] - dx[0], d01 = dx[2] - dx[0];
  const double d10 = dy[1] - dy[0], d11 = dy[2] - dy[0];
  const double det = d00 * d11 - d01 * d10;
  if (det == 0.0 || !std::isfinite(det)) return false;
  const double i00 = d11 / det, i01 = -d01 / det, i10 = -d10 / det, i11 = d00 / det;
  const double s0x = m.source_pos(v[0], 0), s0y = m.source_pos(v[0], 1);
  const double s00 = m.source_pos(v[1], 0) - s0x, s01 = m.source_pos(v[2], 0) - s0x;
  const double s10 = m.source_pos(v[1], 1) - s0y, s11 = m.source_pos(v[2], 1) - s0y;
  r.ax = s00 * i00 + s01 * i10;
  r.bx = s00 * i01 + s01 * i11;
  r.ay = s10 * i00 + s11 * i10;
  r.by = s10 * i01 + s11 * i11;
  r.ox = s0x + r.ax * (0.5 - dx[0]) + r.bx * (0.5 - dy[0]);
  r.oy = s0y + r.ay * (0.5 - dx[0]) + r.by * (0.5 - dy[0]);
  r.taps_a = footprint_taps(r.ax * r.ax + r.ay * r.ay, antialias);
  r.taps_b = footprint_taps(r.bx * r.bx + r.by * r.by, antialias);
  // A nearly degenerate face can overflow its map: it covers no pixel worth sampling.
  return std::isfinite(r.ox + r.oy + r.ax + r.ay + r.bx + r.by);
}

/// Sets up every face that can cover a pixel centre of the canvas.
std::vector<RasterTri> setup_faces(const char* fn, const MeshInput& m, const Canvas& canvas,
                                   bool antialias) {
  std::vector<RasterTri> tris;
  tris.reserve(static_cast<std::size_t>(m.F.rows()));
  for (Eigen::Index t = 0; t < m.F.rows(); ++t) {
    std::array<int, 3> v{m.F(t, 0), m.F(t, 1), m.F(t, 2)};
    std::array<double, 3> dx{}, dy{};
    for (int k = 0; k < 3; ++k) {
      dx[k] = m.deformed_pos(v[k], 0) - canvas.origin_x;
      dy[k] = m.deformed_pos(v[k], 1) - canvas.origin_y;
    }
    const double min_x = std::min({dx[0], dx[1], dx[2]}), max_x = std::max({dx[0], dx[1], dx[2]});
    const double min_y = std::min({dy[0], dy[1], dy[2]}), max_y = std::max({dy[0], dy[1], dy[2]});
    if (max_x < 0.0 || max_y < 0.0 || min_x > double(canvas.width) ||
        min_y > double(canvas.height)) {
      continue;  // cannot reach the canvas
    }
    if (std::max(-min_x, max_x) > kMaxCoord || std::max(-min_y, max_y) > kMaxCoord) {
      throw InvalidInput(std::string(fn) + ": face " + std::to_string(t) +
                         " reaches more than 2097152 pixels away from the canvas origin");
    }
    RasterTri r;
    for (int k = 0; k < 3; ++k) {
      r.X[k] = std::llround(dx[k] * double(kSub));
      r.Y[k] = std::llround(dy[k] * double(kSub));
    }
    const i64 area2 = (r.X[1] - r.X[0]) * (r.Y[2] - r.Y[0]) - (r.Y[1] - r.Y[0]) * (r.X[2] - r.X[0]);
    if (area2 == 0) continue;  // degenerate after snapping: covers no pixel centre
    if (area2 < 0) {           // make the orientation positive (interior: all edge functions > 0)
      std::swap(r.X[1], r.X[2]);
      std::swap(r.Y[1], r.Y[2]);
      std::swap(v[1], v[2]);
      std::swap(dx[1], dx[2]);
      std::swap(dy[1], dy[2]);
    }
    for (int k = 0; k < 3; ++k) {
      const int k1 = (k + 1) % 3;
      const i64 ex = r.X[k1] - r.X[k], ey = r.Y[k1] - r.Y[k];
      // The two faces sharing an edge see it in opposite directions, so exactly one owns it.
      r.top_left[k] = ey < 0 || (ey == 0 && ex > 0);
    }
    const i64 ymin = std::min({r.Y[0], r.Y[1], r.Y[2]}), ymax = std::max({r.Y[0], r.Y[1], r.Y[2]});
    r.row_begin = std::max<i64>(0, ceil_div(ymin - kHalf, kSub));
    r.row_end = std::min<i64>(canvas.height, floor_div(ymax - kHalf, kSub) + 1);
    if (r.row_begin >= r.row_end) continue;

    if (!face_map(m, v, dx, dy, antialias, r)) continue;
    tris.push_back(r);
  }
  return tris;
}

/// Faces per band of kBandRows rows, as compressed rows (offsets, indices).
struct Bins {
  i64 bands = 0;
  std::vector<std::size_t> offset;
  std::vector<std::uint32_t> face;
};

Bins bin_faces(const std::vector<RasterTri>& tris, i64 height) {
  Bins b;
  b.bands = (height + kBandRows - 1) / kBandRows;
  b.offset.assign(static_cast<std::size_t>(b.bands) + 1, 0);
  for (const RasterTri& t : tris) {
    for (i64 band = t.row_begin / kBandRows; band <= (t.row_end - 1) / kBandRows; ++band) {
      ++b.offset[static_cast<std::size_t>(band) + 1];
    }
  }
  for (std::size_t i = 1; i < b.offset.size(); ++i) b.offset[i] += b.offset[i - 1];
  b.face.resize(b.offset.back());
  std::vector<std::size_t> fill(b.offset.begin(), b.offset.end() - 1);
  for (std::size_t f = 0; f < tris.size(); ++f) {
    const RasterTri& t = tris[f];
    for (i64 band = t.row_begin / kBandRows; band <= (t.row_end - 1) / kBandRows; ++band) {
      b.face[fill[static_cast<std::size_t>(band)]++] = static_cast<std::uint32_t>(f);
    }
  }
  return b;
}

/// Pixel-centre span [i0, i1) of a face on row j (top-left rule), clipped to [0, width).
void row_span(const RasterTri& t, i64 j, i64 width, i64& i0, i64& i1) {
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

/// Scan-converts every face band by band; shade(face, row, i0, i1) for every non-empty span.
/// begin_band(r0, r1) runs first for every band of rows [r0, r1), and end_band(r0, r1) last, on
/// the thread that shades it.
template <class BeginBand, class Shade, class EndBand>
void rasterize(const std::vector<RasterTri>& tris, const Canvas& canvas, int threads,
               BeginBand&& begin_band, Shade&& shade, EndBand&& end_band) {
  const Bins bins = bin_faces(tris, canvas.height);
  for_each_band(bins.bands, threads, [&](i64 band) {
    const i64 r0 = band * kBandRows, r1 = std::min(canvas.height, r0 + kBandRows);
    begin_band(r0, r1);
    for (std::size_t n = bins.offset[band]; n < bins.offset[band + 1]; ++n) {
      const RasterTri& t = tris[bins.face[n]];
      const i64 j0 = std::max(r0, t.row_begin), j1 = std::min(r1, t.row_end);
      for (i64 j = j0; j < j1; ++j) {
        i64 i0 = 0, i1 = 0;
        row_span(t, j, canvas.width, i0, i1);
        if (i0 < i1) shade(t, j, i0, i1);
      }
    }
    end_band(r0, r1);
  });
}

template <class BeginBand, class Shade>
void rasterize(const std::vector<RasterTri>& tris, const Canvas& canvas, int threads,
               BeginBand&& begin_band, Shade&& shade) {
  rasterize(tris, canvas, threads, begin_band, shade, [](i64, i64) {});
}

// ---------------------------------------------------------------------------------------------
// Outline coverage
//
// A pixel crossed by the outline of the deformed mesh gets alpha = the fraction of its square
// that the mesh covers; every other pixel is fully inside or fully outside, as its centre says,
// and keeps the plain path. The outline is the boundary chain of the faces oriented positively
// in the source (the two half-edges of an inner edge cancel), so in the output it winds once
// around the warped image (the other way round when the warp mirrors it, and around holes the
// other way). Its winding number is integrated over each pixel as scanline font rasterisers do:
// every piece of an outline edge inside a pixel adds its signed height to every pixel on its
// right (cover) and its height times its distance to the pixel's right side to its own pixel
// (area); a running sum of covers along the row plus the pixel's own area is the covered
// fraction. Only the pixels the outline enters are kept, sorted by row and column.

/// Coverage this close to 0 or 1 is taken as 0 or 1.
constexpr double kCoverageSnap = 1e-6;

/// A pixel the outline crosses.
struct OutlineCell {
  std::int32_t y = 0, x = 0;
  float coverage = 0.0f;   ///< covered fraction of the pixel square, in [0, 1]
  std::uint32_t edge = 0;  ///< the outline edge nearest the pixel centre
  bool shaded = false;     ///< set by the rasteriser when a face covers the pixel centre
};

struct Outline {
  std::vector<OutlineCell> cells;       ///< sorted by row, then column
  std::vector<std::size_t> row_offset;  ///< cells of row j: [row_offset[j], row_offset[j + 1])
  std::vector<FaceMap> edge_map;        ///< per outline edge: the map of its face
  std::vector<bool> edge_map_ok;        ///< false where that face is degenerate

  bool empty() const { return cells.empty(); }

  /// Marks the cells of row j in [i0, i1) as shaded (called for every span; a handful of
  /// comparisons on rows the outline crosses, two loads on the others).
  void mark(i64 j, i64 i0, i64 i1) {
    std::size_t k = row_offset[static_cast<std::size_t>(j)];
    const std::size_t end = row_offset[static_cast<std::size_t>(j) + 1];
    if (k == end || cells[end - 1].x < i0 || cells[k].x >= i1) return;
    if (end - k > 8) {  // a row along the outline: search
      k = static_cast<std::size_t>(
          std::lower_bound(cells.begin() + static_cast<std::ptrdiff_t>(k),
                           cells.begin() + static_cast<std::ptrdiff_t>(end), i0,
                           [](const OutlineCell& c, i64 x) { return c.x < x; }) -
          cells.begin());
    } else {
      while (cells[k].x < i0) ++k;  // the last cell is at i0 or beyond
    }
    for (; k < end && cells[k].x < i1; ++k) cells[k].shaded = true;
  }
};

/// The outline edges: each a vertex pair (a, b) with a < b and the net number of times the
/// oriented faces run a -> b (b -> a counts -1), and one face that runs it that way.
struct OutlineEdge {
  int a = 0, b = 0;
  int net = 0;
  std::uint32_t face = 0;
};

std::vector<OutlineEdge> outline_edges(const MeshInput& m) {
  const Eigen::Index nv = m.source_pos.rows(), nf = m.F.rows();
  // Half-edges bucketed by their smaller vertex (counting sort), then matched in each bucket.
  struct Half {
    int other;
    int dir;
    std::uint32_t face;
  };
  std::vector<std::size_t> offset(static_cast<std::size_t>(nv) + 1, 0);
  auto oriented = [&](Eigen::Index t) {
    std::array<int, 3> v{m.F(t, 0), m.F(t, 1), m.F(t, 2)};
    const double ux = m.source_pos(v[1], 0) - m.source_pos(v[0], 0);
    const double uy = m.source_pos(v[1], 1) - m.source_pos(v[0], 1);
    const double wx = m.source_pos(v[2], 0) - m.source_pos(v[0], 0);
    const double wy = m.source_pos(v[2], 1) - m.source_pos(v[0], 1);
    if (ux * wy - uy * wx < 0.0) std::swap(v[1], v[2]);
    return v;
  };
  for (Eigen::Index t = 0; t < nf; ++t) {
    for (int k = 0; k < 3; ++k) {
      ++offset[static_cast<std::size_t>(std::min(m.F(t, k), m.F(t, (k + 1) % 3))) + 1];
    }
  }
  for (std::size_t i = 1; i < offset.size(); ++i) offset[i] += offset[i - 1];
  std::vector<Half> half(offset.back());
  std::vector<std::size_t> fill(offset.begin(), offset.end() - 1);
  for (Eigen::Index t = 0; t < nf; ++t) {
    const std::array<int, 3> v = oriented(t);
    for (int k = 0; k < 3; ++k) {
      const int a = v[k], b = v[(k + 1) % 3];
      const int lo = std::min(a, b);
      half[fill[static_cast<std::size_t>(lo)]++] =
          Half{std::max(a, b), a < b ? 1 : -1, static_cast<std::uint32_t>(t)};
    }
  }
  std::vector<OutlineEdge> edges;
  for (Eigen::Index v = 0; v < nv; ++v) {
    const auto first = half.begin() + static_cast<std::ptrdiff_t>(offset[v]);
    const auto last = half.begin() + static_cast<std::ptrdiff_t>(offset[v + 1]);
    std::sort(first, last, [](const Half& p, const Half& q) { return p.other < q.other; });
    for (auto it = first; it != last;) {
      OutlineEdge e;
      e.a = static_cast<int>(v);
      e.b = it->other;
      std::uint32_t forward = 0, backward = 0;  // a face running a -> b, one running b -> a
      for (; it != last && it->other == e.b; ++it) {
        e.net += it->dir;
        (it->dir > 0 ? forward : backward) = it->face;
      }
      if (e.net == 0) continue;  // an inner edge
      e.face = e.net > 0 ? forward : backward;
      edges.push_back(e);
    }
  }
  return edges;
}

/// One outline edge's contribution to one pixel.
struct CellPiece {
  std::int32_t y, x;  ///< x = -1: left of the canvas (adds its cover to the whole row)
  double area, cover;
  double distance2;  ///< squared, from the pixel centre to the edge
  std::uint32_t edge;
};

/// Squared distance from (px, py) to the segment (x0, y0) - (x1, y1).
double segment_distance2(double px, double py, double x0, double y0, double x1, double y1) {
  const double ex = x1 - x0, ey = y1 - y0, len2 = ex * ex + ey * ey;
  double t = len2 > 0.0 ? ((px - x0) * ex + (py - y0) * ey) / len2 : 0.0;
  t = std::min(1.0, std::max(0.0, t));
  const double dx = px - x0 - t * ex, dy = py - y0 - t * ey;
  return dx * dx + dy * dy;
}

/// Cuts the edge (x0, y0) -> (x1, y1) (canvas pixels), counted `weight` times, into its pieces
/// inside the pixels of a width x height canvas. Pieces left of the canvas become one cover per
/// row (x = -1); pieces right of it, above or below it add nothing.
void cut_edge(double x0, double y0, double x1, double y1, double weight, std::uint32_t edge,
              i64 width, i64 height, std::vector<CellPiece>& out) {
  const double ex0 = x0, ey0 = y0, ex1 = x1, ey1 = y1;  // the whole edge, for the distances
  const double W = double(width), H = double(height);
  if (std::max(y0, y1) <= 0.0 || std::min(y0, y1) >= H || std::min(x0, x1) >= W) return;
  if (std::max(x0, x1) < 0.0) {  // left of the canvas: only its height in each row counts
    const double ylo = std::max(std::min(y0, y1), 0.0), yhi = std::min(std::max(y0, y1), H);
    const double sign = y1 > y0 ? weight : -weight;
    for (i64 r = static_cast<i64>(std::floor(ylo)); double(r) < yhi; ++r) {
      const double dy = std::min(yhi, double(r + 1)) - std::max(ylo, double(r));
      if (dy > 0.0) out.push_back({std::int32_t(r), -1, 0.0, sign * dy, 0.0, edge});
    }
    return;
  }
  // What reaches the canvas lies within 2^21 px of it (setup_faces refuses faces beyond that).
  if (!(std::max(std::abs(x0), std::abs(x1)) < 4 * kMaxCoord &&
        std::max(std::abs(y0), std::abs(y1)) < 4 * kMaxCoord)) {
    return;
  }
  // x as a function of y, and y of x, along the edge.
  const double dxdy = y1 != y0 ? (x1 - x0) / (y1 - y0) : 0.0;
  const double dydx = x1 != x0 ? (y1 - y0) / (x1 - x0) : 0.0;
  auto x_at = [&](double y) { return y == y0 ? x0 : y == y1 ? x1 : x0 + (y - y0) * dxdy; };
  auto y_at = [&](double x) { return x == x0 ? y0 : x == x1 ? y1 : y0 + (x - x0) * dydx; };
  // One piece within row r, from (xa, ya) to (xb, yb) in the edge's direction.
  auto row_piece = [&](i64 r, double xa, double ya, double xb, double yb) {
    const double lo = std::min(xa, xb), hi = std::max(xa, xb);
    if (lo < 0.0) {  // the part left of the canvas: its height counts for the whole row
      const double xc = std::min(hi, 0.0);
      const double yl = xa == xb ? ya : y_at(lo), yc = xa == xb ? yb : y_at(xc);
      const double dy = xa <= xb ? yc - yl : yl - yc;
      if (dy != 0.0) out.push_back({std::int32_t(r), -1, 0.0, weight * dy, 0.0, edge});
    }
    if (hi < 0.0 || lo >= W) return;
    const i64 c0 = static_cast<i64>(std::floor(std::max(lo, 0.0)));
    const i64 c1 = std::min<i64>(width - 1, static_cast<i64>(std::floor(std::min(hi, W))));
    for (i64 c = c0; c <= c1; ++c) {
      double l = std::max(lo, double(c)), h = std::min(hi, double(c + 1));
      double dy;
      if (xa == xb) {  // vertical: one pixel
        dy = yb - ya;
      } else {
        if (!(h > l)) continue;  // touches the pixel's side only
        dy = xa < xb ? y_at(h) - y_at(l) : y_at(l) - y_at(h);
      }
      const double mid = xa == xb ? xa : 0.5 * (l + h);
      const double px = double(c) + 0.5, py = double(r) + 0.5;
      out.push_back({std::int32_t(r), std::int32_t(c), weight * dy * (double(c + 1) - mid),
                     weight * dy, segment_distance2(px, py, ex0, ey0, ex1, ey1), edge});
    }
  };
  if (y0 == y1) {  // horizontal: encloses nothing, but the pixels it crosses are partly covered
    if (y0 == std::floor(y0)) return;  // along the pixels' sides
    row_piece(static_cast<i64>(std::floor(y0)), x0, y0, x1, y1);
    return;
  }
  const double ylo = std::max(std::min(y0, y1), 0.0), yhi = std::min(std::max(y0, y1), H);
  const bool down = y1 > y0;
  for (i64 r = static_cast<i64>(std::floor(ylo)); double(r) < yhi; ++r) {
    const double ya = std::max(ylo, double(r)), yb = std::min(yhi, double(r + 1));
    if (!(yb > ya)) continue;
    if (down) {
      row_piece(r, x_at(ya), ya, x_at(yb), yb);
    } else {
      row_piece(r, x_at(yb), yb, x_at(ya), ya);
    }
  }
}

/// The outline cells of the deformed mesh on the canvas, with the map of every outline face.
Outline trace_outline(const MeshInput& m, const Canvas& canvas, bool antialias) {
  Outline o;
  const std::vector<OutlineEdge> edges = outline_edges(m);
  auto at = [&](int v, int c) {  // canvas-relative (not snapped: the coverage is exact)
    return m.deformed_pos(v, c) - (c == 0 ? canvas.origin_x : canvas.origin_y);
  };
  std::vector<CellPiece> pieces;
  {  // an edge enters at most |dx| + |dy| + 2 pixels (a bound, to allocate once)
    double n = 0.0;
    for (const OutlineEdge& e : edges) {
      const double dx = std::abs(at(e.a, 0) - at(e.b, 0)), dy = std::abs(at(e.a, 1) - at(e.b, 1));
      n += std::min(dx, double(canvas.width)) + std::min(dy, double(canvas.height)) + 2.0;
    }
    pieces.reserve(static_cast<std::size_t>(std::min(n, 1e8)));
  }
  o.edge_map.resize(edges.size());
  o.edge_map_ok.resize(edges.size());
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const OutlineEdge& e = edges[k];
    cut_edge(at(e.a, 0), at(e.a, 1), at(e.b, 0), at(e.b, 1), double(e.net),
             static_cast<std::uint32_t>(k), canvas.width, canvas.height, pieces);
    const std::array<int, 3> v{m.F(e.face, 0), m.F(e.face, 1), m.F(e.face, 2)};
    std::array<double, 3> dx{}, dy{};
    for (int i = 0; i < 3; ++i) {
      dx[i] = m.deformed_pos(v[i], 0) - canvas.origin_x;
      dy[i] = m.deformed_pos(v[i], 1) - canvas.origin_y;
    }
    o.edge_map_ok[k] = face_map(m, v, dx, dy, antialias, o.edge_map[k]);
  }
  std::sort(pieces.begin(), pieces.end(), [](const CellPiece& p, const CellPiece& q) {
    return p.y < q.y || (p.y == q.y && p.x < q.x);
  });
  // Merge the pieces of each pixel; the running cover along the row gives the winding number.
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double running = 0.0;  // the cover of the pixels left of the current one
  for (std::size_t i = 0; i < pieces.size();) {
    const std::int32_t y = pieces[i].y, x = pieces[i].x;
    if (i == 0 || pieces[i - 1].y != y) running = 0.0;
    double area = 0.0, cover = 0.0, nearest = kInf;
    std::uint32_t edge = pieces[i].edge;
    for (; i < pieces.size() && pieces[i].y == y && pieces[i].x == x; ++i) {
      area += pieces[i].area;
      cover += pieces[i].cover;
      const double d = o.edge_map_ok[pieces[i].edge] ? pieces[i].distance2 : kInf;
      if (d < nearest) {
        nearest = d;
        edge = pieces[i].edge;
      }
    }
    if (x >= 0) {
      OutlineCell c;
      c.y = y;
      c.x = x;
      // Within 1e-6 of full or empty is full or empty: a solver's rounding (1e-7 px on a
      // border that should be the image's) leaves alpha exactly 1, also in float.
      const double f = std::abs(running + area);
      c.coverage = f > 1.0 - kCoverageSnap ? 1.0f : f < kCoverageSnap ? 0.0f : float(f);
      c.edge = edge;
      o.cells.push_back(c);
    }
    running += cover;
  }
  o.row_offset.assign(static_cast<std::size_t>(canvas.height) + 1, 0);
  for (const OutlineCell& c : o.cells) ++o.row_offset[static_cast<std::size_t>(c.y) + 1];
  for (std::size_t r = 1; r < o.row_offset.size(); ++r) o.row_offset[r] += o.row_offset[r - 1];
  return o;
}

// ---------------------------------------------------------------------------------------------
// Sampling

/// Integer channels are normalised by their maximum; float channels are used as they are.
template <class T>
struct PixelTraits {
  static constexpr float kMax = static_cast<float>(std::numeric_limits<T>::max());
  static float to_float(T v) { return float(v) * (1.0f / kMax); }
  static T from_float(float v) {
    v = std::min(std::max(v, 0.0f), 1.0f);
    return static_cast<T>(v * kMax + 0.5f);
  }
  static constexpr T opaque = std::numeric_limits<T>::max();
};
template <>
struct PixelTraits<float> {
  static float to_float(float v) { return v; }
  static float from_float(float v) { return v; }
  static constexpr float opaque = 1.0f;
};

struct NearestKernel {
  static constexpr int N = 1;
};
struct LinearKernel {
  static constexpr int N = 2;
  static void weights(float t, float* w) {
    w[0] = 1.0f - t;
    w[1] = t;
  }
};
/// Catmull-Rom (B = 0, C = 0.5): interpolating, reproduces linear functions.
struct CubicKernel {
  static constexpr int N = 4;
  static void weights(float t, float* w) {
    const float t2 = t * t, t3 = t2 * t;
    w[0] = 0.5f * (-t3 + 2.0f * t2 - t);
    w[1] = 0.5f * (3.0f * t3 - 5.0f * t2 + 2.0f);
    w[2] = 0.5f * (-3.0f * t3 + 4.0f * t2 + t);
    w[3] = 0.5f * (t3 - t2);
  }
};
/// Lanczos-3, weights normalised to sum 1.
struct LanczosKernel {
  static constexpr int N = 6;
  static void weights(float t, float* w) {
    if (t == 0.0f) {
      for (int n = 0; n < N; ++n) w[n] = n == 2 ? 1.0f : 0.0f;
      return;
    }
    constexpr double pi = 3.14159265358979323846;
    double sum = 0.0;
    double wd[N];
    for (int n = 0; n < N; ++n) {
      const double x = double(n - 2) - double(t);  // tap offset from the sample, |x| < 3
      const double px = pi * x;
      wd[n] = 3.0 * std::sin(px) * std::sin(px / 3.0) / (px * px);
      sum += wd[n];
    }
    for (int n = 0; n < N; ++n) w[n] = static_cast<float>(wd[n] / sum);
  }
};

/// The source image seen as T with C channels (1..4).
template <class T, int C>
struct Source {
  static constexpr bool has_alpha = C == 2 || C == 4;
  static constexpr int K = has_alpha ? C - 1 : C;  ///< colour channels
  static constexpr int CO = K + 1;                 ///< output channels
  const T* px = nullptr;
  i64 w = 0, h = 0;

  const T* at(i64 x, i64 y) const { return px + (y * w + x) * C; }
  i64 cx(i64 x) const { return x < 0 ? 0 : (x >= w ? w - 1 : x); }
  i64 cy(i64 y) const { return y < 0 ? 0 : (y >= h ? h - 1 : y); }

  /// Premultiplied colour and alpha of one stored pixel.
  static void load(const T* p, float* v) {
    if constexpr (has_alpha) {
      const float a = PixelTraits<T>::to_float(p[C - 1]);
      for (int c = 0; c < K; ++c) v[c] = PixelTraits<T>::to_float(p[c]) * a;
      v[K] = a;
    } else {
      for (int c = 0; c < K; ++c) v[c] = PixelTraits<T>::to_float(p[c]);
      v[K] = 1.0f;
    }
  }
  /// Copies a stored pixel to the output (adding an opaque alpha when there is none).
  static void copy(const T* p, T* out) {
    for (int c = 0; c < C; ++c) out[c] = p[c];
    if constexpr (!has_alpha) out[K] = PixelTraits<T>::opaque;
  }
  /// Stores premultiplied colour and alpha, unpremultiplied.
  static void store(const float* v, T* out) {
    if constexpr (has_alpha) {
      const float a = v[K];
      if (!(a > 0.0f)) {
        for (int c = 0; c < CO; ++c) out[c] = T(0);
        return;
      }
      const float inv = 1.0f / a;
      for (int c = 0; c < K; ++c) out[c] = PixelTraits<T>::from_float(v[c] * inv);
      out[K] = PixelTraits<T>::from_float(a);
    } else {
      for (int c = 0; c < K; ++c) out[c] = PixelTraits<T>::from_float(v[c]);
      out[K] = PixelTraits<T>::opaque;
    }
  }
  static void zero(T* out) {
    for (int c = 0; c < CO; ++c) out[c] = T(0);
  }
  /// Multiplies the alpha of an output pixel by a coverage in [0, 1]; the colour, stored
  /// unpremultiplied, stays (as `store` keeps it under an alpha that rounds to 0). Zero
  /// coverage: transparent black, as outside the mesh.
  static void cover(T* out, float coverage) {
    if (!(coverage > 0.0f)) {
      zero(out);
      return;
    }
    out[K] = PixelTraits<T>::from_float(PixelTraits<T>::to_float(out[K]) * coverage);
  }
};

/// Where the taps of an N-tap kernel start for a sample at source position x, and the fraction.
template <int N>
inline void tap_origin(double x, i64& first, float& t) {
  const double f = x - 0.5;
  double fl = std::floor(f);
  double fr = f - fl;
  if (fr < kSnap) {
    fr = 0.0;
  } else if (fr > 1.0 - kSnap) {
    fr = 0.0;
    fl += 1.0;
  }
  first = static_cast<i64>(fl) - (N / 2 - 1);
  t = static_cast<float>(fr);
}

/// One kernel sample (premultiplied) at (x, y); interpolating kernels with more than two taps are
/// clamped to the range of the central 2 x 2 pixels (no overshoot).
template <class Kernel, class T, int C>
inline void kernel_sample(const Source<T, C>& s, double x, double y, float* v) {
  using S = Source<T, C>;
  constexpr int N = Kernel::N;
  i64 fx = 0, fy = 0;
  float tx = 0, ty = 0;
  tap_origin<N>(x, fx, tx);
  tap_origin<N>(y, fy, ty);
  float wx[N], wy[N];
  Kernel::weights(tx, wx);
  Kernel::weights(ty, wy);
  i64 xs[N];
  for (int n = 0; n < N; ++n) xs[n] = s.cx(fx + n) * C;
  float acc[S::CO] = {};
  float lo[S::CO], hi[S::CO];
  if constexpr (N > 2) {
    for (int c = 0; c < S::CO; ++c) {
      lo[c] = std::numeric_limits<float>::max();
      hi[c] = -std::numeric_limits<float>::max();
    }
  }
  for (int m = 0; m < N; ++m) {
    const T* row = s.px + s.cy(fy + m) * s.w * C;
    float racc[S::CO] = {};
    for (int n = 0; n < N; ++n) {
      float p[S::CO];
      S::load(row + xs[n], p);
      for (int c = 0; c < S::CO; ++c) racc[c] += wx[n] * p[c];
      if constexpr (N > 2) {
        if ((m == N / 2 - 1 || m == N / 2) && (n == N / 2 - 1 || n == N / 2)) {
          for (int c = 0; c < S::CO; ++c) {
            lo[c] = std::min(lo[c], p[c]);
            hi[c] = std::max(hi[c], p[c]);
          }
        }
      }
    }
    for (int c = 0; c < S::CO; ++c) acc[c] += wy[m] * racc[c];
  }
  for (int c = 0; c < S::CO; ++c) {
    if constexpr (N > 2) {
      v[c] = std::min(std::max(acc[c], lo[c]), hi[c]);
    } else {
      v[c] = acc[c];
    }
  }
}

/// Footprint of one output pixel: centre (x, y), axes a and b in the source, taps per axis.
struct Footprint {
  double x, y, ax, ay, bx, by;
  int na, nb;
};

/// Shades one output pixel.
template <class Kernel, class T, int C>
inline void shade_pixel(const Source<T, C>& s, const Footprint& f, T* out) {
  using S = Source<T, C>;
  if constexpr (Kernel::N == 1) {
    S::copy(s.at(s.cx(static_cast<i64>(std::floor(f.x))), s.cy(static_cast<i64>(std::floor(f.y)))),
            out);
  } else {
    if (f.na == 1 && f.nb == 1) {
      i64 fx = 0, fy = 0;
      float tx = 0, ty = 0;
      tap_origin<2>(f.x, fx, tx);
      tap_origin<2>(f.y, fy, ty);
      if (tx == 0.0f && ty == 0.0f) {  // on a pixel centre: exact copy
        S::copy(s.at(s.cx(fx), s.cy(fy)), out);
        return;
      }
      float v[S::CO];
      kernel_sample<Kernel>(s, f.x, f.y, v);
      S::store(v, out);
      return;
    }
    // Supersample the parallelogram footprint: na x nb taps on a regular grid, box weights.
    float acc[S::CO] = {};
    const double ua = 1.0 / f.na, ub = 1.0 / f.nb;
    for (int q = 0; q < f.nb; ++q) {
      const double vb = (q + 0.5) * ub - 0.5;
      for (int p = 0; p < f.na; ++p) {
        const double va = (p + 0.5) * ua - 0.5;
        float v[S::CO];
        kernel_sample<Kernel>(s, f.x + va * f.ax + vb * f.bx, f.y + va * f.ay + vb * f.by, v);
        for (int c = 0; c < S::CO; ++c) acc[c] += v[c];
      }
    }
    const float inv = 1.0f / float(f.na * f.nb);
    for (int c = 0; c < S::CO; ++c) acc[c] *= inv;
    S::store(acc, out);
  }
}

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

// Integer path for 8-bit opaque images with bilinear taps. Positions are fixed point with
// kFracBits fractional bits (1/128 pixel, four times finer than OpenCV's remap); the four weights
// are products of 7-bit fractions and sum to 2^14, so a position on a pixel centre copies it.
constexpr int kFracBits = 7;
constexpr std::uint32_t kFrac = 1u << kFracBits;
constexpr int kWeightBits = 2 * kFracBits;

#if defined(__SSE2__)
/// Bilinear sums (value * 2^14) of an RGB pixel quad as 32-bit lanes R, G, B, (junk). The 4-byte
/// loads read one byte past each pixel, so p11 must not be the last pixel of the image.
inline __m128i bilinear_rgb_sse2(const std::uint8_t* p00, const std::uint8_t* p01,
                                 const std::uint8_t* p10, const std::uint8_t* p11,
                                 std::uint32_t w00, std::uint32_t w01, std::uint32_t w10,
                                 std::uint32_t w11) {
  auto load = [](const std::uint8_t* p) {
    std::int32_t q;
    std::memcpy(&q, p, 4);
    return _mm_cvtsi32_si128(q);
  };
  const __m128i zero = _mm_setzero_si128();
  // 16-bit lanes r00 r01 g00 g01 b00 b01 . . (and the same for the lower row).
  const __m128i top = _mm_unpacklo_epi8(_mm_unpacklo_epi8(load(p00), load(p01)), zero);
  const __m128i bot = _mm_unpacklo_epi8(_mm_unpacklo_epi8(load(p10), load(p11)), zero);
  const __m128i wt = _mm_set1_epi32(std::int32_t((w01 << 16) | w00));
  const __m128i wb = _mm_set1_epi32(std::int32_t((w11 << 16) | w10));
  return _mm_add_epi32(_mm_madd_epi16(top, wt), _mm_madd_epi16(bot, wb));
}
#endif

/// Bilinear sum (value * 2^14) per channel at fixed-point X = x - 0.5, Y = y - 0.5.
template <int C>
inline void bilinear_u8_fixed(const Source<std::uint8_t, C>& s, i64 X, i64 Y, std::uint32_t* v) {
  const i64 xi = X >> kFracBits, yi = Y >> kFracBits;  // arithmetic shift: floor
  const std::uint32_t fx = std::uint32_t(X) & (kFrac - 1), fy = std::uint32_t(Y) & (kFrac - 1);
  const std::uint32_t w11 = fx * fy, w10 = (kFrac - fx) * fy, w01 = fx * (kFrac - fy),
                      w00 = (kFrac - fx) * (kFrac - fy);
  const std::uint8_t *p00, *p01, *p10, *p11;
  if (xi >= 0 && yi >= 0 && xi + 1 < s.w && yi + 1 < s.h) {
    p00 = s.px + (yi * s.w + xi) * C;
    p01 = p00 + C;
    p10 = p00 + s.w * C;
    p11 = p10 + C;
#if defined(__SSE2__)
    if constexpr (C == 3) {
      if (yi + 2 < s.h || xi + 2 < s.w) {
        alignas(16) std::uint32_t lanes[4];
        _mm_store_si128(reinterpret_cast<__m128i*>(lanes),
                        bilinear_rgb_sse2(p00, p01, p10, p11, w00, w01, w10, w11));
        v[0] = lanes[0];
        v[1] = lanes[1];
        v[2] = lanes[2];
        return;
      }
    }
#endif
  } else {
    const i64 x0 = s.cx(xi), x1 = s.cx(xi + 1), y0 = s.cy(yi), y1 = s.cy(yi + 1);
    p00 = s.at(x0, y0);
    p01 = s.at(x1, y0);
    p10 = s.at(x0, y1);
    p11 = s.at(x1, y1);
  }
  for (int c = 0; c < C; ++c) v[c] = p00[c] * w00 + p01[c] * w01 + p10[c] * w10 + p11[c] * w11;
}

/// One bilinear 8-bit opaque output pixel.
template <int C>
inline void bilinear_u8(const Source<std::uint8_t, C>& s, i64 X, i64 Y, std::uint8_t* o) {
#if defined(__SSE2__)
  if constexpr (C == 3) {
    const i64 xi = X >> kFracBits, yi = Y >> kFracBits;
    if (xi >= 0 && yi >= 0 && xi + 1 < s.w && yi + 1 < s.h && (yi + 2 < s.h || xi + 2 < s.w)) {
      const std::uint32_t fx = std::uint32_t(X) & (kFrac - 1), fy = std::uint32_t(Y) & (kFrac - 1);
      const std::uint8_t* p00 = s.px + (yi * s.w + xi) * 3;
      const std::uint8_t* p10 = p00 + s.w * 3;
      __m128i v = bilinear_rgb_sse2(p00, p00 + 3, p10, p10 + 3, (kFrac - fx) * (kFrac - fy),
                                    fx * (kFrac - fy), (kFrac - fx) * fy, fx * fy);
      v = _mm_srli_epi32(_mm_add_epi32(v, _mm_set1_epi32(1 << (kWeightBits - 1))), kWeightBits);
      v = _mm_packus_epi16(_mm_packs_epi32(v, v), v);
      const std::uint32_t rgba = std::uint32_t(_mm_cvtsi128_si32(v)) | 0xff000000u;
      std::memcpy(o, &rgba, 4);  // little-endian: R, G, B, A
      return;
    }
  }
#endif
  std::uint32_t v[C];
  bilinear_u8_fixed<C>(s, X, Y, v);
  constexpr std::uint32_t half = 1u << (kWeightBits - 1);
  for (int c = 0; c < C; ++c) o[c] = static_cast<std::uint8_t>((v[c] + half) >> kWeightBits);
  o[C] = 255;
}

/// Fixed point (kFracBits, rounded) of a sample position minus the half-pixel, or false when it
/// is too far out for the integer path.
inline bool fixed_position(double x, i64& X) {
  if (!(std::abs(x) < 1e12)) return false;
  const double d = (x - 0.5) * double(kFrac) + 0.5;
  X = static_cast<i64>(d);  // truncation, then floor
  X -= double(X) > d;
  return true;
}

/// Most footprint taps of the integer path: every tap adds less than 255 * 2^14 to a 32-bit sum.
constexpr int kMaxFixedTaps = 256;

/// Footprint taps of the integer path: offsets from the sample position in fixed point
/// (kFracBits), as x, y pairs, with their bounding box.
struct FixedTaps {
  const std::int32_t* xy = nullptr;
  int n = 0;
  std::int32_t x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;
  float scale = 0.0f;  ///< 1 / (n * 2^kWeightBits): sum of the taps -> 8-bit value
};

/// Writes the na x nb taps of the footprint with axes a, b (box-weighted regular grid, as
/// shade_pixel) to `xy` (2 * na * nb values) and describes them in `t`. False when there are too
/// many taps or they reach too far for the integer path.
inline bool build_fixed_taps(double ax, double ay, double bx, double by, int na, int nb,
                             std::int32_t* xy, FixedTaps& t) {
  if (na * nb > kMaxFixedTaps) return false;
  constexpr double kFar = double(1 << 29);
  if (!(std::abs(ax) + std::abs(bx) < kFar / kFrac && std::abs(ay) + std::abs(by) < kFar / kFrac)) {
    return false;
  }
  auto round = [](double v) {  // half away from zero, as llround
    return static_cast<std::int32_t>(v < 0.0 ? v - 0.5 : v + 0.5);
  };
  t.xy = xy;
  t.n = na * nb;
  const double ua = 1.0 / na, ub = 1.0 / nb;
  const double Ax = ax * double(kFrac), Ay = ay * double(kFrac);
  const double Bx = bx * double(kFrac), By = by * double(kFrac);
  for (int q = 0; q < nb; ++q) {
    const double vb = (q + 0.5) * ub - 0.5;
    const double cx = vb * Bx, cy = vb * By;
    for (int p = 0; p < na; ++p, xy += 2) {
      const double va = (p + 0.5) * ua - 0.5;
      xy[0] = round(va * Ax + cx);
      xy[1] = round(va * Ay + cy);
    }
  }
  // The offsets are rounded affine functions of the grid: their extremes are at its corners.
  const std::int32_t* c[4] = {t.xy, t.xy + 2 * (na - 1), t.xy + 2 * (na * (nb - 1)),
                              t.xy + 2 * (na * nb - 1)};
  t.x_lo = std::min({c[0][0], c[1][0], c[2][0], c[3][0]});
  t.x_hi = std::max({c[0][0], c[1][0], c[2][0], c[3][0]});
  t.y_lo = std::min({c[0][1], c[1][1], c[2][1], c[3][1]});
  t.y_hi = std::max({c[0][1], c[1][1], c[2][1], c[3][1]});
  --t.x_lo, ++t.x_hi, --t.y_lo, ++t.y_hi;  // margin for rounding inside the grid
  t.scale = 1.0f / float(double(t.n) * double(1 << kWeightBits));
  return true;
}

#if defined(__SSE2__)
/// Bilinear sum (value * 2^14) of the RGB quad at p (row stride `stride` bytes) with fractions
/// fx, fy, as 32-bit lanes R, G, B, (junk): interpolated down the columns in 16 bits (at most
/// 255 * 128), then across. Same integers as bilinear_u8_fixed; reads one byte past each pixel.
inline __m128i bilinear_rgb_tap(const std::uint8_t* p, i64 stride, std::uint32_t fx,
                                std::uint32_t fy) {
  auto load = [](const std::uint8_t* q) {
    std::int32_t v;
    std::memcpy(&v, q, 4);
    return _mm_cvtsi32_si128(v);
  };
  const __m128i zero = _mm_setzero_si128();
  // 16-bit lanes r0 r1 g0 g1 b0 b1 . . for the upper and the lower row.
  const __m128i top = _mm_unpacklo_epi8(_mm_unpacklo_epi8(load(p), load(p + 3)), zero);
  const __m128i bot =
      _mm_unpacklo_epi8(_mm_unpacklo_epi8(load(p + stride), load(p + stride + 3)), zero);
  const __m128i col = _mm_add_epi16(
      _mm_slli_epi16(top, kFracBits),
      _mm_mullo_epi16(_mm_sub_epi16(bot, top), _mm_set1_epi16(static_cast<short>(fy))));
  return _mm_madd_epi16(col, _mm_set1_epi32(static_cast<int>((fx << 16) | (kFrac - fx))));
}

/// Stores R, G, B lanes scaled by `scale` (rounded) and an opaque alpha.
inline void store_rgb_scaled(__m128i acc, __m128 scale, std::uint8_t* o) {
  __m128i v = _mm_cvtps_epi32(_mm_mul_ps(_mm_cvtepi32_ps(acc), scale));
  v = _mm_packus_epi16(_mm_packs_epi32(v, v), v);
  const std::uint32_t rgba = std::uint32_t(_mm_cvtsi128_si32(v)) | 0xff000000u;
  std::memcpy(o, &rgba, 4);  // little-endian: R, G, B, A
}
#endif

/// The footprint supersampled on the integer path (8-bit opaque, bilinear taps, box weights) at
/// fixed-point X = x - 0.5, Y = y - 0.5 (kFracBits).
template <int C>
inline void supersample_u8(const Source<std::uint8_t, C>& s, i64 X, i64 Y, const FixedTaps& taps,
                           std::uint8_t* o) {
#if defined(__SSE2__)
  if constexpr (C == 3) {
    // Every tap's quad inside the image, with a row below the lower one (the 4-byte loads).
    if (X + taps.x_lo >= 0 && Y + taps.y_lo >= 0 && X + taps.x_hi < (s.w - 1) * i64{kFrac} &&
        Y + taps.y_hi < (s.h - 2) * i64{kFrac}) {
      const i64 stride = s.w * 3;
      __m128i acc = _mm_setzero_si128();
      const std::int32_t* d = taps.xy;
      for (int k = 0; k < taps.n; ++k, d += 2) {
        const i64 tx = X + d[0], ty = Y + d[1];
        const std::uint8_t* p = s.px + (ty >> kFracBits) * stride + (tx >> kFracBits) * 3;
        acc = _mm_add_epi32(acc, bilinear_rgb_tap(p, stride, std::uint32_t(tx) & (kFrac - 1),
                                                  std::uint32_t(ty) & (kFrac - 1)));
      }
      store_rgb_scaled(acc, _mm_set1_ps(taps.scale), o);
      return;
    }
  }
#endif
  std::uint32_t acc[C] = {};
  for (int k = 0; k < taps.n; ++k) {
    std::uint32_t v[C];
    bilinear_u8_fixed<C>(s, X + taps.xy[2 * k], Y + taps.xy[2 * k + 1], v);
    for (int c = 0; c < C; ++c) acc[c] += v[c];
  }
  const std::uint32_t n = std::uint32_t(taps.n) << kWeightBits;  // sums stay below 2^31
  for (int c = 0; c < C; ++c) o[c] = static_cast<std::uint8_t>((acc[c] + n / 2) / n);
  o[C] = 255;
}

/// A span of an affine source position on the integer path (8-bit opaque, bilinear taps): one
/// tap per pixel without `taps`, else the footprint. False when the span is too far out.
template <int C>
inline bool bilinear_u8_span(const Source<std::uint8_t, C>& s, double x, double y, double ax,
                             double ay, i64 n, const FixedTaps* taps, std::uint8_t* o) {
  constexpr double kOne = 4294967296.0;  // 32 fractional bits while stepping
  const double xe = x + double(n) * ax, ye = y + double(n) * ay;
  constexpr double kLimit = 1e9;
  if (!(std::abs(x) < kLimit && std::abs(y) < kLimit && std::abs(xe) < kLimit &&
        std::abs(ye) < kLimit)) {
    return false;
  }
  // 32 fractional bits while stepping; rounded to kFracBits by adding half a unit, then shifting.
  constexpr int shift = 32 - kFracBits;
  auto round = [](double v) {  // half away from zero, as llround, without a library call
    return static_cast<i64>(v < 0.0 ? v - 0.5 : v + 0.5);
  };
  i64 X = round((x - 0.5) * kOne) + (i64{1} << (shift - 1));
  i64 Y = round((y - 0.5) * kOne) + (i64{1} << (shift - 1));
  const i64 DX = round(ax * kOne), DY = round(ay * kOne);
  if (taps) {
    for (i64 i = 0; i < n; ++i, X += DX, Y += DY, o += C + 1) {
      supersample_u8<C>(s, X >> shift, Y >> shift, *taps, o);
    }
  } else {
    for (i64 i = 0; i < n; ++i, X += DX, Y += DY, o += C + 1) {
      bilinear_u8<C>(s, X >> shift, Y >> shift, o);
    }
  }
  return true;
}

#if defined(__SSE2__)
// SSE2 path for 8-bit images with alpha (grey + alpha, RGBA) and bilinear taps. Every tap is
// premultiplied exactly in integers (colour * alpha, alpha * 255), weighted in float, the
// footprint accumulated, and the sum unpremultiplied once per output pixel, as the float path
// does (shade_pixel with LinearKernel): the two agree up to rounding. Positions have 32
// fractional bits, not the opaque path's 7: unpremultiplying divides by the interpolated alpha,
// which makes the colour of a mostly transparent pixel very sensitive to a position error (a
// 1/256-pixel shift between alphas 255 and 1 moves the colour by about 127 levels).
constexpr int kAlphaFracBits = 32;
constexpr double kAlphaOne = 4294967296.0;  // 2^kAlphaFracBits
constexpr i64 kAlphaFracMask = (i64{1} << kAlphaFracBits) - 1;
/// Fractions within kSnap of a pixel centre, in fixed point (as tap_origin).
constexpr i64 kAlphaSnapLo = static_cast<i64>(kSnap * kAlphaOne);
constexpr i64 kAlphaSnapHi = (i64{1} << kAlphaFracBits) - kAlphaSnapLo;
/// Largest |position| (source pixels) of the path: the fixed point stays far from overflow.
constexpr double kAlphaLimit = 1e9;

/// Fixed point (kAlphaFracBits) of x - 0.5; |x| < kAlphaLimit. Truncation: at most 2^-32 off.
inline i64 alpha_fixed(double x) {
  return static_cast<i64>((x - 0.5) * kAlphaOne);
}

/// Snaps a fraction within kSnap of a pixel centre onto it, as tap_origin.
inline i64 alpha_snap(i64 X) {
  const i64 f = X & kAlphaFracMask;
  if (f < kAlphaSnapLo) return X - f;
  if (f > kAlphaSnapHi) return X - f + (i64{1} << kAlphaFracBits);
  return X;
}

/// Premultiplies the 16-bit lanes of two pixels in one register: colour * alpha, alpha * 255.
template <int C>
inline __m128i premultiply_u16(__m128i v) {
  __m128i a;
  if constexpr (C == 4) {  // r0 g0 b0 a0 r1 g1 b1 a1
    a = _mm_shufflehi_epi16(_mm_shufflelo_epi16(v, _MM_SHUFFLE(3, 3, 3, 3)),
                            _MM_SHUFFLE(3, 3, 3, 3));
    a = _mm_or_si128(_mm_and_si128(a, _mm_set_epi16(0, -1, -1, -1, 0, -1, -1, -1)),
                     _mm_set_epi16(255, 0, 0, 0, 255, 0, 0, 0));
  } else {  // g0 a0 g1 a1 g2 a2 g3 a3
    a = _mm_shufflehi_epi16(_mm_shufflelo_epi16(v, _MM_SHUFFLE(3, 3, 1, 1)),
                            _MM_SHUFFLE(3, 3, 1, 1));
    a = _mm_or_si128(_mm_and_si128(a, _mm_set_epi16(0, -1, 0, -1, 0, -1, 0, -1)),
                     _mm_set_epi16(255, 0, 255, 0, 255, 0, 255, 0));
  }
  return _mm_mullo_epi16(v, a);  // at most 255 * 255: exact as unsigned 16 bits
}

/// The weighted premultiplied bilinear tap at fixed-point X = x - 0.5, Y = y - 0.5 (snapped).
/// RGBA: lanes R, G, B, A. Grey + alpha: lanes G, A of the left and of the right column, added
/// by store_alpha_u8. Units: colour * alpha and alpha * 255 (8-bit values). Clamp = false: the
/// quad is known to be inside the image.
template <int C, bool Clamp = true>
inline __m128 bilinear_alpha_tap(const Source<std::uint8_t, C>& s, i64 X, i64 Y) {
  const i64 xi = X >> kAlphaFracBits, yi = Y >> kAlphaFracBits;  // arithmetic shift: floor
  const float tx = float(X & kAlphaFracMask) * float(1.0 / kAlphaOne);
  const float ty = float(Y & kAlphaFracMask) * float(1.0 / kAlphaOne);
  const std::uint8_t *p00, *p01, *p10, *p11;
  if (!Clamp || (xi >= 0 && yi >= 0 && xi + 1 < s.w && yi + 1 < s.h)) {
    p00 = s.px + (yi * s.w + xi) * C;
    p01 = p00 + C;
    p10 = p00 + s.w * C;
    p11 = p10 + C;
  } else {
    const i64 x0 = s.cx(xi), x1 = s.cx(xi + 1), y0 = s.cy(yi), y1 = s.cy(yi + 1);
    p00 = s.at(x0, y0);
    p01 = s.at(x1, y0);
    p10 = s.at(x0, y1);
    p11 = s.at(x1, y1);
  }
  auto load = [](const std::uint8_t* p) {
    std::int32_t q;
    std::memcpy(&q, p, 4);
    return _mm_cvtsi32_si128(q);
  };
  const __m128i zero = _mm_setzero_si128();
  const float wx0 = 1.0f - tx, wy0 = 1.0f - ty;
  if constexpr (C == 4) {
    const __m128i top =
        premultiply_u16<4>(_mm_unpacklo_epi8(_mm_unpacklo_epi32(load(p00), load(p01)), zero));
    const __m128i bot =
        premultiply_u16<4>(_mm_unpacklo_epi8(_mm_unpacklo_epi32(load(p10), load(p11)), zero));
    const __m128 q00 = _mm_cvtepi32_ps(_mm_unpacklo_epi16(top, zero));
    const __m128 q01 = _mm_cvtepi32_ps(_mm_unpackhi_epi16(top, zero));
    const __m128 q10 = _mm_cvtepi32_ps(_mm_unpacklo_epi16(bot, zero));
    const __m128 q11 = _mm_cvtepi32_ps(_mm_unpackhi_epi16(bot, zero));
    const __m128 a =
        _mm_add_ps(_mm_mul_ps(_mm_set1_ps(wx0), q00), _mm_mul_ps(_mm_set1_ps(tx), q01));
    const __m128 b =
        _mm_add_ps(_mm_mul_ps(_mm_set1_ps(wx0), q10), _mm_mul_ps(_mm_set1_ps(tx), q11));
    return _mm_add_ps(_mm_mul_ps(_mm_set1_ps(wy0), a), _mm_mul_ps(_mm_set1_ps(ty), b));
  } else {
    std::uint16_t q0, q1, q2, q3;
    std::memcpy(&q0, p00, 2);
    std::memcpy(&q1, p01, 2);
    std::memcpy(&q2, p10, 2);
    std::memcpy(&q3, p11, 2);
    const __m128i v = premultiply_u16<2>(_mm_unpacklo_epi8(
        _mm_set_epi16(0, 0, 0, 0, short(q3), short(q2), short(q1), short(q0)), zero));
    // Lanes 0..3: G, A of p00, p01; 4..7: of p10, p11.
    const __m128 top = _mm_cvtepi32_ps(_mm_unpacklo_epi16(v, zero));
    const __m128 bot = _mm_cvtepi32_ps(_mm_unpackhi_epi16(v, zero));
    const __m128 wx = _mm_set_ps(tx, tx, wx0, wx0);
    return _mm_mul_ps(
        wx, _mm_add_ps(_mm_mul_ps(_mm_set1_ps(wy0), top), _mm_mul_ps(_mm_set1_ps(ty), bot)));
  }
}

/// Stores an accumulated premultiplied footprint of n taps unpremultiplied, as Source::store
/// (zero alpha: transparent black).
template <int C>
inline void store_alpha_u8(__m128 acc, int n, std::uint8_t* o) {
  if constexpr (C == 4) {
    const float a = _mm_cvtss_f32(_mm_shuffle_ps(acc, acc, _MM_SHUFFLE(3, 3, 3, 3)));
    if (!(a > 0.0f)) {
      std::memset(o, 0, 4);
      return;
    }
    // colour * alpha / (alpha * 255) * 255 -> 8-bit colour; alpha * 255 / (255 n) -> 8-bit alpha.
    const float inv = 255.0f / a;
    __m128 v = _mm_mul_ps(acc, _mm_set_ps(1.0f / float(255 * n), inv, inv, inv));
    v = _mm_min_ps(_mm_max_ps(v, _mm_setzero_ps()), _mm_set1_ps(255.0f));
    __m128i q = _mm_cvttps_epi32(_mm_add_ps(v, _mm_set1_ps(0.5f)));
    q = _mm_packus_epi16(_mm_packs_epi32(q, q), q);
    const std::int32_t rgba = _mm_cvtsi128_si32(q);
    std::memcpy(o, &rgba, 4);
  } else {
    acc = _mm_add_ps(acc, _mm_movehl_ps(acc, acc));  // lanes G, A
    alignas(16) float v[4];
    _mm_store_ps(v, acc);
    const float a = v[1];
    if (!(a > 0.0f)) {
      o[0] = o[1] = 0;
      return;
    }
    v[0] *= 255.0f / a;
    v[1] = a / float(255 * n);
    for (int c = 0; c < 2; ++c) {
      o[c] = static_cast<std::uint8_t>(std::min(std::max(v[c], 0.0f), 255.0f) + 0.5f);
    }
  }
}

/// One output pixel of one bilinear tap at fixed-point X, Y (unsnapped).
template <int C>
inline void alpha_pixel_u8(const Source<std::uint8_t, C>& s, i64 X, i64 Y, std::uint8_t* o) {
  X = alpha_snap(X);
  Y = alpha_snap(Y);
  if (((X | Y) & kAlphaFracMask) == 0) {  // on a pixel centre: exact copy
    Source<std::uint8_t, C>::copy(s.at(s.cx(X >> kAlphaFracBits), s.cy(Y >> kAlphaFracBits)), o);
    return;
  }
  store_alpha_u8<C>(bilinear_alpha_tap<C>(s, X, Y), 1, o);
}

/// Footprint taps of the alpha path: offsets from the sample position in fixed point
/// (kAlphaFracBits), as x, y pairs, on the grid of shade_pixel.
inline void build_alpha_taps(double ax, double ay, double bx, double by, int na, int nb, i64* xy) {
  auto round = [](double v) {  // half away from zero, as llround, without a library call
    return static_cast<i64>(v < 0.0 ? v - 0.5 : v + 0.5);
  };
  const double ua = 1.0 / na, ub = 1.0 / nb;
  for (int q = 0; q < nb; ++q) {
    const double vb = (q + 0.5) * ub - 0.5;
    for (int p = 0; p < na; ++p, xy += 2) {
      const double va = (p + 0.5) * ua - 0.5;
      xy[0] = round((va * ax + vb * bx) * kAlphaOne);
      xy[1] = round((va * ay + vb * by) * kAlphaOne);
    }
  }
}

/// One supersampled output pixel at fixed-point X, Y with the na x nb taps at offsets xy.
template <int C>
inline void alpha_footprint_u8(const Source<std::uint8_t, C>& s, i64 X, i64 Y, const i64* xy,
                               int na, int nb, std::uint8_t* o) {
  const int n = na * nb;
  // The offsets are rounded affine functions of the grid: their extremes are at its corners.
  const i64* c[4] = {xy, xy + 2 * (na - 1), xy + 2 * (na * (nb - 1)), xy + 2 * (n - 1)};
  const i64 x_lo = std::min({c[0][0], c[1][0], c[2][0], c[3][0]}) - 1;
  const i64 x_hi = std::max({c[0][0], c[1][0], c[2][0], c[3][0]}) + 1;
  const i64 y_lo = std::min({c[0][1], c[1][1], c[2][1], c[3][1]}) - 1;
  const i64 y_hi = std::max({c[0][1], c[1][1], c[2][1], c[3][1]}) + 1;
  __m128 acc = _mm_setzero_ps();
  // Every quad inside the image, also after snapping up a pixel.
  if (X + x_lo >= 0 && Y + y_lo >= 0 && ((X + x_hi) >> kAlphaFracBits) + 2 < s.w &&
      ((Y + y_hi) >> kAlphaFracBits) + 2 < s.h) {
    for (int k = 0; k < n; ++k, xy += 2) {
      acc = _mm_add_ps(
          acc, bilinear_alpha_tap<C, false>(s, alpha_snap(X + xy[0]), alpha_snap(Y + xy[1])));
    }
  } else {
    for (int k = 0; k < n; ++k, xy += 2) {
      acc = _mm_add_ps(acc, bilinear_alpha_tap<C>(s, alpha_snap(X + xy[0]), alpha_snap(Y + xy[1])));
    }
  }
  store_alpha_u8<C>(acc, n, o);
}

/// Whether a footprint of the alpha path stays within its fixed-point range.
inline bool alpha_path_fits(double x, double y, double ax, double ay, double bx, double by) {
  return std::abs(x) + std::abs(ax) + std::abs(bx) < kAlphaLimit &&
         std::abs(y) + std::abs(ay) + std::abs(by) < kAlphaLimit;
}
#endif

void check_source(const char* fn, const Image& source) {
  const std::string f(fn);
  if (source.width <= 0 || source.height <= 0) {
    throw InvalidInput(f + ": empty source image " + std::to_string(source.width) + " x " +
                       std::to_string(source.height));
  }
  if (source.channels < 1 || source.channels > 4) {
    throw InvalidInput(f + ": source has " + std::to_string(source.channels) +
                       " channels; 1 to 4 are supported");
  }
  const std::optional<std::size_t> bytes =
      image_bytes(source.width, source.height, source.channels, source.type);
  if (!bytes) {
    throw InvalidInput(f + ": source of " + std::to_string(source.width) + " x " +
                       std::to_string(source.height) + " pixels is too large (its size overflows)");
  }
  if (source.data.size() != *bytes) {
    throw InvalidInput(f + ": source data holds " + std::to_string(source.data.size()) +
                       " bytes, expected " + std::to_string(*bytes));
  }
}

/// Calls fn.template operator()<T, C>() for the image's type and channel count.
template <class Fn>
void dispatch_pixel(const Image& image, Fn&& fn) {
  auto by_channels = [&](auto tag) {
    using T = decltype(tag);
    switch (image.channels) {
      case 1:
        fn.template operator()<T, 1>();
        break;
      case 2:
        fn.template operator()<T, 2>();
        break;
      case 3:
        fn.template operator()<T, 3>();
        break;
      default:
        fn.template operator()<T, 4>();
        break;
    }
  };
  visit_pixel_type(image.type, by_channels);
}

template <class Fn>
void dispatch_kernel(Interpolation interpolation, Fn&& fn) {
  switch (interpolation) {
    case Interpolation::nearest:
      fn(NearestKernel{});
      break;
    case Interpolation::linear:
      fn(LinearKernel{});
      break;
    case Interpolation::cubic:
      fn(CubicKernel{});
      break;
    case Interpolation::lanczos:
      fn(LanczosKernel{});
      break;
  }
}

int output_channels(int source_channels) {
  return source_channels == 2 || source_channels == 4 ? source_channels : source_channels + 1;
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

Canvas bounding_canvas(const MatXd& deformed) {
  if (deformed.rows() == 0 || deformed.cols() < 2) {
    throw InvalidInput("bounding_canvas: deformed positions must be #V x 2 or #V x 3 with #V > 0");
  }
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  for (Eigen::Index v = 0; v < deformed.rows(); ++v) {
    const double x = deformed(v, 0), y = deformed(v, 1);
    if (!std::isfinite(x) || !std::isfinite(y)) {
      throw InvalidInput("bounding_canvas: position of vertex " + std::to_string(v) +
                         " is not finite");
    }
    // On the rasteriser's grid: a mesh that ends 1e-10 px past a pixel edge (a solver's
    // rounding) covers nothing of the next pixel, so it gets no ring of empty pixels.
    x0 = std::min(x0, snap_to_subpixel(x));
    x1 = std::max(x1, snap_to_subpixel(x));
    y0 = std::min(y0, snap_to_subpixel(y));
    y1 = std::max(y1, snap_to_subpixel(y));
  }
  Canvas c;
  c.origin_x = std::floor(x0);
  c.origin_y = std::floor(y0);
  c.width = std::max<i64>(1, static_cast<i64>(std::ceil(x1) - c.origin_x));
  c.height = std::max<i64>(1, static_cast<i64>(std::ceil(y1) - c.origin_y));
  return c;
}

namespace {

/// Gives `out` the shape (reusing its storage when it already has that many bytes).
void reshape(Image& out, std::int64_t w, std::int64_t h, int channels, PixelType type) {
  out.width = w;
  out.height = h;
  out.channels = channels;
  out.type = type;
  // The canvas is at most 2^21 pixels on a side (check_canvas) and a map matches its source:
  // the size cannot overflow, but is checked like every size (core/storage.h).
  const std::optional<std::size_t> bytes = image_bytes(w, h, channels, type);
  if (!bytes) throw InvalidInput("resample: output size overflows");
  reserve_storage(out.data, *bytes);
  out.data.resize(*bytes);
}

}  // namespace

Image warp_image(const Image& source, const MatXd& source_pos, const MatXd& deformed_pos,
                 const MatXi& F, const Canvas& canvas, const ResampleOptions& options) {
  Image out;
  warp_image_into(source, source_pos, deformed_pos, F, canvas, options, out);
  return out;
}

void warp_image_into(const Image& source, const MatXd& source_pos, const MatXd& deformed_pos,
                     const MatXi& F, const Canvas& canvas, const ResampleOptions& options,
                     Image& out) {
  constexpr const char* fn = "warp_image";
  options.validate();
  check_source(fn, source);
  if (&out == &source) throw InvalidInput("warp_image: the output cannot be the source");
  const MeshInput mesh{source_pos, deformed_pos, F};
  check_mesh(fn, mesh);
  check_canvas(fn, canvas);
  const int threads = resolve_threads(options.threads, fn);
  const bool aa = options.antialias && options.interpolation != Interpolation::nearest;
  const std::vector<RasterTri> tris = setup_faces(fn, mesh, canvas, aa);
  Outline outline;
  if (options.coverage_alpha) outline = trace_outline(mesh, canvas, aa);
  reshape(out, canvas.width, canvas.height, output_channels(source.channels), source.type);
  dispatch_pixel(source, WarpShader{source, tris, canvas, options.interpolation, threads,
                                    outline.empty() ? nullptr : &outline, out});
}

WarpMap rasterize_warp_map(const MatXd& source_pos, const MatXd& deformed_pos, const MatXi& F,
                           const Canvas& canvas, std::int64_t source_width,
                           std::int64_t source_height, int threads) {
  constexpr const char* fn = "rasterize_warp_map";
  const MeshInput mesh{source_pos, deformed_pos, F};
  check_mesh(fn, mesh);
  check_canvas(fn, canvas);
  if (source_width <= 0 || source_height <= 0) {
    throw InvalidInput(std::string(fn) + ": empty source size " + std::to_string(source_width) +
                       " x " + std::to_string(source_height));
  }
  const int n = resolve_threads(threads, fn);
  const std::vector<RasterTri> tris = setup_faces(fn, mesh, canvas, false);
  WarpMap map;
  map.width = canvas.width;
  map.height = canvas.height;
  map.source_width = source_width;
  map.source_height = source_height;
  const std::size_t floats = checked_product({canvas.width, canvas.height, 2}).value();
  reserve_storage(map.xy, floats);
  map.xy.assign(floats, std::numeric_limits<float>::quiet_NaN());
  float* xy = map.xy.data();
  rasterize(
      tris, canvas, n, [](i64, i64) {},
      [&](const RasterTri& t, i64 j, i64 i0, i64 i1) {
        float* o = xy + (j * canvas.width + i0) * 2;
        const double rx = t.ox + double(j) * t.bx, ry = t.oy + double(j) * t.by;
        for (i64 i = i0; i < i1; ++i, o += 2) {
          o[0] = static_cast<float>(rx + double(i) * t.ax);
          o[1] = static_cast<float>(ry + double(i) * t.ay);
        }
      });
  return map;
}

std::vector<std::uint8_t> coverage_count(const MatXd& deformed_pos, const MatXi& F,
                                         const Canvas& canvas, int threads) {
  constexpr const char* fn = "coverage_count";
  const MeshInput mesh{deformed_pos, deformed_pos, F};
  check_mesh(fn, mesh);
  check_canvas(fn, canvas);
  const int n = resolve_threads(threads, fn);
  const std::vector<RasterTri> tris = setup_faces(fn, mesh, canvas, false);
  std::vector<std::uint8_t> count;
  const std::size_t pixels = checked_product({canvas.width, canvas.height}).value();
  reserve_storage(count, pixels);
  count.resize(pixels);
  rasterize(
      tris, canvas, n, [](i64, i64) {},
      [&](const RasterTri&, i64 j, i64 i0, i64 i1) {
        std::uint8_t* c = count.data() + j * canvas.width;
        for (i64 i = i0; i < i1; ++i) c[i] = c[i] == 255 ? 255 : c[i] + 1;
      });
  return count;
}

Image apply_warp_map(const Image& source, const WarpMap& map, const ResampleOptions& options) {
  Image out;
  apply_warp_map_into(source, map, options, out);
  return out;
}

void apply_warp_map_into(const Image& source, const WarpMap& map, const ResampleOptions& options,
                         Image& out) {
  constexpr const char* fn = "apply_warp_map";
  options.validate();
  check_source(fn, source);
  if (&out == &source) throw InvalidInput("apply_warp_map: the output cannot be the source");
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
  reshape(out, map.width, map.height, output_channels(source.channels), source.type);
  dispatch_pixel(source, MapShader{source, map, options, threads, out});
}

}  // namespace framefield
