#pragma once
/// \file resample.h
/// Turning a deformed image mesh into an output image: rasterise the mesh into a
/// map from output pixels to source positions (barycentric), then sample the
/// source with a filter whose footprint follows each triangle's Jacobian, in
/// premultiplied alpha, on all cores.

#include <cstdint>
#include <string>
#include <vector>

#include "framefield/core/image.h"
#include "framefield/core/types.h"

namespace framefield {

enum class Interpolation { nearest, linear, cubic, lanczos };

struct ResampleOptions {
  Interpolation interpolation = Interpolation::linear;
  bool antialias = true;  ///< filter over the footprint when a region is shrunk
  int threads = 0;        ///< 0: all cores
};

/// Placement of the output raster in deformed coordinates: output pixel (i, j)
/// has its centre at (origin_x + i + 0.5, origin_y + j + 0.5).
struct Canvas {
  double origin_x = 0.0;
  double origin_y = 0.0;
  std::int64_t width = 0;
  std::int64_t height = 0;
};

/// The canvas enclosing the deformed positions (pixel-aligned, at least 1 x 1).
Canvas bounding_canvas(const MatXd& deformed);

/// A map from output pixels to source positions: 2 floats per pixel, NaN outside.
struct WarpMap {
  std::int64_t width = 0;
  std::int64_t height = 0;
  std::int64_t source_width = 0;
  std::int64_t source_height = 0;
  std::vector<float> xy;
};

/// Warps `source` by the mesh map source position -> deformed position.
/// \param source_pos #V x 2 (or x 3) positions in the source, pixels.
/// \param deformed_pos #V x 2 (or x 3) positions in the output frame, pixels.
/// \param F #F x 3 faces. The output has an alpha channel (grey + alpha or RGBA),
///   the source's type, and is transparent outside the mesh.
/// \throw InvalidInput on sizes, empty image or canvas.
Image warp_image(const Image& source, const MatXd& source_pos, const MatXd& deformed_pos,
                 const MatXi& F, const Canvas& canvas, const ResampleOptions& options = {});

/// The map used by warp_image, for saving and applying to other images.
WarpMap rasterize_warp_map(const MatXd& source_pos, const MatXd& deformed_pos, const MatXi& F,
                           const Canvas& canvas, std::int64_t source_width,
                           std::int64_t source_height, int threads = 0);

/// Samples `source` through a map (footprints from the map's finite differences).
/// \throw InvalidInput if the source size differs from the map's source size.
Image apply_warp_map(const Image& source, const WarpMap& map, const ResampleOptions& options = {});

/// Map files (2-channel float EXR). \throw IoError
void write_warp_map(const std::string& path, const WarpMap& map);
WarpMap read_warp_map(const std::string& path);

}  // namespace framefield
