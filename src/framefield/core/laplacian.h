#pragma once
/// \file laplacian.h
/// Discrete Laplacians and masses on a TriMesh. All stiffness matrices are
/// symmetric positive semi-definite (the negative of the usual "cotmatrix").

#include "framefield/core/tri_mesh.h"

namespace framefield {

/// Cotangent stiffness matrix K (#V x #V): x^T K x = integral of |grad x|^2 for
/// the piecewise-linear function with vertex values x.
SpMat cotan_laplacian(const TriMesh& mesh);

/// Graph Laplacian of the vertex graph (#V x #V), unit weight per edge.
SpMat uniform_laplacian(const TriMesh& mesh);

/// Lumped (barycentric) vertex areas, #V.
VecXd vertex_areas(const TriMesh& mesh);

/// How neighbouring faces are weighted in face-based smoothness energies.
enum class FaceWeights {
  uniform,   ///< one per interior edge
  geometric  ///< |e| / |c0 - c1|: the dual-graph Laplacian (centroids c0, c1)
};

/// Weight of every edge for face-based energies (#E); 0 on boundary edges.
VecXd face_edge_weights(const TriMesh& mesh, FaceWeights kind);

/// Face-graph Laplacian (#F x #F) with the given weights on interior edges.
SpMat face_laplacian(const TriMesh& mesh, FaceWeights kind);

}  // namespace framefield
