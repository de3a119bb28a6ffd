#include "framefield/surface/surface_remesh.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "framefield/core/error.h"
#include "framefield/deform/frame_deformer.h"
#include "framefield/surface/constraint_margin.h"

namespace framefield {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

void report(const RemeshOptions& o, const char* stage, double fraction) {
  if (o.progress) o.progress(stage, fraction, o.progress_user);
}

// Above this ratio of constrained frame sizes a failed map is put down to the sizes, and the
// margin's fallback is not tried.
constexpr double kSupportedSizeRatio = 20.0;

// Largest over smallest frame size (sqrt det W) among the constrained faces.
double size_ratio(const FrameField& field, const std::vector<int>& faces) {
  double lo = 1e300, hi = 0.0;
  for (int f : faces) {
    if (f < 0 || f >= field.size()) continue;
    const double size = std::sqrt(std::max(field.tensor(f).determinant(), 0.0));
    lo = std::min(lo, size);
    hi = std::max(hi, size);
  }
  return hi > 0.0 && lo > 0.0 ? hi / lo : 1.0;
}

}  // namespace

RemeshSolution remesh_surface(const SurfaceSolution& s, const RemeshOptions& options) {
  options.validate();
  RemeshSolution r;

  report(options, "cross", 0.0);
  auto t0 = Clock::now();
  r.param_mesh = s.mesh;
  if (!options.uniform) {
    if (s.deformation.V.rows() != s.mesh.num_vertices())
      throw InvalidInput("remesh_surface: the solution has no deformation (deformation.V is " +
                         std::to_string(s.deformation.V.rows()) + " x 3 for " +
                         std::to_string(s.mesh.num_vertices()) + " vertices)");
    r.param_mesh.V = s.deformation.V;
    update_geometry(r.param_mesh, "deformed mesh");
  }
  r.edge_length = options.edge_length > 0.0
                      ? options.edge_length
                      : edge_length_for_quad_count(
                            r.param_mesh, options.target_quads > 0.0 ? options.target_quads : 3000.0);
  IntegerGridOptions grid = options.grid;
  if (options.progress) {
    grid.progress = options.progress;
    grid.progress_user = options.progress_user;
  }
  // The margin is a preference: where the map cannot be made valid with it (a seam of the
  // smoothed crosses can put singularities where the map folds, e.g. bumpy_cube's frames
  // made 10x apart with a margin of 3-4 cells), the crosses are made again with every
  // constrained face kept, as the paper does, and that map is the result (not above the
  // supported size ratio, where the sizes are the cause and the error says so).
  // The frames the crosses are made from, carried once (a retry changes only the kept faces).
  DeformedField carried;
  if (!options.uniform) carried = deformed_frame_field(s.mesh, r.param_mesh, s.field);
  const FrameField& frames = options.uniform ? s.field : carried.frames;
  r.cross_margin = options.cross_margin;
  for (;;) {
    const std::vector<int> kept =
        faces_beyond_margin(r.param_mesh, s.constraints.faces, r.cross_margin * r.edge_length);
    r.cross = deformed_cross_field(r.param_mesh, frames, kept, options.cross);
    r.timings.cross += seconds_since(t0);
    report(options, "cross", 1.0);

    report(options, "parametrize", 0.0);
    t0 = Clock::now();
    try {
      r.map = integer_grid_map(r.param_mesh, r.cross.direction, r.edge_length, grid);
      break;
    } catch (const SolverError& e) {
      r.timings.parametrize += seconds_since(t0);
      // Say when the field's sizes are the likely cause: the deformation cannot turn frames
      // whose sizes differ by much more than 10x into one cross field (paper Fig. 14).
      const double ratio = size_ratio(s.field, s.constraints.faces);
      if (r.cross_margin > 0.0 && ratio <= kSupportedSizeRatio) {
        r.margin_fallback_error = e.what();
        r.cross_margin = 0.0;
        report(options, "cross", 0.0);
        t0 = Clock::now();
        continue;
      }
      if (ratio > kSupportedSizeRatio)
        throw SolverError(std::string(e.what()) + "; the constrained frames differ in size by " +
                          std::to_string(static_cast<int>(std::lround(ratio))) +
                          "x (ratios up to about 10 are supported)");
      throw;
    }
  }
  r.timings.parametrize += seconds_since(t0);
  report(options, "parametrize", 1.0);

  report(options, "extract", 0.0);
  t0 = Clock::now();
  QuadExtraction extraction;
  try {
    extraction = extract_quads(r.param_mesh, r.map.corner_uv, options.extraction);
  } catch (const InvalidInput& e) {
    // The map is ours, so a map the extraction refuses is a failure of the solver.
    throw SolverError(std::string("quad extraction: ") + e.what());
  }
  if (extraction.mesh.num_faces() == 0)
    throw SolverError("quad extraction: the map has no grid cell (edge length " +
                      std::to_string(r.edge_length) + " is too large for the surface)");
  // Polygons are reported (non_quads); a face that repeats a vertex or an edge walked twice
  // in one direction is not a mesh, and is never handed on as one.
  const QuadMeshCheck check = check_quad_mesh(extraction.mesh);
  if (check.degenerate_faces > 0 || check.non_manifold_edges > 0)
    throw SolverError("quad extraction: the faces do not form a valid mesh (" +
                      std::to_string(check.degenerate_faces) + " faces repeat a vertex, " +
                      std::to_string(check.non_manifold_edges) +
                      " edges are used twice in one direction; " + check.first_problem + ")");
  r.quads = std::move(extraction.mesh);
  r.extraction = extraction.stats;
  r.quads.V = map_to_mesh(r.quads, s.mesh.V, s.mesh.F);
  r.timings.extract = seconds_since(t0);
  report(options, "extract", 1.0);
  return r;
}

}  // namespace framefield
