#pragma once
/// \file quad_metrics.h
/// Quality of a quad mesh on a surface against the frame field it was made from (issue 8
/// §6, DESIGN §6). The quad mesh is compared with the input surface geometrically
/// (Hausdorff) and with the field per quad: each quad and edge is placed on the input
/// surface by the nearest point of its centroid or midpoint (surface_distance.h), and the
/// frame there (the field of that face, in the face's basis) is the reference.

#include "framefield/core/frame_field.h"
#include "framefield/core/tri_mesh.h"
#include "framefield/quad/quad_mesh.h"

namespace framefield {

struct QuadMetrics {
  int quads = 0;
  int non_quads = 0;
  int irregular_vertices = 0;  ///< count_irregular_vertices
  /// Symmetric sampled Hausdorff distance between the quad mesh (each quad split along
  /// its diagonal a-c, polygons fanned) and the surface: the larger one-sided maximum, and
  /// the mean of the two area-weighted mean distances; percent of the surface's
  /// bounding-box diagonal.
  double hausdorff_max_percent = 0.0;
  double hausdorff_mean_percent = 0.0;
  double min_angle_deg = 0.0;  ///< smallest corner angle of any face (3D)
  /// E_q: the area-weighted mean over quads of min over the 4 labellings k of
  /// ||s F^-1 Q R^k - I||_F, with F the 2x2 frame at the quad (columns the two frame
  /// vectors), Q = [m_bc - m_da, m_cd - m_ab] the quad's two mid-edge vectors (quad a b c d),
  /// both in the basis of the face under the quad's centroid, R the rotation by 90
  /// degrees, and s > 0 one global scale (least squares over all quads). 0: every quad is
  /// its frame up to one common scale.
  double frame_fit_error = 0.0;
  double frame_fit_scale = 1.0;  ///< that s (frames per quad edge)
  /// Mean over the mesh's unique edges of the angle, in degrees, between the edge and the
  /// nearer of the two frame directions (as lines) at its midpoint; in [0, 90].
  double edge_alignment_deg = 0.0;
};

struct QuadMetricOptions {
  int hausdorff_samples = 50000;   ///< points per surface (surface_distance), in [1, 1e8]
  /// Checks the range above; measure_quad_mesh calls it first.
  /// \throw InvalidOption naming the field.
  void validate() const;
};

/// The metrics of `quads` (positions on `surface`) against `field` (#F frames of `surface`).
/// \throw InvalidInput if the field does not match the surface, the quad mesh has no face,
///   a face names a vertex out of range, or a position is not finite.
QuadMetrics measure_quad_mesh(const QuadMesh& quads, const TriMesh& surface,
                              const FrameField& field, const QuadMetricOptions& options = {});

/// The quad mesh split into triangles (quad a b c d -> a b c, a c d; polygons fanned).
MatXi triangulate_quads(const QuadMesh& quads);

}  // namespace framefield
