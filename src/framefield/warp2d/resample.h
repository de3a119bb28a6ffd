#pragma once
/// \file resample.h
/// Turning a deformed image mesh into an output image: rasterise the mesh into a
/// map from output pixels to source positions (barycentric), then sample the
/// source with a filter whose footprint follows each triangle's Jacobian, in
/// premultiplied alpha, on all cores. How (the rasteriser, the outline coverage, the
/// filters, the 8-bit paths) and the benchmark log: docs/resampling.md.

#include <cstdint>
#include <vector>

#include "framefield/core/image.h"
#include "framefield/core/types.h"
#include "framefield/core/warp_map.h"

namespace framefield {

/// Reconstruction kernel. `nearest` copies the source pixel that contains the position (never
/// filtered: label masks keep their values exactly); `linear` is bilinear; `cubic` is Catmull-Rom;
/// `lanczos` is Lanczos-3. Cubic and Lanczos results are clamped to the range of the four nearest
/// pixels (no overshoot, no ringing halos). Taps outside the source clamp to its edge.
enum class Interpolation { nearest, linear, cubic, lanczos };

struct ResampleOptions {
  Interpolation interpolation = Interpolation::linear;
  /// Filter over the footprint where a region is shrunk: the parallelogram that one output pixel
  /// covers in the source (the inverse Jacobian of its face) is supersampled with
  /// ceil(extent) kernel taps along each of its axes whose extent exceeds one source pixel
  /// (at most 64 per axis), box-weighted. Ignored for `nearest`.
  bool antialias = true;
  /// Antialiased outline (warp_image only; a map holds no outline): a pixel that the outline of
  /// the deformed mesh crosses gets alpha = the exact fraction of its square that the mesh
  /// covers, times the sampled alpha, with its colour unchanged; one whose centre falls just
  /// outside is shaded through the nearest outline face. Label masks through `nearest` keep
  /// their values (only the alpha is fractional). Off: alpha 1 where a face covers the pixel
  /// centre and 0 elsewhere (stair-stepped). Pixels the outline does not cross are shaded as
  /// before, bit for bit.
  bool coverage_alpha = true;
  int threads = 0;  ///< worker threads over bands of output rows, in [0, 1024]; 0: all cores

  /// Checks every value against the range documented above (the library calls it at
  /// entry, the command lines after parsing their flags).
  /// \throw InvalidOption naming the first field out of range.
  void validate() const;
};

/// Placement of the output raster in deformed coordinates: output pixel (i, j)
/// has its centre at (origin_x + i + 0.5, origin_y + j + 0.5).
struct Canvas {
  double origin_x = 0.0;
  double origin_y = 0.0;
  std::int64_t width = 0;
  std::int64_t height = 0;
};

/// The canvas enclosing the deformed positions (pixel-aligned, at least 1 x 1), with the positions
/// rounded to the rasteriser's 1/256 pixel grid first: a mesh of [0, w] x [0, h] that a solver
/// returns 1e-10 px larger still gets the w x h canvas at the origin, not a ring of empty pixels.
/// \param deformed #V x 2 (or x 3) positions, pixels.
/// \throw InvalidInput if empty or not finite.
Canvas bounding_canvas(const MatXd& deformed);

/// Warps `source` by the mesh map source position -> deformed position.
/// Every face covers the output pixels whose centres it contains (top-left fill rule: faces
/// sharing an edge cover each pixel once, no gaps); each pixel samples the source at the
/// barycentric image of its centre, in premultiplied alpha. Along the outline of the mesh (the
/// boundary of its faces, oriented as in the source) alpha is the covered fraction of each pixel
/// (options.coverage_alpha). Works tile by tile (bands of rows): no full-size map is built.
/// \param source_pos #V x 2 (or x 3) positions in the source, pixels.
/// \param deformed_pos #V x 2 (or x 3) positions in the output frame, pixels.
/// \param F #F x 3 faces (either orientation; fold-overs are drawn in face order).
/// \return the source's type with an alpha channel (grey -> grey + alpha, RGB -> RGBA), colour
///   stored unpremultiplied; alpha 0 (and colour 0) outside the mesh, the source's alpha times
///   the coverage along its outline.
/// \throw InvalidInput on sizes, bad indices, non-finite positions, an empty image or canvas, a
///   canvas over 2^21 pixels on a side, or a face reaching 2^21 pixels beyond the canvas origin.
Image warp_image(const Image& source, const MatXd& source_pos, const MatXd& deformed_pos,
                 const MatXi& F, const Canvas& canvas, const ResampleOptions& options = {});

/// The map used by warp_image, for saving and applying to other images (output pixel centre ->
/// barycentric source position). Takes 8 bytes per output pixel.
/// \throw InvalidInput as warp_image, or on an empty source size.
WarpMap rasterize_warp_map(const MatXd& source_pos, const MatXd& deformed_pos, const MatXi& F,
                           const Canvas& canvas, std::int64_t source_width,
                           std::int64_t source_height, int threads = 0);

/// How many faces cover each output pixel centre (width * height, row-major, saturating at 255):
/// 0 is a hole, 1 normal, more a fold-over. Uses the same rasteriser as warp_image.
/// \throw InvalidInput as warp_image.
std::vector<std::uint8_t> coverage_count(const MatXd& deformed_pos, const MatXi& F,
                                         const Canvas& canvas, int threads = 0);

/// Samples `source` through a map (footprints from the map's central differences, one-sided at
/// the mesh border). Output channels and type as warp_image; alpha 0 where the map is NaN.
/// With `nearest` every output pixel is an exact copy of a source pixel (label masks).
/// \throw InvalidInput if the source size differs from the map's source size, or the map's
///   data does not match its size.
Image apply_warp_map(const Image& source, const WarpMap& map, const ResampleOptions& options = {});

}  // namespace framefield
