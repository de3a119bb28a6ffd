// framequad: anisotropic, non-uniform, skewed pure-quad remeshing of surfaces (paper §7):
// the frame field, its frame-driven deformation, the integer-grid map of the deformed
// mesh, its quads carried back to the input surface, their metrics and pictures
// (--field-only stops after the deformation). Flags -> library options (SurfaceOptions,
// RemeshOptions) -> run (solve_surface, remesh_surface: surface/) -> report. Reading the mesh and choosing the constraint
// source stay here: their messages name this program's flags.
// Exit codes: 0 ok, 1 usage, 2 bad input or I/O error, 3 solver failure.

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <ctime>
#include <string>
#include <tuple>

#include "app_main.h"
#include "output_files.h"
#include "stage_log.h"
#include "framefield/core/error.h"
#include "framefield/core/mesh_io.h"
#include "framefield/field/constraint_sources.h"
#include "framefield/imageio/image_io.h"
#include "framefield/surface/surface_pipeline.h"
#include "framefield/surface/quad_render.h"
#include "framefield/surface/surface_remesh.h"

namespace ff = framefield;

namespace {

// --cross-margin with a constraint file (RemeshOptions::cross_margin): measured on
// bumpy_cube with its reference constraints (README, framequad).
constexpr double kFileCrossMargin = 4.0;

struct Args {
  std::string mesh, constraints, deformed_out, field_out, hatch, stats, output, render;
  bool curvature = false, uv_jacobian = false, field_only = false;
  ff::RemeshOptions remesh;
  bool keep_largest = false, quiet = false, verbose = false;
  double uv_scale = 1.0 / 32.0;
  ff::CurvatureConstraintOptions curvature_options;
  ff::SurfaceOptions options;
};

bool ends_with(const std::string& s, const std::string& end) {
  return s.size() >= end.size() && s.compare(s.size() - end.size(), end.size(), end) == 0;
}

void add_flags(CLI::App& app, Args& a) {
  app.add_option("mesh", a.mesh, "Triangle mesh (OBJ, OFF or PLY)")->required();
  auto* c = app.add_option("-c,--constraints", a.constraints,
                           "Per-face frame constraints: the reference text format (.txt: "
                           "face v1x v1y v1z v2x v2y v2z) or JSON (.json)");
  auto* k = app.add_flag("--curvature", a.curvature,
                         "Constrain faces to the principal curvature directions and magnitudes");
  auto* u = app.add_flag("--uv-jacobian", a.uv_jacobian,
                         "Constrain faces to the Jacobian of the mesh's UV map (OBJ vt)");
  c->excludes(k)->excludes(u);
  k->excludes(u);
  app.add_flag("--field-only", a.field_only,
               "Compute the field, its deformation and pictures; no quad extraction");
  app.add_option("-o,--output", a.output,
                 "Write the quad mesh (OBJ) on the input surface");
  auto* nq = app.add_option("--quads", a.remesh.target_quads,
                            "About this many quads (measured on the deformed mesh; default 3000)");
  auto* el = app.add_option("--edge-length", a.remesh.edge_length,
                            "Quad edge length in frames (deformed-mesh units; with --uniform, "
                            "input-mesh units)");
  nq->excludes(el);
  app.add_flag("--uniform", a.remesh.uniform,
               "No deformation: quads of one global size along the nearest cross field "
               "(the MIQ comparison)");
  app.add_option("--cross-margin", a.remesh.cross_margin,
                 "Constrained faces within this many quad edges of an unconstrained face get "
                 "the smoothed cross (default 4 with -c, 0 otherwise; 0 keeps every "
                 "constrained cross, as the paper does)")
      ->default_str("4 with -c, else 0");
  app.add_option("--stiffening-rounds", a.remesh.grid.stiffening_rounds,
                 "Parametrisation: re-solves with stiffened faces while some flip");
  app.add_option("--singular-fan-weight", a.remesh.grid.singular_fan_weight,
                 "Parametrisation: initial weight of the faces around singular vertices");
  app.add_flag("--no-untangle{false}", a.remesh.grid.untangle,
               "Parametrisation: no fold-free repair of flipped UV triangles (stiffening only)");
  app.add_option("--render", a.render,
                 "Write a picture of the quads over the surface (faces coloured by area, "
                 "irregular vertices marked)");
  app.add_option("--deformed-out", a.deformed_out, "Write the deformed mesh (same connectivity)");
  app.add_option("--field-out", a.field_out,
                 "Write the input frame field, one line per face: v1x v1y v1z v2x v2y v2z");
  app.add_option("--hatch", a.hatch,
                 "Write cross-hatching pictures: the input field (FILE) and the deformed mesh "
                 "with its cross field (FILE with _deformed before the extension)");
  app.add_option("--stats", a.stats,
                 "Write sizes, E_d, singularities, the quad metrics and timings as JSON");
  ff::app::add_deform_flags(app, a.options.deform);
  auto* pf = app.add_flag("--prevent-flips", a.options.deform.prevent_flips,
                          "Always the fold-free deformation with the injectivity barrier (by "
                          "default it runs only where the paper's iteration folds; 2-30x slower)");
  auto* af = app.add_flag("!--allow-flips", a.options.repair_folds,
                          "Keep the paper's local/global result even where it flips triangles or "
                          "folds edges (no fold-free repair)");
  pf->excludes(af);
  app.add_option("--uv-scale", a.uv_scale, "UV length of one cell for --uv-jacobian")
      ->check(ff::app::finite_range(1e-9, 1e9));
  app.add_option("--anisotropy", a.curvature_options.anisotropy,
                 "--curvature: minimum (|k1| - |k2|) / |k1| of a constrained face");
  app.add_flag("--keep-largest-component", a.keep_largest,
               "Keep only the largest connected component instead of refusing the mesh");
  app.add_option("--yaw", a.options.render.yaw_deg, "Camera yaw of the pictures, degrees");
  app.add_option("--pitch", a.options.render.pitch_deg, "Camera pitch of the pictures, degrees");
  app.add_option("--size", a.options.render.width, "Width and height of the pictures, pixels");
  app.add_flag("-q,--quiet", a.quiet, "Print nothing but errors");
  app.add_flag("-v,--verbose", a.verbose, "Print every stage");
}

// Reads the mesh. Several components are refused here rather than by the library, so
// that the message names this program's flag.
ff::TriMesh load_mesh(const Args& a, ff::MeshReport& report) {
  ff::MeshReadOptions options;
  options.components =
      a.keep_largest ? ff::ComponentMode::keep_largest : ff::ComponentMode::keep_all;
  ff::TriMesh mesh = ff::read_mesh(a.mesh, options, &report);
  if (!a.keep_largest && report.num_components > 1) {
    std::string sizes;
    for (size_t i = 0; i < report.component_sizes.size() && i < 10; ++i)
      sizes += (i ? ", " : "") + std::to_string(report.component_sizes[i]);
    if (report.component_sizes.size() > 10) sizes += ", ...";
    throw ff::InvalidInput(a.mesh + ": the mesh has " + std::to_string(report.num_components) +
                           " connected components (triangles in each: " + sizes +
                           "); --keep-largest-component keeps only the largest");
  }
  return mesh;
}

// The constraints of the chosen source; a source that constrains no face is an error
// naming that source (the file, or the flag).
ff::FrameConstraints load_constraints(const Args& a, const ff::TriMesh& mesh,
                                      const ff::MeshReport& report) {
  ff::FrameConstraints c;
  if (a.curvature) {
    c = ff::curvature_constraints(mesh, a.curvature_options);
    if (c.faces.empty())
      throw ff::InvalidInput(a.mesh +
                             ": --curvature found no face curved and anisotropic enough to "
                             "constrain (--anisotropy " +
                             CLI::detail::to_string(a.curvature_options.anisotropy) + ")");
  } else if (a.uv_jacobian) {
    const ff::MeshData data = ff::read_mesh_data(a.mesh);
    if (data.FTC.rows() == 0)
      throw ff::InvalidInput(a.mesh + ": --uv-jacobian needs texture coordinates on every face");
    ff::MatXi FTC(mesh.num_faces(), 3);
    for (int f = 0; f < mesh.num_faces(); ++f) FTC.row(f) = data.FTC.row(report.face_source(f));
    c = ff::uv_jacobian_constraints(mesh, data.TC, FTC, a.uv_scale);
    if (c.faces.empty())
      throw ff::InvalidInput(a.mesh +
                             ": --uv-jacobian found no face away from UV seams with a "
                             "non-degenerate UV triangle");
  } else if (ends_with(a.constraints, ".json")) {
    c = ff::read_face_constraints_json(a.constraints, mesh);
    if (c.faces.empty())
      throw ff::InvalidInput(a.constraints +
                             ": constrains no face ('faces' is empty and no 'quads' item "
                             "covers a face of " +
                             a.mesh + ")");
  } else {
    c = ff::read_face_constraints_text(a.constraints, mesh);
    if (c.faces.empty())
      throw ff::InvalidInput(a.constraints +
                             ": constrains no face (every line is blank or a comment)");
  }
  return c;
}

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

int run(const Args& a) {
  const double wall0 = ff::app::StageLog::now(), cpu0 = cpu_seconds();
  if (!a.hatch.empty()) {  // a picture format the name asks for, checked before any work
    ff::app::naming_flag("--hatch", [&] { ff::check_image_format(a.hatch); });
  }
  // The quad outputs: checked before any work, staged, and moved into place together at
  // the end, so that a run that fails leaves none of them (apps/common/output_files.h).
  ff::app::OutputFiles files("framequad");
  if (!a.field_only) {
    files.add_input("the input mesh", a.mesh);
    if (!a.constraints.empty()) files.add_input("-c", a.constraints);
    files.add("-o", a.output);
    if (!a.render.empty())
      files.add("--render", a.render, [](const std::string& p) { ff::check_image_format(p); });
    if (!a.stats.empty()) files.add("--stats", a.stats);
  }
  ff::app::StageLog log;
  log.app = "framequad";
  log.verbose = a.verbose;
  log.bar = !a.quiet && isatty(STDERR_FILENO);
  ff::SurfaceOptions options = a.options;
  options.progress = &ff::app::StageLog::callback;
  options.progress_user = &log;
  options.skip_deform = a.remesh.uniform;

  ff::MeshReport report;
  const ff::TriMesh mesh = load_mesh(a, report);
  const ff::FrameConstraints constraints = load_constraints(a, mesh, report);
  ff::SurfaceSolution s = ff::solve_surface(mesh, constraints, options);
  if (const auto& fr = s.fold_repair; fr.ran && !a.quiet) {
    if (!fr.error.empty())
      std::fprintf(stderr,
                   "framequad: warning: the deformation flips %d triangles and folds %d edges; "
                   "its fold-free repair failed: %s\n",
                   fr.flipped_triangles, fr.folded_edges, fr.error.c_str());
    else if (a.verbose && fr.local)
      std::fprintf(stderr,
                   "  the paper's iteration flipped %d triangles and folded %d edges (%d "
                   "iterations): solved again fold-free in a region of %d faces\n",
                   fr.flipped_triangles, fr.folded_edges, fr.iterations, fr.region_faces);
    else if (a.verbose)
      std::fprintf(stderr,
                   "  the paper's iteration flipped %d triangles and folded %d edges (%d "
                   "iterations): solved again fold-free\n",
                   fr.flipped_triangles, fr.folded_edges, fr.iterations);
  }

  if (!a.deformed_out.empty()) ff::write_surface_deformed_mesh(a.deformed_out, s);
  if (!a.field_out.empty()) ff::write_surface_field(a.field_out, s);
  if (!a.hatch.empty()) {
    const ff::SurfacePictures pictures = ff::render_surface_hatching(s, a.options.render);
    ff::write_image(a.hatch, pictures.field);
    ff::write_image(ff::app::with_suffix(a.hatch, "_deformed"), pictures.deformed);
  }
  const ff::DeformResult& d = s.deformation;
  if (a.field_only) {
    if (!a.stats.empty()) ff::write_surface_stats(a.stats, s, report);
    if (!a.quiet)
      std::fprintf(stderr,
                   "%s: %d faces, %zu constrained, E_d %.4f, %d flipped, %d+%d singularities "
                   "(index sum %g, Euler characteristic %d)\n",
                   a.mesh.c_str(), mesh.num_faces(), constraints.faces.size(), d.E_d,
                   d.flipped_triangles, s.singularities.positive, s.singularities.negative,
                   s.singularities.index_sum, s.euler_characteristic);
    if (a.verbose)
      std::fprintf(stderr,
                   "  interpolate %.3f s, deform %.3f s (%d iterations, %s), hatch %.3f s\n",
                   s.timings.interpolate, s.timings.deform, d.iterations,
                   ff::to_string(d.status), s.timings.hatch);
    return 0;
  }

  ff::RemeshOptions remesh = a.remesh;
  remesh.progress = &ff::app::StageLog::callback;
  remesh.progress_user = &log;
  const ff::RemeshSolution r = ff::remesh_surface(s, remesh);
  if (!r.margin_fallback_error.empty() && !a.quiet)
    std::fprintf(stderr,
                 "framequad: note: with --cross-margin %g the map stayed invalid (%s); made "
                 "again with every constrained face kept (--cross-margin 0)\n",
                 remesh.cross_margin, r.margin_fallback_error.c_str());
  ff::RemeshStatsExtra extra;
  extra.uniform = a.remesh.uniform;
  double t = ff::app::StageLog::now();
  log.update("metrics", 0.0);
  const ff::QuadMetrics m = ff::measure_quad_mesh(r.quads, mesh, s.field);
  log.update("metrics", 1.0);
  extra.metrics_seconds = ff::app::StageLog::now() - t;
  if (!a.render.empty()) {
    t = ff::app::StageLog::now();
    log.update("render", 0.0);
    const ff::Image picture = ff::render_quad_mesh(r.quads, mesh, a.options.render);
    files.write(a.render, [&](const std::string& p) { ff::write_image(p, picture); });
    log.update("render", 1.0);
    extra.render_seconds = ff::app::StageLog::now() - t;
  }
  files.write(a.output, [&](const std::string& p) { ff::write_quad_obj(p, r.quads); });
  extra.total_seconds = ff::app::StageLog::now() - wall0;
  extra.cpu_seconds = cpu_seconds() - cpu0;
  if (!a.stats.empty())
    files.write(a.stats, [&](const std::string& p) {
      ff::write_remesh_stats(p, s, report, r, m, extra);
    });
  files.commit();
  if (!a.quiet)
    std::fprintf(stderr,
                 "%s: %d quads, %d other faces, %d irregular vertices, E_q %.3f, edge "
                 "alignment %.2f deg, Hausdorff %.3f%% (mean %.4f%%), %.2f s\n",
                 a.output.c_str(), m.quads, m.non_quads, m.irregular_vertices,
                 m.frame_fit_error, m.edge_alignment_deg, m.hausdorff_max_percent,
                 m.hausdorff_mean_percent, extra.total_seconds);
  if (a.verbose)
    std::fprintf(stderr,
                 "  interpolate %.3f s, deform %.3f s (E_d %.4f), cross %.3f s, parametrize "
                 "%.3f s, extract %.3f s, metrics %.3f s, CPU %.2f s\n",
                 s.timings.interpolate, s.timings.deform, d.E_d, r.timings.cross,
                 r.timings.parametrize, r.timings.extract, extra.metrics_seconds,
                 extra.cpu_seconds);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app;
  ff::app::init_app(app, "framequad",
                    "pure-quad remeshing of triangle meshes along a frame field (interpolation, "
                    "frame-driven deformation, integer-grid map, quads; cross-hatching pictures).");
  app.footer(
      "Examples:\n"
      "  framequad meshes/bumpy_cube.off -c meshes/bumpy_cube_frame_constraints.txt -o cube.obj "
      "\\\n"
      "            --quads 3000 --stats cube.json --render cube.png\n"
      "  framequad meshes/bumpy_cube.off -c meshes/bumpy_cube_frame_constraints.txt --field-only "
      "\\\n"
      "            --hatch cube.png --stats cube.json\n"
      "  framequad meshes/hand.off --curvature --field-only --deformed-out hand_deformed.obj\n\n"
      "Exit codes: 0 ok, 1 usage error, 2 bad input or I/O error, 3 solver failure.");
  Args args;
  add_flags(app, args);
  return ff::app::main_guarded(
      app, argc, argv, "framequad",
      [&] {
        if (args.constraints.empty() && !args.curvature && !args.uv_jacobian)
          throw CLI::ValidationError(
              "constraints", "one of -c/--constraints, --curvature or --uv-jacobian is required");
        // 0 means "not given" in RemeshOptions; a size the user typed must be a real one.
        for (const auto& [flag, value, range] :
             {std::tuple<const char*, double, const char*>{"--quads", args.remesh.target_quads,
                                                           "must be in [1, 1e8]"},
              {"--edge-length", args.remesh.edge_length, "must be > 0"}})
          if (app.count(flag) > 0 && value == 0.0)
            throw CLI::ValidationError(flag, std::string(flag) + ": " + range + ", got 0");
        if (args.field_only) {
          for (const auto& [flag, given] :
               {std::pair<const char*, bool>{"-o", !args.output.empty()},
                {"--render", !args.render.empty()},
                {"--uniform", args.remesh.uniform},
                {"--quads", args.remesh.target_quads > 0.0},
                {"--edge-length", args.remesh.edge_length > 0.0}})
            if (given)
              throw CLI::ValidationError(flag, std::string(flag) +
                                                   " needs the quad stages; drop --field-only");
        } else if (args.output.empty()) {
          throw CLI::ValidationError("-o", "-o quads.obj is required (or --field-only)");
        }
        if (app.count("--cross-margin") == 0)
          args.remesh.cross_margin = args.constraints.empty() ? 0.0 : kFileCrossMargin;
        if (args.remesh.uniform && !args.deformed_out.empty())
          throw CLI::ValidationError("--uniform",
                                     "--uniform does not deform; drop --deformed-out");
        // The library's own checks of what the flags wrote, named by their flags.
        std::map<std::string, std::string> flags = ff::app::deform_flag_names();
        flags.insert({{"render.yaw_deg", "--yaw"},
                      {"render.pitch_deg", "--pitch"},
                      {"render.width", "--size"}});
        ff::app::validate_options(flags, [&] { args.options.validate(); });
        ff::app::validate_options({{"target_quads", "--quads"},
                                   {"edge_length", "--edge-length"},
                                   {"cross_margin", "--cross-margin"},
                                   {"grid.stiffening_rounds", "--stiffening-rounds"},
                                   {"grid.singular_fan_weight", "--singular-fan-weight"}},
                                  [&] { args.remesh.validate(); });
        ff::app::validate_options({{"anisotropy", "--anisotropy"}},
                                  [&] { args.curvature_options.validate(); });
      },
      [&] { return run(args); });
}
