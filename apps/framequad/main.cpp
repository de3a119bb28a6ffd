// framequad: frame fields on triangle meshes. This version computes the field,
// its frame-driven deformation and the pictures (--field-only); quad extraction
// builds on it. Flags -> library options (SurfaceOptions) -> run (solve_surface,
// surface/surface_pipeline.h) -> report. Reading the mesh and choosing the constraint
// source stay here: their messages name this program's flags.
// Exit codes: 0 ok, 1 usage, 2 bad input or I/O error, 3 solver failure.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>

#include "app_main.h"
#include "framefield/core/error.h"
#include "framefield/core/mesh_io.h"
#include "framefield/field/constraint_sources.h"
#include "framefield/imageio/image_io.h"
#include "framefield/surface/surface_pipeline.h"

namespace ff = framefield;

namespace {

struct Args {
  std::string mesh, constraints, deformed_out, field_out, hatch, stats;
  bool curvature = false, uv_jacobian = false, field_only = false;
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
  app.add_option("--deformed-out", a.deformed_out, "Write the deformed mesh (same connectivity)");
  app.add_option("--field-out", a.field_out,
                 "Write the input frame field, one line per face: v1x v1y v1z v2x v2y v2z");
  app.add_option("--hatch", a.hatch,
                 "Write cross-hatching pictures: the input field (FILE) and the deformed mesh "
                 "with its cross field (FILE with _deformed before the extension)");
  app.add_option("--stats", a.stats, "Write sizes, E_d, singularities and timings as JSON");
  ff::app::add_deform_flags(app, a.options.deform);
  app.add_flag("--prevent-flips", a.options.deform.prevent_flips,
               "Fold-free deformation with the injectivity barrier (experimental on surfaces)");
  app.add_option("--uv-scale", a.uv_scale, "UV length of one cell for --uv-jacobian")
      ->check(ff::app::finite_range(1e-9, 1e9));
  app.add_option("--anisotropy", a.curvature_options.anisotropy,
                 "--curvature: minimum (|k1| - |k2|) / |k1| of a constrained face")
      ->check(ff::app::finite_range(0.0, 1.0));
  app.add_flag("--keep-largest-component", a.keep_largest,
               "Keep only the largest connected component instead of refusing the mesh");
  app.add_option("--yaw", a.options.render.yaw_deg, "Camera yaw of the pictures, degrees")
      ->check(ff::app::finite_range(-360.0, 360.0));
  app.add_option("--pitch", a.options.render.pitch_deg, "Camera pitch of the pictures, degrees")
      ->check(ff::app::finite_range(-89.0, 89.0));
  app.add_option("--size", a.options.render.width, "Width and height of the pictures, pixels")
      ->check(CLI::Range(16, 16384));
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

int run(const Args& a) {
  if (!a.hatch.empty()) {  // a picture format the name asks for, checked before any work
    ff::app::naming_flag("--hatch", [&] { ff::check_image_format(a.hatch); });
  }
  ff::MeshReport report;
  const ff::TriMesh mesh = load_mesh(a, report);
  const ff::FrameConstraints constraints = load_constraints(a, mesh, report);
  ff::SurfaceSolution s = ff::solve_surface(mesh, constraints, a.options);

  if (!a.deformed_out.empty()) ff::write_surface_deformed_mesh(a.deformed_out, s);
  if (!a.field_out.empty()) ff::write_surface_field(a.field_out, s);
  if (!a.hatch.empty()) {
    const ff::SurfacePictures pictures = ff::render_surface_hatching(s, a.options.render);
    ff::write_image(a.hatch, pictures.field);
    ff::write_image(ff::app::with_suffix(a.hatch, "_deformed"), pictures.deformed);
  }
  if (!a.stats.empty()) ff::write_surface_stats(a.stats, s, report);

  const ff::DeformResult& d = s.deformation;
  if (!a.quiet)
    std::fprintf(stderr,
                 "%s: %d faces, %zu constrained, E_d %.4f, %d flipped, %d+%d singularities "
                 "(index sum %g, Euler characteristic %d)\n",
                 a.mesh.c_str(), mesh.num_faces(), constraints.faces.size(), d.E_d,
                 d.flipped_triangles, s.singularities.positive, s.singularities.negative,
                 s.singularities.index_sum, s.euler_characteristic);
  if (a.verbose)
    std::fprintf(stderr, "  interpolate %.3f s, deform %.3f s (%d iterations, %s), hatch %.3f s\n",
                 s.timings.interpolate, s.timings.deform, d.iterations, ff::to_string(d.status),
                 s.timings.hatch);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"framequad " FRAMEFIELD_VERSION
               ": frame fields on triangle meshes (interpolation, frame-driven deformation, "
               "cross-hatching pictures)."};
  app.footer(
      "Examples:\n"
      "  framequad meshes/bumpy_cube.off -c meshes/bumpy_cube_frame_constraints.txt --field-only "
      "\\\n"
      "            --hatch cube.png --stats cube.json\n"
      "  framequad meshes/hand.off --curvature --field-only --deformed-out hand_deformed.obj\n\n"
      "Exit codes: 0 ok, 1 usage error, 2 bad input or I/O error, 3 solver failure.");
  app.option_defaults()->always_capture_default();
  app.set_version_flag("--version", "framequad " FRAMEFIELD_VERSION);
  Args args;
  add_flags(app, args);
  return ff::app::main_guarded(
      app, argc, argv, "framequad",
      [&] {
        if (args.constraints.empty() && !args.curvature && !args.uv_jacobian)
          throw CLI::ValidationError(
              "constraints", "one of -c/--constraints, --curvature or --uv-jacobian is required");
        if (!args.field_only)
          throw CLI::ValidationError(
              "--field-only", "quad extraction is not part of this version; pass --field-only");
        // The library's own checks of what the flags wrote, named by their flags.
        ff::app::validate_options(ff::app::deform_flag_names(), [&] { args.options.validate(); });
      },
      [&] { return run(args); });
}
