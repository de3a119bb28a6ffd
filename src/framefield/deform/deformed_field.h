#pragma once
/// \file deformed_field.h
/// The frame field carried to a deformed surface and its nearest cross field (paper
/// §6-7: after the deformation the frames are nearly crosses; docs/deformation.md,
/// "Deformed field"). Included by frame_deformer.h.

#include "framefield/core/frame_field.h"
#include "framefield/core/tri_mesh.h"

namespace framefield {

/// The frame field carried to the deformed mesh (J_t f_t, in the deformed faces'
/// bases) and its nearest cross field (the polar rotation, det < 0 handled: the
/// rotation R maximising tr(R^T J_t f_t), i.e. the nearest proper rotation).
struct DeformedField {
  FrameField frames;  ///< J_t f_t split into cross and tensor, on the deformed mesh
  VecXd cross;        ///< #F nearest cross angle of J_t f_t, radians in [0, pi/2)
};
/// \param deformed the mesh with the deformed positions and the same faces as `rest`.
/// \throw InvalidInput if the faces differ (naming the first), on bad field sizes,
///   non-finite values or non-SPD tensors.
DeformedField deformed_frame_field(const TriMesh& rest, const TriMesh& deformed,
                                   const FrameField& field);

}  // namespace framefield
