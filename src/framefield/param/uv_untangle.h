#pragma once
/// \file uv_untangle.h
/// The repair path of the integer-grid map (docs/parametrization.md §7): moves the
/// continuous unknowns (the UVs of regular vertices) around flipped UV triangles, with every
/// integer unknown fixed, until every triangle there has positive area. The map stays
/// seamless by construction, since only the roots y_v of regular vertices move and every
/// copy of v follows through its exact expression R^r y_v + (integers).
///
/// Energy, per face f of the region (the faces around the movable vertices), with
/// M_f = h J_f T_f^T (J_f the Jacobian of the map in the basis of f, T_f the rotation of
/// its target cross, so that |M_f - I| is the distortion of integer_grid_map) and
/// d = det M_f:
///
///   A_f w_f [ fit |M_f - I|_F^2 + (|M_f|_F^2 + d^2 + 1) / chi(d, eps) ],
///   chi(d, eps) = (d + sqrt(d^2 + eps^2)) / 2,
///
/// the untangling energy of Garanzha, Kaporin, Kudryavtseva, Protais, Ray, Sokolov
/// ("Foldover-free maps in 50 lines of code", 2021) plus the fit to the cross field. For
/// eps > 0 it is finite and smooth on inverted triangles; as eps decreases it becomes a
/// barrier at d = 0, so a region whose fixed border admits an embedding untangles.
/// Minimised by Newton steps on one vertex at a time (2 unknowns, a line search on the
/// energy of its fan), eps lowered between sweeps by the rule of that paper. The region
/// starts at `rings` vertex rings around the flipped triangles and grows while some remain.

#include <vector>

#include "framefield/core/tri_mesh.h"
#include "framefield/param/cut_graph.h"
#include "framefield/param/seamless_system.h"

namespace framefield {

struct UntangleOptions {
  int rings = 2;         ///< initial region: vertex rings around the flipped triangles
  int max_rings = 8;     ///< the region doubles up to this many rings while flips remain
  int max_eps_steps = 40;  ///< updates of eps per region
  int sweeps = 6;        ///< vertex sweeps per value of eps
  double fit = 1.0;      ///< weight of the fit term |M - I|^2 against the untangling term
  /// A triangle counts as repaired when det M_f >= min_det (a margin above 0, so that the
  /// snapping of the unknowns to 2^-20 of a cell cannot flip it again).
  double min_det = 1e-3;
  /// Checks rings in [1, 1024], max_rings in [rings, 1024], max_eps_steps and sweeps in
  /// [1, 10000], fit in (0, 1e6], min_det in (0, 1]; untangle_uv_map calls it first.
  /// \throw InvalidOption naming the first field out of range.
  void validate() const;
};

struct UntangleResult {
  int region_vertices = 0;  ///< movable vertices of the last region
  int rings = 0;            ///< rings of the last region
  int vertex_steps = 0;     ///< vertex updates in all
  /// Faces still with det M_f < min_det at the end (ascending); the faces with no movable
  /// corner that are flipped are among them.
  std::vector<int> remaining;
};

/// Untangles the map given by the continuous unknowns `xc` (in/out, the layout's order, not
/// necessarily snapped) and the integer unknowns `xi` around the faces `flipped`.
/// \param theta #F combed cross angles (CombedCut::theta); \param weights #F face weights
///   (> 0) of the seamless system. Does nothing if `flipped` is empty.
UntangleResult untangle_uv_map(const TriMesh& mesh, const CombedCut& cut,
                               const SeamlessLayout& layout, double h, const VecXd& weights,
                               const VecXd& xi, VecXd& xc, const std::vector<int>& flipped,
                               const UntangleOptions& options = {});

}  // namespace framefield
