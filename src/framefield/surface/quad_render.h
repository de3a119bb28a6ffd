#pragma once
/// \file quad_render.h
/// The picture of framequad --render (issue 8 §6): the quad mesh over the input surface,
/// seen by the camera of the hatching pictures (render/hatch_render.h, make_render_camera),
/// each quad filled with a colour for its area (blue small, red large, on a log scale
/// between the 2nd and 98th percentiles, as in the paper's figures), Lambert-shaded, its
/// edges dark, irregular vertices marked with a red dot. Faces that are not quads are
/// yellow; the surface shows grey where no face covers it. One sample per pixel, a
/// z-buffer; no hatching.

#include "framefield/core/image.h"
#include "framefield/core/tri_mesh.h"
#include "framefield/quad/quad_mesh.h"
#include "framefield/render/hatch_render.h"

namespace framefield {

/// RGB u8, options.width square (camera, light, ambient, background of `options`).
/// \throw InvalidInput on bad options (HatchRenderOptions::validate), an empty or non-finite
///   surface, or a quad mesh naming a vertex out of range.
Image render_quad_mesh(const QuadMesh& quads, const TriMesh& surface,
                       const HatchRenderOptions& options = {});

}  // namespace framefield
