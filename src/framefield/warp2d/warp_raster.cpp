// The rasteriser's own products: the canvas of a deformed mesh, the warp map (output pixel
// centre -> source position) and the per-pixel face count, all through the shared triangle
// rasteriser (core/triangle_raster.h).

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "framefield/core/error.h"
#include "framefield/core/storage.h"
#include "framefield/core/triangle_raster.h"
#include "framefield/warp2d/detail/warp_setup.h"
#include "framefield/warp2d/resample.h"

namespace framefield {

using namespace detail;  // NOLINT(google-build-using-namespace): this file implements them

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
    x0 = std::min(x0, raster::snap_to_subpixel(x));
    x1 = std::max(x1, raster::snap_to_subpixel(x));
    y0 = std::min(y0, raster::snap_to_subpixel(y));
    y1 = std::max(y1, raster::snap_to_subpixel(y));
  }
  Canvas c;
  c.origin_x = std::floor(x0);
  c.origin_y = std::floor(y0);
  c.width = std::max<i64>(1, static_cast<i64>(std::ceil(x1) - c.origin_x));
  c.height = std::max<i64>(1, static_cast<i64>(std::ceil(y1) - c.origin_y));
  return c;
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

}  // namespace framefield
