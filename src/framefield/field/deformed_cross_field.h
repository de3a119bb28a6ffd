#pragma once
/// \file deformed_cross_field.h
/// The cross field of a deformed mesh (paper §7): after the frame-driven deformation the
/// frame field is nearly a cross field; its nearest cross per face is smoothed on the
/// deformed mesh with the constrained faces kept, so that new singularities appear where
/// the deformed surface needs them (DESIGN §5: smoothing on the original mesh instead gives
/// 27 flipped parametrisation triangles on bumpy_cube instead of 7). The output is what the
/// integer-grid parametrisation takes: one unit tangent direction per deformed face.
/// See docs/frame_field_interpolation.md.

#include <vector>

#include "framefield/core/frame_field.h"
#include "framefield/core/tri_mesh.h"
#include "framefield/field/frame_field_interpolation.h"
#include "framefield/field/singularities.h"

namespace framefield {

struct DeformedCrossOptions {
  FaceWeights weights = FaceWeights::geometric;  ///< edge weights of the smoothness energy
  /// Checks `weights` is a FaceWeights value (deformed_cross_field calls it first).
  /// \throw InvalidOption naming the field.
  void validate() const;
};

struct DeformedCrossField {
  VecXd nearest;    ///< #F nearest cross angle of each deformed frame (deformed face bases)
  VecXd theta;      ///< #F smoothed cross angle in [0, pi/2); = nearest on constrained faces
  MatXd direction;  ///< #F x 3 unit world tangent vector along theta (one of the 4 cross arms)
  Singularities singularities;  ///< of theta on the deformed mesh
};

/// Nearest cross per face, then the smooth 4-RoSy field with those crosses as hard
/// constraints on `constrained_faces` (smooth_cross_field on the deformed mesh).
///
/// The nearest cross of a frame A = W R(theta) (W SPD, det A > 0) is R(theta), the
/// rotation of its polar decomposition, i.e. FrameField::theta; a frame carried by a
/// flipped triangle (det < 0) must be split before (deform's deformed_frame_field does,
/// with the nearest proper rotation). With no constrained face the smoothest field of the
/// deformed mesh is returned.
/// \param deformed the deformed mesh (same connectivity as the rest mesh); its bases are
///   the ones `deformed_field` is expressed in.
/// \param deformed_field #F frames on the deformed mesh (DeformedField::frames).
/// \param constrained_faces faces whose nearest cross is kept (unique ids).
/// \throw InvalidInput on a field of the wrong size, a non-finite angle or tensor, a
///   non-SPD tensor, or a bad or repeated face id (naming the first); SolverError.
DeformedCrossField deformed_cross_field(const TriMesh& deformed, const FrameField& deformed_field,
                                        const std::vector<int>& constrained_faces,
                                        const DeformedCrossOptions& options = {});

}  // namespace framefield
