#pragma once
/// \file frame_field.h
/// A per-face frame field stored as its two parts (paper §3): a cross angle and
/// an SPD tensor per face, both in the face's own basis (TriMesh::B1, B2).

#include "framefield/core/frame.h"
#include "framefield/core/tri_mesh.h"

namespace framefield {

struct FrameField {
  VecXd theta;  ///< #F cross angle in the face basis, in [0, pi/2)
  MatXd W;      ///< #F x 3 tensor entries (a, b, c) of W = [[a, b], [b, c]]

  int size() const { return static_cast<int>(theta.size()); }
  /// Tensor of face f as a 2x2 matrix.
  Mat2 tensor(int f) const;
  /// Canonical frame W R(theta) of face f (columns: the two frame vectors, local).
  Mat2 frame(int f) const;
};

/// Frame field from two per-face tangent vector arrays (#F x 3 each).
/// \throw InvalidInput naming the first face whose vectors are parallel or non-finite.
FrameField frame_field_from_vectors(const TriMesh& mesh, const MatXd& U, const MatXd& V);

/// The two frame vectors of every face in world coordinates (#F x 3 each).
void frame_field_to_vectors(const TriMesh& mesh, const FrameField& field, MatXd& U, MatXd& V);

/// Identity frame (unit cross aligned with B1, W = I) on every face.
FrameField identity_frame_field(int num_faces);

}  // namespace framefield
