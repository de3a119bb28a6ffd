#pragma once
/// \file frame_field_interpolation.h
/// Interpolating sparse frame constraints into a dense frame field (paper §5):
/// a smooth cross field with hard constraints plus a harmonic SPD tensor field
/// under the transported operator L^B (paper Appendix A). Derivation, the reusable
/// interpolator and its measurements: docs/frame_field_interpolation.md.

#include <memory>
#include <vector>

#include "framefield/core/frame_field.h"
#include "framefield/core/laplacian.h"
#include "framefield/core/tri_mesh.h"

namespace framefield {

/// Hard frame constraints on faces. Each frame is a 2x2 matrix whose columns are
/// the two frame vectors in the basis of its face (TriMesh::B1, B2), det > 0.
struct FrameConstraints {
  std::vector<int> faces;
  std::vector<Mat2> frames;
};

struct InterpolationOptions {
  FaceWeights weights = FaceWeights::geometric;  ///< edge weights of both energies

  /// Checks every value against the range documented above (a FaceWeights value) (the library calls it at
  /// entry, the command lines after parsing their flags).
  /// \throw InvalidOption naming the first field out of range.
  void validate() const;
};

/// Smooth 4-RoSy field with hard constraints: minimises
/// sum_e w_e |u_f0 - exp(4 i k_e) u_f1|^2 over u = exp(4 i theta), constrained
/// faces fixed, then normalises. With no constraint, the smoothest field (the
/// eigenvector of the smallest eigenvalue) is returned.
/// \param faces constrained face ids; \param theta their cross angles (face basis).
/// \return #F cross angles in [0, pi/2).
/// \throw InvalidInput on bad ids, duplicate ids, sizes or non-finite angles; SolverError.
VecXd smooth_cross_field(const TriMesh& mesh, const std::vector<int>& faces,
                         const std::vector<double>& theta,
                         const InterpolationOptions& options = {});

/// Harmonic tensor field with hard constraints: minimises
/// sum_e w_e ||x_f0 - T(k_e) x_f1||^2 in coordinates x = (a, sqrt(2) b, c), where
/// T(k) is the orthogonal conjugation map (core/frame.h). SPD is preserved (Lemma 5.1).
/// \param W #C x 3 tensor entries (a, b, c) of the constrained faces, in face bases.
/// \return #F x 3 tensor entries (a, b, c).
/// \throw InvalidInput (bad ids, sizes, not SPD, no constraint), SolverError.
MatXd harmonic_tensor_field(const TriMesh& mesh, const std::vector<int>& faces, const MatXd& W,
                            const InterpolationOptions& options = {});

/// Both parts together: decomposes every constraint (Lemma 3.1), interpolates the
/// cross and the tensor parts and returns the dense frame field. A thin wrapper of
/// FrameFieldInterpolator(mesh, constraints.faces, options).interpolate(constraints.frames).
/// \throw InvalidInput naming the first bad constraint (index and face), SolverError.
FrameField interpolate_frame_field(const TriMesh& mesh, const FrameConstraints& constraints,
                                   const InterpolationOptions& options = {});

/// interpolate_frame_field for one fixed set of constrained faces and many sets of
/// constraint values (a viewer dragging a frame, a remesher re-solving): the three
/// systems (cross, tensor trace, tensor anisotropy) depend only on the mesh, the faces
/// and the weights, so they are factored once here and every interpolate() costs one
/// back-substitution per system plus O(#F) work. Results equal interpolate_frame_field
/// with the same faces and frames (to rounding, ~1e-12). Holds no reference to `mesh`.
class FrameFieldInterpolator {
 public:
  /// Orders and factors the systems for the constrained `faces` (unique ids, at least one).
  /// \throw InvalidInput on no face, an id out of range or repeated (naming the first);
  ///   SolverError if a factorisation fails.
  FrameFieldInterpolator(const TriMesh& mesh, const std::vector<int>& faces,
                         const InterpolationOptions& options = {});
  ~FrameFieldInterpolator();
  FrameFieldInterpolator(FrameFieldInterpolator&&) noexcept;
  FrameFieldInterpolator& operator=(FrameFieldInterpolator&&) noexcept;

  /// The dense field for new values: frames[i] (columns = frame vectors in the basis of
  /// faces()[i], det > 0 or negated as in decompose_frame).
  /// \throw InvalidInput on a size other than faces().size() or a bad frame (naming its
  ///   index and face); SolverError.
  FrameField interpolate(const std::vector<Mat2>& frames) const;

  /// The constrained faces, in the order the frames are given.
  const std::vector<int>& faces() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace framefield
