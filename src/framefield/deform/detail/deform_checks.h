#pragma once
/// \file deform_checks.h
/// Internal: argument checks and small conversions shared by the deformer and the
/// deformation measures. Every check throws InvalidInput naming `function`.

#include <string>

#include "framefield/core/frame_field.h"
#include "framefield/core/tri_mesh.h"

namespace framefield {
namespace detail {

std::string str(long long i);

/// Vertex i of a #V x 3 or #V x 2 (z = 0) position array.
Vec3 vertex_of(const MatXd& V, int i);

/// V must be #V x 3 or #V x 2 with finite rows.
void check_positions(const TriMesh& rest, const MatXd& V, const char* function,
                     const char* argument);
/// The mesh must be non-empty and built by make_tri_mesh.
void check_mesh(const TriMesh& mesh, const char* function);
/// #F finite angles and SPD tensors.
void check_field(const TriMesh& mesh, const FrameField& field, const char* function);
/// SolverError naming iteration `it` if E or P is not finite.
void check_finite(double E, const MatXd& P, int it);
/// True if a face has a non-positive signed area in (x, y); its index in *first.
bool has_flip_2d(const MatXd& P, const MatXi& F, int* first = nullptr);

}  // namespace detail
}  // namespace framefield
