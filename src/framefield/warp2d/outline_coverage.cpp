// The outline of a warp and the fraction of every pixel it crosses that the mesh covers
// (detail/outline_coverage.h; derivation in docs/resampling.md, "Outline coverage").

#include "framefield/warp2d/detail/outline_coverage.h"

#include <array>
#include <cmath>
#include <limits>

namespace framefield {
namespace detail {
namespace {

using raster::kMaxCoord;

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

}  // namespace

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

}  // namespace detail
}  // namespace framefield
