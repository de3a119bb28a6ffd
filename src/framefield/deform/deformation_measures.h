#pragma once
/// \file deformation_measures.h
/// What a deformation achieved: face Jacobians, the paper's error E_d (§8), flipped
/// triangles and folded edges (docs/deformation.md, "Measures"). Included by
/// frame_deformer.h.

#include "framefield/core/frame_field.h"
#include "framefield/core/tri_mesh.h"

namespace framefield {

/// Jacobian of the map rest -> deformed on face f, from the rest face basis
/// (TriMesh::B1, B2) to world coordinates: D_f E_f^-1 with D_f the deformed edge
/// vectors p1 - p0, p2 - p0 and E_f = rest.local_edges(f). For planar use (see
/// is_planar) the top 2 x 2 block is the 2D Jacobian and the last row is zero.
/// \param V_deformed #V x 3 (or #V x 2, z = 0) deformed positions.
/// \throw InvalidInput on a wrong size of V_deformed or f out of range.
Eigen::Matrix<double, 3, 2> face_jacobian(const TriMesh& rest, const MatXd& V_deformed, int f);

/// E_d = (1 / A) sum_t A_t ||W'_t - I||_F, W'_t the SPD part of J_t f_t (paper §8),
/// computed from the singular values s_1, s_2 of J_t f_t as sqrt((s_1-1)^2 + (s_2-1)^2)
/// (independent of the face bases; a reflected face keeps its singular values).
/// Dimensionless.
/// \throw InvalidInput on sizes, non-finite values or non-SPD tensors (naming the face).
double deformation_error(const TriMesh& rest, const MatXd& V_deformed, const FrameField& field);

/// Triangles whose orientation is inverted (or collapsed) by the deformation.
/// Planar rest mesh: the signed area in (x, y) of the deformed triangle is <= 0.
/// Surface: the deformed normal makes an angle >= 90 degrees with the rest normal
/// carried by the best rotation (Kabsch, det = +1) of the face's edge neighbourhood
/// (its three vertices and the opposite vertices of its adjacent faces) onto the
/// deformed neighbourhood; a collapsed triangle also counts. A rigid motion or a
/// scaling flips nothing; a triangle folded over its neighbours does.
/// \throw InvalidInput on a wrong size or non-finite V_deformed.
int count_flipped_triangles(const TriMesh& rest, const MatXd& V_deformed);

/// Interior edges whose dihedral angle (between the normals of its two faces) is
/// at least 90 degrees in V_deformed but below 90 degrees in the rest mesh: the
/// creases that the deformation bends over (0 for a planar rest mesh that stays
/// flip-free).
/// \throw InvalidInput on a wrong size or non-finite V_deformed.
int count_folded_edges(const TriMesh& rest, const MatXd& V_deformed);

/// True if every vertex has z = 0 (|z| <= 1e-12 times the bounding-box diagonal)
/// and every normal is +z (an image mesh).
bool is_planar(const TriMesh& mesh);

}  // namespace framefield
