#pragma once
/// \file frame_field_interpolation_moving.h
/// Interpolating frame constraints whose faces move (paper §5): a viewer dragging a
/// constrained region over one mesh changes the set of constrained faces at every step,
/// which for FrameFieldInterpolator means a new ordering, a new symbolic analysis and a
/// new factorisation. This interpolator keeps one system over every face of the mesh,
/// with one sparsity pattern for all sets of constrained faces: a constrained face is an
/// identity row and column (its value moves to the right-hand side of its neighbours),
/// a free face the row of the energy. Moving the constraints is then a numeric
/// refactorisation on the pattern analysed once; new values on the same faces cost one
/// back-substitution. On a flat connection (any planar mesh) the two complex systems are the
/// real scalar one in a per-face gauge, so a moved set costs one real factorisation for
/// all three. The block of the free faces is exactly FrameFieldInterpolator's
/// system, so the field is the same to rounding (~1e-12); it is not bit-identical
/// (another elimination order), so batch paths use interpolate_frame_field.
/// Derivation and measurements: docs/frame_field_interpolation.md.

#include <memory>
#include <vector>

#include "framefield/field/frame_field_interpolation.h"

namespace framefield {

class MovingFrameFieldInterpolator {
 public:
  /// Orders the faces of `mesh` (AMD on the whole face graph) and analyses the pattern
  /// of the three systems (cross, tensor trace, tensor anisotropy). Shares `mesh`.
  /// \throw InvalidInput on a null mesh or bad options; SolverError.
  explicit MovingFrameFieldInterpolator(std::shared_ptr<const TriMesh> mesh,
                                        const InterpolationOptions& options = {});
  ~MovingFrameFieldInterpolator();
  MovingFrameFieldInterpolator(MovingFrameFieldInterpolator&&) noexcept;
  MovingFrameFieldInterpolator& operator=(MovingFrameFieldInterpolator&&) noexcept;

  /// The dense field of `constraints` (any faces of the mesh, as interpolate_frame_field
  /// takes them). Refactors numerically when the set of faces differs from the last
  /// call's (their order does not matter). A set that leaves a component of the mesh
  /// without a constraint is interpolated by a FrameFieldInterpolator for its faces
  /// (that component then gets the smoothest field, as interpolate_frame_field does),
  /// kept while the faces stay the same.
  /// \throw InvalidInput as interpolate_frame_field (no constraint, sizes, a face id out
  ///   of range or repeated, a bad frame, naming its index and face); SolverError.
  FrameField interpolate(const FrameConstraints& constraints);

  /// Numeric factorisations done so far (each counts the three systems once).
  int refactorisations() const;

  /// True when the mesh's connection is flat (every planar mesh): the transport across
  /// each edge is then a difference of per-face angles, the two complex systems are the
  /// real scalar one in that gauge, and a moved set costs one real factorisation.
  bool flat() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace framefield
