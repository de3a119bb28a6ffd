#pragma once
/// \file topology.h
/// Connected components of a TriMesh: which faces (and vertices) hang together.
/// Two faces are connected when they share an edge (TriMesh::TT). A TriMesh has no
/// non-manifold vertex (make_tri_mesh refuses them), so the faces around a vertex all lie
/// in one component and the components of the vertices are those of their faces.
/// count_components(), euler_characteristic() and count_boundary_loops() (tri_mesh.h)
/// summarise the same structure as numbers.

#include <vector>

#include "framefield/core/tri_mesh.h"

namespace framefield {

/// The edge-connected components of a mesh's faces.
struct FaceComponents {
  /// #F: the component of each face. Components are numbered 0, 1, ... in the order of
  /// their first (lowest-numbered) face, so face 0 is always in component 0.
  std::vector<int> label;
  /// #components: the number of faces in each component.
  std::vector<int> size;
  /// The number of components (0 for a mesh without faces).
  int count() const { return static_cast<int>(size.size()); }
};

/// The edge-connected components of `mesh`'s faces, in O(#F).
FaceComponents face_components(const TriMesh& mesh);

/// #V: the component (numbered as `faces`, which must be face_components(mesh)) of each
/// vertex, or -1 for a vertex that no face uses.
/// \throw InvalidInput if `faces.label` is not #F long.
std::vector<int> vertex_components(const TriMesh& mesh, const FaceComponents& faces);

/// As above, computing face_components(mesh) first.
std::vector<int> vertex_components(const TriMesh& mesh);

}  // namespace framefield
