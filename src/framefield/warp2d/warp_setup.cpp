// Entry checks of the resampling functions and the per-face setup of a warp (detail/warp_setup.h).

#include "framefield/warp2d/detail/warp_setup.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <thread>

#include "framefield/core/error.h"
#include "framefield/core/storage.h"

namespace framefield {
namespace detail {

using raster::kMaxCoord;

int resolve_threads(int threads, const char* fn) {
  if (threads < 0) {
    throw InvalidInput(std::string(fn) + ": threads must be >= 0, got " + std::to_string(threads));
  }
  if (threads == 0) threads = static_cast<int>(std::thread::hardware_concurrency());
  return std::max(1, threads);
}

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
    bool flipped = false;
    if (!raster::setup_triangle(dx, dy, canvas.height, r, flipped)) continue;
    if (flipped) std::swap(v[1], v[2]);
    if (!face_map(m, v, dx, dy, antialias, r)) continue;
    tris.push_back(r);
  }
  return tris;
}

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

/// Gives `out` the shape (reusing its storage when it already has that many bytes).
void reshape_output(Image& out, i64 w, i64 h, int channels, PixelType type) {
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

}  // namespace detail
}  // namespace framefield
