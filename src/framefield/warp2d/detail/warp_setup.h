#pragma once
/// \file warp_setup.h
/// Internal to warp2d (not installed, not for callers of the library): the checks at the entry
/// of the resampling functions of resample.h, and the setup of every face of a deformed image
/// mesh for the shared triangle rasteriser (core/triangle_raster.h): its fixed-point triangle,
/// the affine map output pixel -> source position and its footprint taps.

#include <array>
#include <cstdint>
#include <vector>

#include "framefield/core/image.h"
#include "framefield/core/triangle_raster.h"
#include "framefield/core/types.h"
#include "framefield/warp2d/resample.h"

namespace framefield {
namespace detail {

using i64 = std::int64_t;

constexpr i64 kBandRows = 16;  ///< output rows per band (the unit of work of a thread)
constexpr int kMaxTapsPerAxis = 64;

/// The affine map of a face from output pixels to source positions, and its footprint.
struct FaceMap {
  double ox = 0, oy = 0;                  ///< source position of the centre of pixel (0, 0)
  double ax = 0, ay = 0, bx = 0, by = 0;  ///< source step per output pixel along x and along y
  int taps_a = 1, taps_b = 1;             ///< footprint taps along the output x and y axes
};

/// A face ready for scan conversion (canvas-relative) with its map.
struct RasterTri : FaceMap, raster::Triangle {};

/// The mesh of a warp: #V x 2 (or x 3) source and deformed positions (pixels), #F x 3 faces.
struct MeshInput {
  const MatXd& source_pos;
  const MatXd& deformed_pos;
  const MatXi& F;
};

/// Taps along one footprint axis of squared length `len2` (source pixels^2): ceil(length), so
/// taps are at most one source pixel apart; 1 when the axis is not shrunk (or !antialias).
inline int footprint_taps(double len2, bool antialias) {
  constexpr double one = (1.0 + 1e-3) * (1.0 + 1e-3);
  if (!antialias || !(len2 > one)) return 1;
  const double e = std::sqrt(len2) - 1e-3;  // > 1
  if (!(e < kMaxTapsPerAxis)) return kMaxTapsPerAxis;
  const int n = static_cast<int>(e);  // ceil(e) without a library call
  return double(n) < e ? n + 1 : n;
}

/// `threads` with 0 resolved to all cores. \throw InvalidInput (naming fn) if threads < 0.
int resolve_threads(int threads, const char* fn);

/// \throw InvalidInput (naming fn, the array and the first bad vertex or face) on shapes,
///   non-finite positions or vertex indices out of range.
void check_mesh(const char* fn, const MeshInput& m);

/// \throw InvalidInput (naming fn) on an empty canvas, one over 2^21 pixels on a side, or a
///   non-finite origin.
void check_canvas(const char* fn, const Canvas& canvas);

/// \throw InvalidInput (naming fn) on an empty source, 0 or more than 4 channels, a size that
///   overflows, or data that does not match the size.
void check_source(const char* fn, const Image& source);

/// Output channels for a source's: alpha added where there is none.
inline int output_channels(int source_channels) {
  return source_channels == 2 || source_channels == 4 ? source_channels : source_channels + 1;
}

/// Gives `out` the shape (reusing its storage when it already has that many bytes).
/// \throw InvalidInput if the size overflows.
void reshape_output(Image& out, i64 w, i64 h, int channels, PixelType type);

/// The map of the face with vertices v at canvas-relative deformed positions (dx, dy): source
/// position s = s0 + A (d - d0), A = S D^-1. False when the face is degenerate or its map is
/// not finite.
bool face_map(const MeshInput& m, const std::array<int, 3>& v, const std::array<double, 3>& dx,
              const std::array<double, 3>& dy, bool antialias, FaceMap& r);

/// Sets up every face that can cover a pixel centre of the canvas, in face order.
/// \throw InvalidInput (naming fn and the face) for a face that reaches the canvas and lies
///   more than 2^21 pixels from its origin.
std::vector<RasterTri> setup_faces(const char* fn, const MeshInput& m, const Canvas& canvas,
                                   bool antialias);

/// raster::rasterize over the canvas in bands of kBandRows rows.
template <class BeginBand, class Shade, class EndBand>
void rasterize(const std::vector<RasterTri>& tris, const Canvas& canvas, int threads,
               BeginBand&& begin_band, Shade&& shade, EndBand&& end_band) {
  raster::rasterize(tris, canvas.width, canvas.height, kBandRows, threads, begin_band, shade,
                    end_band);
}

template <class BeginBand, class Shade>
void rasterize(const std::vector<RasterTri>& tris, const Canvas& canvas, int threads,
               BeginBand&& begin_band, Shade&& shade) {
  rasterize(tris, canvas, threads, begin_band, shade, [](i64, i64) {});
}

}  // namespace detail
}  // namespace framefield
