#pragma once
/// \file surface_distance.h
/// Distances between surfaces for the quad metrics (issue 8 §6): nearest points on a
/// triangle mesh through a uniform grid of the triangles' bounding boxes, and the
/// sampled symmetric Hausdorff distance. Near-linear: building is O(#F) (each triangle
/// goes into the cells its box overlaps, cells about the size of a triangle), a query
/// visits the rings of cells around the point until no closer triangle can remain.

#include <vector>

#include "framefield/core/types.h"

namespace framefield {

/// The closest point of triangle (a, b, c) to p (degenerate triangles allowed).
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

/// Nearest-point queries on a triangle soup (#V x 3 V, #F x 3 F; no validity needed
/// beyond finite positions and indices in range).
class TriangleLocator {
 public:
  /// \throw InvalidInput on no face, a bad index or a non-finite position.
  TriangleLocator(const MatXd& V, const MatXi& F);

  struct Hit {
    int face = -1;
    Vec3 point = Vec3::Zero();  ///< closest point of that face
    double distance = 0.0;
  };
  /// The closest point of the mesh to p (p finite).
  Hit nearest(const Vec3& p) const;

 private:
  const MatXd& V_;
  const MatXi& F_;
  Vec3 origin_ = Vec3::Zero();
  double cell_ = 1.0;
  int n_[3] = {1, 1, 1};
  std::vector<int> start_;  ///< CSR: faces of cell i are items_[start_[i] .. start_[i+1])
  std::vector<int> items_;
};

/// Sampled distances from surface A to surface B and back, in mesh units.
struct SurfaceDistance {
  double max_a_to_b = 0.0, max_b_to_a = 0.0;    ///< one-sided Hausdorff distances
  double mean_a_to_b = 0.0, mean_b_to_a = 0.0;  ///< area-weighted mean distances
  double max() const { return max_a_to_b > max_b_to_a ? max_a_to_b : max_b_to_a; }
  double mean() const { return 0.5 * (mean_a_to_b + mean_b_to_a); }
};

/// Samples about `samples` points on each triangle mesh (every vertex, every triangle's
/// centroid and points spread by area, deterministic) and takes the distance of each to
/// the other mesh. \throw InvalidInput as TriangleLocator, or samples < 1.
SurfaceDistance surface_distance(const MatXd& Va, const MatXi& Fa, const MatXd& Vb,
                                 const MatXi& Fb, int samples = 200000);

}  // namespace framefield
