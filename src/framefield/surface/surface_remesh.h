#pragma once
/// \file surface_remesh.h
/// The quad stages of the surface pipeline (paper §7, issue 8 §2-§5), after solve_surface:
/// the nearest cross of the deformed frame field, smoothed on the deformed mesh with the
/// constrained faces kept but for a margin of a few cells along their border
/// (field/deformed_cross_field.h, surface/constraint_margin.h) -> an integer-grid map of the
/// deformed mesh (param/integer_grid_map.h) -> its quads (quad/extract_quads.h) -> every
/// quad vertex carried to the ORIGINAL surface through the deformed triangle it lies in
/// and its barycentric coordinates (map_to_mesh with the input V, F).
///
/// Since the deformation maps each frame to a unit cross, a uniform grid on the deformed
/// mesh is, on the original surface, a grid of cells shaped like the frames: sizes,
/// anisotropy and skew of the field.
///
/// Uniform mode (RemeshOptions::uniform, the paper's comparison with MIQ, Fig. 2 and 5):
/// the input mesh itself plays the deformed one, with the nearest cross of the same
/// frame field (its cross part, smoothed with the constrained faces kept) and one global
/// size. solve_surface need not deform then (SurfaceOptions::skip_deform).

#include <string>

#include "framefield/field/deformed_cross_field.h"
#include "framefield/param/integer_grid_map.h"
#include "framefield/quad/extract_quads.h"
#include "framefield/quad/quad_mesh.h"
#include "framefield/surface/quad_metrics.h"
#include "framefield/surface/surface_pipeline.h"

namespace framefield {

struct RemeshOptions {
  /// Global size. Exactly one of the two may be > 0; both 0 means target_quads = 3000.
  /// `target_quads`: about this many grid cells, measured on the mesh that is parametrised
  /// (the deformed mesh; the input mesh in uniform mode): h = sqrt(area / target_quads)
  /// (edge_length_for_quad_count). The count of quads that comes out is near it, not equal.
  double target_quads = 0.0;
  /// `edge_length`: h in units of the parametrised mesh: on the deformed mesh one unit is
  /// one frame (a frame becomes a quad edge h times its length); in uniform mode it is the
  /// quad edge length on the input mesh, in its units.
  double edge_length = 0.0;
  bool uniform = false;  ///< see the file comment
  /// Constrained faces closer than cross_margin * h (h the edge length above, distance on
  /// the parametrised mesh) to an unconstrained face are smoothed with the others instead
  /// of keeping their nearest cross (constraint_margin.h); 0 keeps every constrained face,
  /// as the paper does. A few cells help where the constraints are large regions (a
  /// constraint file: framequad -c uses 4); on constraints scattered over the surface
  /// (curvature) they free most of them and the alignment suffers. In [0, 1000].
  double cross_margin = 0.0;
  DeformedCrossOptions cross;
  IntegerGridOptions grid;  ///< its progress fields are overridden by `progress` if set
  QuadExtractionOptions extraction;
  /// Stages reported (0 as each starts, 1 as it ends): "cross", "parametrize" (with the
  /// fractions integer_grid_map reports), "extract".
  ProgressCallback progress = nullptr;
  void* progress_user = nullptr;

  /// Checks the ranges: target_quads 0 or in [1, 1e8], edge_length finite and >= 0, not
  /// both > 0, cross_margin in [0, 1000], and the options of the stages (`cross.weights`, IntegerGridOptions::validate
  /// of `grid` and QuadExtractionOptions::validate of `extraction`, named "grid.<field>"
  /// and "extraction.<field>"). remesh_surface calls it at entry, framequad after parsing.
  /// \throw InvalidOption naming the first field out of range.
  void validate() const;
};

/// Seconds of the quad stages.
struct RemeshTimings {
  double cross = 0.0;        ///< nearest cross and its smoothing on the deformed mesh
  double parametrize = 0.0;  ///< integer_grid_map
  double extract = 0.0;      ///< extract_quads and the map back to the input surface
};

struct RemeshSolution {
  /// The mesh that was parametrised: the deformed mesh (the input in uniform mode).
  TriMesh param_mesh;
  DeformedCrossField cross;  ///< on param_mesh
  double edge_length = 0.0;  ///< h, in units of param_mesh
  /// The cross margin the map was made with: RemeshOptions::cross_margin, or 0 where the
  /// map with that margin could not be made valid (then margin_fallback_error holds why).
  double cross_margin = 0.0;
  std::string margin_fallback_error;
  IntegerGridMap map;  ///< of param_mesh
  /// The quads on the input surface: quads.V on the original mesh; quads.location (faces
  /// of both meshes, the same ids) and quads.uv as extracted.
  QuadMesh quads;
  QuadExtractionStats extraction;  ///< counts of the extraction
  RemeshTimings timings;
};

/// Quadrangulates the surface of `surface` (a solve_surface result).
/// \throw InvalidInput on bad options, or a deformed mesh with a degenerate face ("deformed
///   mesh: face f"); SolverError if the parametrisation fails (the message names the
///   flipped faces), or the extraction finds no quad or gives faces that are not a mesh (a
///   face that repeats a vertex, an edge used twice in one direction: check_quad_mesh).
RemeshSolution remesh_surface(const SurfaceSolution& surface, const RemeshOptions& options = {});

/// What the caller adds to the --stats of a remesh (seconds; 0 if not measured).
struct RemeshStatsExtra {
  bool uniform = false;
  double metrics_seconds = 0.0, render_seconds = 0.0;
  double total_seconds = 0.0;  ///< wall time of the whole run
  double cpu_seconds = 0.0;    ///< process CPU time of the whole run (all threads)
};

/// Writes the --stats JSON of a remesh: every key of write_surface_stats, then
/// `uniform`, `edge_length` (h, units of the parametrised mesh), `quads`, `non_quads`,
/// `quad_vertices`, `irregular_vertices`, `flipped_uv_triangles`, `hausdorff_percent`
/// {`max`, `mean`}, `min_angle_deg`, `frame_fit_error`, `frame_fit_scale`,
/// `edge_alignment_deg` (QuadMetrics), `param` {`singular_vertices`,
/// `integer_variables`, `stiffening_rounds`, `max_distortion`,
/// `cancelled_singularity_pairs`, `separated_singularity_pairs`, `untangled_vertices`
/// (IntegerGridMap), `deformed_singularities` {`positive`, `negative`}}, and in `timings` also `cross`, `parametrize`, `extract`,
/// `metrics`, `render`, `total`, `cpu`. \throw IoError
void write_remesh_stats(const std::string& path, const SurfaceSolution& surface,
                        const MeshReport& report, const RemeshSolution& remesh,
                        const QuadMetrics& metrics, const RemeshStatsExtra& extra);

}  // namespace framefield
