#pragma once
/// \file frame_field_interpolation.h
/// Interpolating sparse frame constraints into a dense frame field (paper §5):
/// a smooth cross field with hard constraints plus a harmonic SPD tensor field
/// under the transported operator L^B (paper Appendix A).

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
/// cross and the tensor parts and returns the dense frame field.
/// \throw InvalidInput naming the first bad constraint (index and face), SolverError.
FrameField interpolate_frame_field(const TriMesh& mesh, const FrameConstraints& constraints,
                                   const InterpolationOptions& options = {});

}  // namespace framefield
