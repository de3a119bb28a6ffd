#pragma once
/// \file warp_map.h
/// A dense map from output pixels to source positions: what warp2d/resample.h rasterises from a
/// deformed mesh and applies to images, and what imageio/image_io.h reads and writes (OpenEXR).

#include <cstdint>
#include <vector>

namespace framefield {

/// A map from output pixels to source positions: 2 floats per pixel (x, y in source pixels,
/// centres at integer + 0.5), row-major, width * height * 2 floats; NaN outside the mesh.
struct WarpMap {
  std::int64_t width = 0;
  std::int64_t height = 0;
  std::int64_t source_width = 0;
  std::int64_t source_height = 0;
  std::vector<float> xy;
};

}  // namespace framefield
