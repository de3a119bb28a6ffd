#pragma once
// Synthetic integer-grid maps for the quad extraction tests.

#include <functional>

#include "framefield/core/tri_mesh.h"
#include "framefield/quad/quad_mesh.h"

namespace framefield {
namespace test {

/// A triangle mesh with its per-corner UVs (#F*3 x 2).
struct MappedMesh {
  TriMesh mesh;
  MatXd corner_uv;
};

/// The rectangle [0, umax] x [0, vmax] of UV space meshed by nx x ny squares (two
/// triangles each), placed in the plane by x = B (u, v) (det B > 0): the map is the
/// inverse affine map, so the grid point (i, j) lies at B (i, j).
MappedMesh mapped_grid(int nx, int ny, double umax, double vmax, const Mat2& B);

/// Corner UVs of `mesh` given by a function of the position.
MatXd corner_uv_of(const TriMesh& mesh, const std::function<Vec2(const Vec3&)>& uv);

/// The surface of the unit cube, each side an m x m grid of squares split in two, with
/// its own chart scaled to n x n grid cells (valence-3 cones at the 8 corners).
MappedMesh cube(int m, int n);

/// An open cylinder (radius 1, height h) with nt segments around and nz layers; the map
/// has `around` cells around (a cut with an integer translation) and `up` cells up, so
/// both boundary loops lie on iso-lines.
MappedMesh cylinder(int nt, int nz, double h, int around, int up);

/// A pillowcase: two copies of the unit square glued along their boundary (top at z >= 0,
/// bottom at z <= 0, interior vertices lifted by 0.3), nx x ny squares each, mapped to
/// [0, a] x [0, b] on top and mirrored below: four 180-degree cones at the corners.
MappedMesh pillowcase(int nx, int ny, double a, double b);

/// A torus (radii 1 and 0.4) with nt x np segments and `around` x `across` cells: two cuts
/// with integer translations, no cone.
MappedMesh torus(int nt, int np, int around, int across);

/// Each face's chart changed by its own rotation by k * 90 degrees and integer translation
/// (pseudo-random from `seed`): the same map with a cut across every interior edge.
MatXd scramble_charts(const MatXd& corner_uv, unsigned seed);

/// Signed area of every face of q in the xy plane, summed.
double xy_area(const QuadMesh& q);

}  // namespace test
}  // namespace framefield
