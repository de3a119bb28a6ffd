#pragma once
/// \file interpolation_values.h
/// Internal (namespace detail): the two ends of an interpolation that every frame-field
/// interpolator shares (frame_field_interpolation.h): the constraint frames decomposed
/// into the coordinates the three systems solve for, and the solution written back.
/// Derivation: docs/frame_field_interpolation.md.

#include <vector>

#include "framefield/core/frame_field.h"
#include "framefield/core/tri_mesh.h"
#include "framefield/field/frame_field_interpolation.h"
#include "framefield/core/types.h"

namespace framefield::detail {

/// The checks of interpolate_frame_field's `constraints` before their frames: as many
/// frames as faces, at least one, face ids in range and unique. Returns the per-face slot
/// (detail::constraint_slots). \throw InvalidInput naming `fn` and the first bad entry.
std::vector<int> check_constraint_faces(const char* fn, const TriMesh& mesh,
                                        const FrameConstraints& constraints);

/// The constraints in the unknowns of the three systems (paper §5, Lemma 3.1).
struct ConstraintValues {
  Eigen::VectorXcd u;  ///< #C cross: exp(4 i theta)
  VecXd t;             ///< #C tensor trace: (a + c) / sqrt2
  Eigen::VectorXcd z;  ///< #C tensor anisotropy: (a - c) / sqrt2 + i sqrt2 b
};

/// Decomposes frames[i] (the frame on faces[i], as interpolate's `frames`) and sizes
/// `field` to `num_faces`: theta and W of the constrained faces set, W = I elsewhere,
/// theta elsewhere unset.
/// \throw InvalidInput naming `fn`, the frame's index and its face.
ConstraintValues constraint_values(const char* fn, const std::vector<int>& faces,
                                   const std::vector<Mat2>& frames, int num_faces,
                                   FrameField& field);

/// Writes the solved unknowns into `field`: face f gets unknown index[f] (#F, -1: left
/// as it is) of the cross solution x and the tensor solutions t, z.
void store_solution(const std::vector<int>& index, const Eigen::VectorXcd& x, const VecXd& t,
                    const Eigen::VectorXcd& z, FrameField& field);

}  // namespace framefield::detail
