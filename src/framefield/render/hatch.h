#pragma once
/// \file hatch.h
/// Cross-hatching pictures of a frame field (paper §4): two hatchings along the
/// two frame directions, the spacing of each family given by the length of the
/// other frame vector; a thick black layer and a thin light-blue layer at 0.2x.

#include "framefield/core/frame_field.h"
#include "framefield/core/image.h"
#include "framefield/core/tri_mesh.h"

namespace framefield {

struct HatchOptions {
  double spacing = 16.0;        ///< pixels between lines of the coarse layer for a unit frame
  double fine_ratio = 0.2;      ///< spacing of the light-blue layer relative to the coarse one
  double thick_width = 1.6;     ///< pixels
  double thin_width = 0.8;      ///< pixels
  bool draw_fine = true;
};

/// Draws the hatching of `field` over `background` (RGB or RGBA u8 output of the
/// background's size). `mesh` is a planar mesh in the background's pixel frame
/// (x right, y down, z = 0); `field` lives on its faces (face bases).
/// \throw InvalidInput on mismatched sizes.
Image hatch_image(const Image& background, const TriMesh& mesh, const FrameField& field,
                  const HatchOptions& options = {});

}  // namespace framefield
