#pragma once
/// \file deformed_hatch.h
/// The hatching of a deformed frame field (paper §4, §6): the deformation moves the
/// mesh, the frame field is carried along (J_t f_t, deformed_frame_field of
/// deform/frame_deformer.h) and drawn on the moved mesh, where a good deformation has
/// turned it into a cross field (square cells of even size). The second picture of
/// framewarp --hatch (over the warped image) and of framequad --hatch (the deformed
/// surface) are drawn by these functions; the first (the input field on the rest
/// mesh) is a plain hatch_image or render_hatched_mesh.

#include "framefield/core/frame_field.h"
#include "framefield/core/image.h"
#include "framefield/core/tri_mesh.h"
#include "framefield/render/hatch.h"
#include "framefield/render/hatch_render.h"

namespace framefield {

/// A mesh moved to deformed positions, with the frame field carried along.
struct MovedFrameField {
  TriMesh mesh;       ///< the rest connectivity at the deformed positions, geometry recomputed
  FrameField frames;  ///< J_t f_t on the faces of `mesh` (in its face bases)
};

/// Moves `rest` to `V_deformed - shift` (every row), recomputes its geometry and carries
/// `field` to it.
/// \param rest the mesh `field` lives on.
/// \param V_deformed #V x 3 positions of a deformation of `rest` (mesh units; pixels for
///   an image mesh).
/// \param field #F frames on `rest` (its face bases).
/// \param shift subtracted from every deformed position, e.g. the origin of the canvas
///   the moved mesh is drawn on.
/// \throw InvalidInput if V_deformed is not #V x 3 or not finite, if a moved face is
///   degenerate (the message names "deformed mesh" and the face), or as
///   deformed_frame_field (field sizes, non-SPD tensors).
MovedFrameField move_frame_field(const TriMesh& rest, const MatXd& V_deformed,
                                 const FrameField& field, const Vec3& shift = Vec3::Zero());

/// The deformed surface with the carried field hatched on it: render_hatched_mesh of
/// move_frame_field(rest, V_deformed, field). framequad's `_deformed` picture.
/// \return an RGB u8 image of options.width x options.width pixels.
/// \throw InvalidInput as move_frame_field and render_hatched_mesh.
Image render_hatched_deformation(const TriMesh& rest, const MatXd& V_deformed,
                                 const FrameField& field, const HatchRenderOptions& options = {});

/// The carried field hatched over the warped image: hatch_image of `warped` with the
/// moved planar mesh, its pixel frame placed so that output pixel (0, 0) is at `origin`
/// of the deformed positions (the warp's canvas origin). framewarp's `_warped` picture.
/// \param rest a planar mesh in the source's pixel frame (x right, y down, z = 0).
/// \return an image of the size of `warped` (see hatch_image).
/// \throw InvalidInput as move_frame_field and hatch_image.
Image hatch_deformed_image(const Image& warped, const TriMesh& rest, const MatXd& V_deformed,
                           const FrameField& field, const Vec2& origin,
                           const HatchOptions& options = {});

}  // namespace framefield
