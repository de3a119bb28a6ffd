#pragma once
/// \file curvature_field.h
/// Frame fields from principal curvature (paper Fig. 11, DESIGN §5 "Curvature fields"),
/// worth remeshing from: curvature estimated at a scale tied to the mesh size rather than
/// the 1-ring, alignment to the principal directions as a soft term weighted by how
/// anisotropic the curvature is, smoothed magnitudes, and on open surfaces a field aligned
/// to the boundary. The derivation and the measured singularity counts are in
/// docs/curvature_field.md.

#include "framefield/core/frame_field.h"
#include "framefield/core/tri_mesh.h"
#include "framefield/field/frame_field_interpolation.h"

namespace framefield {

/// Per-face principal curvatures, in face bases.
struct FaceCurvature {
  MatXd d1;  ///< #F x 2 unit direction of the curvature of largest magnitude (face basis)
  VecXd k1;  ///< #F signed curvature along d1 (|k1| >= |k2|), 1 / length units
  VecXd k2;  ///< #F signed curvature along d2 = rot90(d1)
};

/// Estimates a shape operator per face from the vertex normals (area-weighted
/// face normals): S is the least-squares symmetric 2x2 map with S e_i = dn_i for
/// the three edges e_i of the face and the differences dn_i of the vertex normals
/// along them (both in the face basis). It is then averaged `smoothing` times
/// with its edge neighbours (transported, conjugation by R(k_e)).
/// Sign: positive on convex parts of an outward-oriented mesh (1/r on a sphere).
/// \throw InvalidInput if smoothing < 0.
FaceCurvature face_curvature(const TriMesh& mesh, int smoothing = 1);

/// The shape operator of face_curvature(mesh, smoothing) diffused over a distance
/// `radius` (absolute length, > 0): the tensor field S minimising
///   sum_f A_f ||S_f - S0_f||^2 + radius^2 sum_e w_e ||S_f0 - T(k_e) S_f1||^2
/// (geometric face weights, transported tensors), i.e. one implicit heat step of
/// time radius^2. The result converges under refinement, so it does not depend on the
/// resolution the way a k-ring average does.
/// \throw InvalidInput if smoothing < 0 or radius is not finite and > 0; SolverError.
FaceCurvature face_curvature_at_scale(const TriMesh& mesh, double radius, int smoothing = 0);

struct CurvatureConstraintOptions {
  /// A face is confident (and returned by curvature_constraints) when
  /// (|k1| - |k2|) / |k1| >= anisotropy, in [0, 1] ...
  double anisotropy = 0.5;
  /// ... and |k1| * bbox_diagonal >= min_curvature (>= 0): nearly flat faces are not.
  double min_curvature = 2.0;
  /// Frame vector lengths 1 / |k| along the cross axes, clamped to
  /// [min_length, max_length] * bbox diagonal.
  double min_length = 0.005;
  double max_length = 0.05;
  int smoothing = 1;  ///< 1-ring averages before the scale-tied smoothing (>= 0)
  /// Radius of the curvature estimate and of the smoothing of the magnitudes, as a
  /// fraction of the bounding-box diagonal (face_curvature_at_scale), in (0, 1].
  double curvature_radius = 0.02;
  /// Length over which the cross may turn away from the principal directions to stay
  /// smooth, as a fraction of the bounding-box diagonal, in (0, 1]: the data term is
  /// confidence * area / alignment_length^2 against the Dirichlet energy of the cross.
  double alignment_length = 0.03;
  /// Curvature anisotropy |k_max - k_min| * bbox_diagonal at which the confidence is
  /// 1/2: confidence = a^2 / (a^2 + confident_anisotropy^2), > 0.
  double confident_anisotropy = 4.0;

  /// Checks the ranges documented above (min_length finite and > 0, max_length finite and
  /// >= min_length); curvature_frame_field and curvature_constraints call it at entry,
  /// the command lines after parsing their flags.
  /// \throw InvalidOption naming the first field out of range.
  void validate() const;
};

/// A dense frame field from curvature, and where it is trusted.
struct CurvatureField {
  FrameField field;     ///< #F cross angles and tensors (face bases)
  FaceCurvature curvature;  ///< the curvature at scale the field follows
  VecXd confidence;     ///< #F weight of the alignment term, in [0, 1]; 1 on boundary faces
  /// Confident faces (see CurvatureConstraintOptions::anisotropy) and, when there is at
  /// least one, every face with a boundary edge; frames are field.frame(f) with the
  /// shorter vector first. Empty when no face is confident.
  FrameConstraints constraints;
};

/// Curvature-aligned frame field (paper Fig. 11):
/// 1. the shape operator at scale curvature_radius (face_curvature_at_scale);
/// 2. the cross u = exp(4 i theta) minimising
///      sum_e w_e |u_f0 - exp(4 i k_e) u_f1|^2
///      + sum_f c_f A_f / alignment_length^2 |u_f - u*_f|^2,
///    u*_f = exp(4 i phi_f) for the principal direction phi_f, c_f the confidence;
///    faces with a boundary edge are fixed to that edge's direction (the longer one where
///    a face has two), so the field follows the boundary;
/// 3. frame vector lengths 1 / |normal curvature| along the two cross axes, clamped, and
///    this tensor field diffused over curvature_radius (smoothed magnitudes; SPD is kept).
/// Near-linear: three sparse Cholesky factorisations on the face graph.
/// \throw InvalidInput on options out of range (naming the option); SolverError.
CurvatureField curvature_frame_field(const TriMesh& mesh,
                                     const CurvatureConstraintOptions& options = {});

/// The constraints of curvature_frame_field (CurvatureField::constraints): sparse frame
/// constraints for interpolate_frame_field and the deformation's constrained faces.
/// \throw as curvature_frame_field.
FrameConstraints curvature_constraints(const TriMesh& mesh,
                                       const CurvatureConstraintOptions& options = {});

}  // namespace framefield
