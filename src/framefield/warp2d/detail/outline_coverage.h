#pragma once
/// \file outline_coverage.h
/// Internal to warp2d: the antialiased outline of a warp (ResampleOptions::coverage_alpha).
/// A pixel crossed by the outline of the deformed mesh gets alpha = the fraction of its square
/// that the mesh covers; every other pixel is fully inside or fully outside, as its centre says,
/// and keeps the plain path. The outline is the boundary chain of the faces oriented positively
/// in the source; its winding number is integrated over each pixel (derivation:
/// docs/resampling.md, "Outline coverage").

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "framefield/warp2d/detail/warp_setup.h"

namespace framefield {
namespace detail {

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

/// The outline cells of the deformed mesh on the canvas (sorted by row, then column), with the
/// map of every outline face (footprints with `antialias` as setup_faces). Edges beyond 4 x 2^21
/// pixels from the canvas add nothing (setup_faces refuses the faces that reach the canvas
/// from there). Positions are not snapped: the coverage is exact up to rounding.
Outline trace_outline(const MeshInput& m, const Canvas& canvas, bool antialias);

}  // namespace detail
}  // namespace framefield
