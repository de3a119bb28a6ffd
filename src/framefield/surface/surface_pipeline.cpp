#include "framefield/surface/surface_pipeline.h"

#include <chrono>
#include <string>
#include <utility>

#include "framefield/core/detail/option_checks.h"
#include "framefield/core/error.h"
#include "framefield/core/laplacian.h"
#include "framefield/deform/fold_repair.h"
#include "framefield/render/deformed_hatch.h"

namespace framefield {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

void report(ProgressCallback progress, void* user, const char* stage, double fraction) {
  if (progress) progress(stage, fraction, user);
}

}  // namespace

void SurfaceOptions::validate() const {
  interpolation.validate();
  deform.validate();
  detail::validate_member("SurfaceOptions", "render", [&] { render.validate(); });
}

SurfaceSolution solve_surface(const TriMesh& mesh, const FrameConstraints& constraints,
                              const SurfaceOptions& options) {
  options.validate();
  if (constraints.faces.empty() && constraints.frames.empty())
    throw InvalidInput("solve_surface: no constrained face (constraints.faces is empty)");
  SurfaceSolution s;
  s.mesh = mesh;
  s.constraints = constraints;

  report(options.progress, options.progress_user, "interpolate", 0.0);
  auto t0 = Clock::now();
  s.field = interpolate_frame_field(mesh, constraints, options.interpolation);
  s.timings.interpolate = seconds_since(t0);
  s.singularities = cross_field_singularities(mesh, s.field.theta);
  s.euler_characteristic = euler_characteristic(mesh);
  s.boundary_loops = count_boundary_loops(mesh);
  report(options.progress, options.progress_user, "interpolate", 1.0);

  if (options.skip_deform) {
    s.deformation.V = mesh.V;
    s.deformation.E_d = deformation_error(mesh, mesh.V, s.field);
    return s;
  }
  report(options.progress, options.progress_user, "deform", 0.0);
  DeformOptions deform = options.deform;
  if (!deform.progress && options.progress) {
    deform.progress = options.progress;
    deform.progress_user = options.progress_user;
  }
  t0 = Clock::now();
  s.deformation = deform_to_frame_field(mesh, s.field, constraints.faces, {}, deform);
  if (options.repair_folds && !deform.prevent_flips &&
      (s.deformation.flipped_triangles > 0 || s.deformation.folded_edges > 0)) {
    SurfaceSolution::FoldRepair& r = s.fold_repair;
    r.ran = true;
    r.flipped_triangles = s.deformation.flipped_triangles;
    r.folded_edges = s.deformation.folded_edges;
    r.iterations = s.deformation.iterations;
    // First the region about the folds, the rest of the paper's result kept; the whole
    // mesh fold-free only where that fails.
    LocalRepairReport local;
    DeformResult repaired =
        repair_folds_locally(mesh, s.field, constraints.faces, deform, s.deformation, &local);
    r.local = local.repaired;
    r.region_faces = local.region_faces;
    if (local.repaired) {
      s.deformation = std::move(repaired);
    } else {
      deform.prevent_flips = true;
      try {
        s.deformation = deform_to_frame_field(mesh, s.field, constraints.faces, {}, deform);
      } catch (const SolverError& e) {
        r.error = e.what();  // the first result stays, with its folds counted
      }
    }
  }
  s.timings.deform = seconds_since(t0);
  report(options.progress, options.progress_user, "deform", 1.0);
  return s;
}

SurfacePictures render_surface_hatching(SurfaceSolution& s, const HatchRenderOptions& options,
                                        ProgressCallback progress, void* progress_user) {
  options.validate();
  report(progress, progress_user, "hatch", 0.0);
  const auto t0 = Clock::now();
  SurfacePictures pictures;
  pictures.field = render_hatched_mesh(s.mesh, s.field, options);
  pictures.deformed = render_hatched_deformation(s.mesh, s.deformation.V, s.field, options);
  s.timings.hatch += seconds_since(t0);
  report(progress, progress_user, "hatch", 1.0);
  return pictures;
}

}  // namespace framefield
