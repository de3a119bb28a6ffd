#pragma once
/// \file hatch.h
/// Cross-hatching pictures of a frame field (paper §4): two hatchings along the
/// two frame directions, the spacing of each family given by the length of the
/// other frame vector (its part normal to the lines); a thick black layer and a thin
/// light-blue layer at 0.2x the spacing.

#include <array>
#include <cstdint>

#include "framefield/core/frame_field.h"
#include "framefield/core/image.h"
#include "framefield/core/tri_mesh.h"

namespace framefield {

/// How a hatching family is drawn.
/// Lines are exact and seamless on constant (integrable) fields, e.g. a deformed
/// field that became a cross field; on fields that turn or change spacing their seams
/// show as bunched and broken lines, which strokes hide.
enum class HatchStyle {
  lines,   ///< continuous anti-aliased iso-lines of the hatch coordinates
  strokes  ///< a blue-noise texture of short strokes (dart throwing), which hides seams
};

struct HatchOptions {
  double spacing = 16.0;     ///< pixels between lines of the coarse layer for a unit frame
  double fine_ratio = 0.2;   ///< spacing of the light-blue layer relative to the coarse one
  double thick_width = 1.6;  ///< pixels
  double thin_width = 0.8;   ///< pixels
  bool draw_fine = true;
  HatchStyle style = HatchStyle::strokes;
  std::array<std::uint8_t, 3> thick_color{0, 0, 0};      ///< RGB of the coarse layer
  std::array<std::uint8_t, 3> thin_color{90, 160, 230};  ///< RGB of the fine layer
  double stroke_length = 1.5;  ///< strokes style: mean stroke length in units of the spacing
  unsigned seed = 1;           ///< strokes style: seed of the dart throwing
  int threads = 0;             ///< hatch_image: threads shading bands of rows (0: all cores)

  /// Checks the ranges: spacing, thick_width and thin_width finite and > 0, fine_ratio in
  /// (0, 1], stroke_length in (0, 8], threads >= 0, style a HatchStyle (hatch_image and
  /// HatchShader call it at entry, the command lines after parsing their flags).
  /// \throw InvalidOption naming the first field out of range.
  void validate() const;
};

/// Draws the hatching of `field` over `background`.
///
/// `mesh` is a planar mesh in the background's pixel frame (x right, y down, z = 0,
/// either orientation); `field` lives on its faces (face bases). Inside face t the
/// hatch coordinates are u = (s F_t)^{-1} (x - x_t) with s = options.spacing and
/// F_t = [v w] the face's frame, joined across faces as in hatch_uv.h: the lines
/// along v are s |w_perp| pixels apart and those along w are s |v_perp| apart.
/// Pixels not covered by the mesh keep the background.
///
/// \param background grey, grey + alpha, RGB or RGBA; u8, u16 or f32 (f32 is clamped
///   to [0, 1], NaN reads as 0).
/// \return an RGB u8 image (RGBA u8 if the background has alpha) of the background's size.
/// \throw InvalidInput naming the argument: empty background or a data size that does
///   not match its header, a mesh that is not planar (z != 0), a field whose size is
///   not #F or with a non-finite or non-SPD face; InvalidOption (HatchOptions::validate).
Image hatch_image(const Image& background, const TriMesh& mesh, const FrameField& field,
                  const HatchOptions& options = {});

/// The hatching options for a picture of `width` x `height` pixels, so that the
/// hatching reads the same whatever the resolution once the picture is shown at
/// screen size: the spacing is the picture's diagonal / 45 (16 px on a 600 x 400
/// picture, 52 px on 2048 x 1152) and the line widths grow in proportion (1.6 and
/// 0.8 px at 600 x 400), but never below half of that (spacing 8 px), where the
/// lines would blur into a tone. The other options are the defaults.
/// \throw InvalidInput if a size is not positive.
HatchOptions picture_hatch_options(std::int64_t width, std::int64_t height);

}  // namespace framefield
