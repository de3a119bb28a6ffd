#pragma once
/// \file primitives.h
/// Procedural meshes used by tests, benchmarks and examples.

#include "framefield/core/tri_mesh.h"

namespace framefield {

/// Planar grid of nx x ny squares over [0, width] x [0, height] (z = 0), each
/// square split into two triangles, normal +z.
TriMesh make_grid(int nx, int ny, double width = 1.0, double height = 1.0);

/// Torus with n x m quads split into triangles (genus 1, closed).
TriMesh make_torus(int n, int m, double major_radius = 1.0, double minor_radius = 0.4);

/// Unit icosphere with the given number of subdivisions (genus 0, closed).
TriMesh make_icosphere(int subdivisions);

}  // namespace framefield
