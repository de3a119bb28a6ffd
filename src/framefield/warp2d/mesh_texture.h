#pragma once
/// \file mesh_texture.h
/// Drawing a planar mesh textured by its texture coordinates (framewarp --texture
/// --render): every file face is triangulated (core/polygon_triangulation.h, in the
/// positions drawn) and rasterised by the warp's resampler (warp2d/resample.h: the
/// shared triangle rasteriser, its filters and its antialiased outline), each corner
/// sampling the texture at its `vt`.
///
/// Conventions: mesh coordinates are x right, y UP (mesh units); the picture is x
/// right, y down (pixels), so a view maps mesh (x, y) to pixel
/// ((x - x0) * scale, (y1 - y) * scale). Texture coordinates (u, v) are OBJ's: v up,
/// (0, 0) the lower-left corner of the texture, so a corner samples the texture at
/// pixel position (u * width, (1 - v) * height); coordinates outside [0, 1] clamp
/// to the texture's edge (no repeat).

#include <cstdint>

#include "framefield/core/image.h"
#include "framefield/warp2d/mesh_warp.h"
#include "framefield/warp2d/resample.h"

namespace framefield {

/// The picture a mesh is drawn into: mesh (x, y) -> pixel ((x - x0) * scale, (y1 - y) * scale).
struct TextureView {
  double x0 = 0.0;    ///< mesh x at the picture's left edge
  double y1 = 0.0;    ///< mesh y at the picture's top edge
  double scale = 1.0;  ///< pixels per mesh unit, > 0
  std::int64_t width = 0, height = 0;  ///< pixels
};

/// Pixels per mesh unit at which `mesh`'s texture shows at its own resolution:
/// sqrt(texture area of the faces in texture pixels / their area in mesh units^2), over
/// the faces' triangulations. A mesh whose `vt` are its positions over its bounding box,
/// normalised, gives the texture's pixel size.
/// \throw InvalidInput as check_texture_coordinates; if a texture size is not positive;
///   if the faces' area or their texture area is zero or not finite (naming mesh.source).
double texel_scale(const PlanarMesh& mesh, std::int64_t texture_width, std::int64_t texture_height);

/// The view enclosing `mesh`'s vertices at `scale` pixels per mesh unit, the picture's
/// corners on whole pixels (at least 1 x 1).
/// \throw InvalidInput if scale is not positive and finite, the mesh is empty or not
///   finite, or the picture would exceed 2^21 pixels on a side (the rasteriser's bound).
TextureView texture_view(const PlanarMesh& mesh, double scale);

/// Checks that every face of `mesh` has a texture coordinate per corner and that every
/// id is in range. \throw InvalidInput naming mesh.source and the first face without
///   them ("the mesh has no texture coordinates (vt)" when there are none at all).
void check_texture_coordinates(const PlanarMesh& mesh);

/// Draws `mesh` (its positions V, its corners' texture coordinates) textured by
/// `texture` into `view`, with options.interpolation and options.antialias as in
/// warp_image (coverage alpha along the mesh's outline and its texture seams).
/// \return the texture's pixel type with an alpha channel (grey -> grey + alpha,
///   RGB -> RGBA), alpha 0 where no face is (holes, outside).
/// \throw InvalidInput as check_texture_coordinates, for an empty texture or view, a
///   face that cannot be triangulated (naming it), and as warp_image.
Image render_textured_mesh(const PlanarMesh& mesh, const Image& texture, const TextureView& view,
                           const ResampleOptions& options = {});

}  // namespace framefield
