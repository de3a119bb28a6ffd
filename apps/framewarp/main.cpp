// framewarp: warp an image from the command line with sparse frame constraints.
// Parses flags into the library's options, runs the pipeline, writes the outputs.
// Exit codes: 0 ok, 1 usage, 2 bad input or I/O error, 3 solver failure.

#include <unistd.h>
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>

#include "app_main.h"
#include "framefield/core/error.h"
#include "framefield/deform/frame_deformer.h"
#include "framefield/warp2d/frame_warp.h"
#include "framefield/imageio/image_io.h"
#include "framefield/render/hatch.h"
#include "output_files.h"

namespace ff = framefield;

namespace {

struct Args {
  std::string input, constraints, output, mesh_out, stats, hatch, map_out, map_in;
  ff::WarpOptions options;
  std::int64_t max_pixels = ff::kDefaultMaxPixels;
  bool quiet = false, verbose = false;
};

/// The flags that only the solve reads: given with --map-in they would be ignored.
const char* const kSolveOnlyFlags[] = {"--constraints", "--mesh-out",  "--stats",        "--hatch",
                                       "--map-out",     "--triangles", "--min-angle",    "--canvas",
                                       "--fidelity",    "--soft-pins", "--allow-flips",  "--lambda",
                                       "--iterations",  "--tolerance", "--perturbation", "--seed",
                                       "--barrier-threshold", "--barrier-weight"};

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// Stage reports of the library (WarpOptions::progress) and of the app: with -v a
/// line as each stage starts; on a terminal a progress bar for a stage that runs
/// longer than a second, erased when it ends.
struct StageLog {
  bool verbose = false, bar = false;
  std::string stage;
  double start = 0.0;
  int drawn = -1;  // percentage on screen, -1: none

  static void callback(const char* stage, double fraction, void* user) {
    static_cast<StageLog*>(user)->update(stage, fraction);
  }

  void update(const char* name, double fraction) {
    if (stage != name) {
      clear();
      stage = name;
      start = now_seconds();
      if (verbose) std::fprintf(stderr, "framewarp: %s\n", name);
    }
    if (fraction >= 1.0) {
      clear();
      return;
    }
    const int percent = static_cast<int>(100.0 * std::max(0.0, fraction));
    if (!bar || percent == drawn || now_seconds() - start < 1.0) return;
    const int filled = percent * 30 / 100;
    std::fprintf(stderr, "\r  %-11s [%s%s] %3d%%", name, std::string(filled, '#').c_str(),
                 std::string(30 - filled, ' ').c_str(), percent);
    std::fflush(stderr);
    drawn = percent;
  }

  void clear() {
    if (drawn >= 0) std::fprintf(stderr, "\r\033[K");
    drawn = -1;
  }
};

void add_flags(CLI::App& app, Args& a) {
  ff::WarpOptions& o = a.options;
  app.add_option("image", a.input, "Source image (PNG, JPEG, TIFF, EXR, PPM, ...)")->required();
  app.add_option("-c,--constraints", a.constraints, "Constraints file (JSON, version 1)");
  app.add_option("-o,--output", a.output, "Warped image to write (alpha outside the warp)")
      ->required();
  app.add_option("--mesh-out", a.mesh_out,
                 "Write the deformed mesh as OBJ (+ .mtl naming the image)");
  app.add_option("--stats", a.stats, "Write sizes, errors and timings as JSON");
  app.add_option("--hatch", a.hatch,
                 "Write the frame field as cross-hatching over the source (FILE) and over the "
                 "warped image (FILE with _warped before the extension)");
  app.add_option("--map-out", a.map_out, "Save the warp (output pixel -> source position, EXR)");
  app.add_option("--map-in", a.map_in,
                 "Apply a saved warp instead of solving (no constraints needed)");
  app.add_option("--triangles", o.triangulate.target_triangles,
                 "Target number of triangles (0: from the image size)");
  app.add_option("--min-angle", o.triangulate.min_angle_deg,
                 "Minimum triangle angle of the refinement, degrees (0 to 20.7)");
  const std::map<std::string, ff::Interpolation> interp = {{"nearest", ff::Interpolation::nearest},
                                                           {"linear", ff::Interpolation::linear},
                                                           {"cubic", ff::Interpolation::cubic},
                                                           {"lanczos", ff::Interpolation::lanczos}};
  app.add_option("--interp", o.resample.interpolation, "Resampling filter")
      ->transform(ff::app::choice(interp))
      ->option_text("{nearest,linear,cubic,lanczos}=linear");
  const std::map<std::string, ff::WarpOptions::CanvasMode> canvas = {
      {"bbox", ff::WarpOptions::CanvasMode::bbox}, {"source", ff::WarpOptions::CanvasMode::source}};
  app.add_option("--canvas", o.canvas,
                 "Output frame: the warped mesh's bounding box, or the source's size and place")
      ->transform(ff::app::choice(canvas))
      ->option_text("{bbox,source}=bbox");
  app.add_flag("!--no-antialias", o.resample.antialias,
               "Do not filter shrunk regions (faster, aliases)");
  ff::app::add_deform_flags(app, o.deform);
  app.add_option("--fidelity", o.deform.fidelity,
                 "Weight of the constrained faces in the deformation (1: the paper's energy)");
  app.add_flag("--soft-pins", o.deform.soft_pins,
               "Pull pins towards their place instead of holding them exactly");
  app.add_flag("!--allow-flips", o.deform.prevent_flips,
               "Do not limit the deformation steps that would invert triangles");
  app.add_option("--threads", o.resample.threads, "Resampling threads (0: all cores)");
  app.add_option("--max-pixels", a.max_pixels,
                 "Refuse images above this many pixels (input, --map-in map, output canvas)")
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{1} << 40));
  app.add_flag("-q,--quiet", a.quiet, "Print nothing but errors");
  app.add_flag("-v,--verbose", a.verbose, "Print every stage and every constraint's error");
}

void print_report(const Args& a, const ff::WarpSolution& s, const ff::Canvas& canvas,
                  double io_seconds) {
  if (a.quiet) return;
  double worst = 0.0, worst_direction = 0.0;
  for (const auto& r : s.reports) {
    worst = std::max(worst, r.error);
    worst_direction = std::max(worst_direction, r.direction_error);
  }
  std::fprintf(stderr,
               "%s: %lld x %lld, %d triangles, E_d %.4f, %d flipped, worst constraint error "
               "%.1f%% (%.1f%% in the worst direction)\n",
               a.output.c_str(), static_cast<long long>(canvas.width),
               static_cast<long long>(canvas.height), s.mesh.num_faces(), s.deformation.E_d,
               s.deformation.flipped_triangles, 100.0 * worst, 100.0 * worst_direction);
  // The first few warnings; --stats lists them all.
  const size_t shown = std::min<size_t>(s.warnings.size(), 10);
  for (size_t i = 0; i < shown; ++i)
    std::fprintf(stderr, "framewarp: warning: %s\n", s.warnings[i].c_str());
  if (s.warnings.size() > shown)
    std::fprintf(stderr, "framewarp: warning: %zu more warnings (--stats lists them all)\n",
                 s.warnings.size() - shown);
  if (!a.verbose) return;
  std::fprintf(stderr,
               "  triangulate %.3f s, interpolate %.3f s, deform %.3f s (%d iterations, %s), "
               "resample %.3f s, hatch %.3f s, io %.3f s\n",
               s.timings.triangulate, s.timings.interpolate, s.timings.deform,
               s.deformation.iterations, ff::to_string(s.deformation.status), s.timings.resample,
               s.timings.hatch, io_seconds);
  for (const auto& r : s.reports)
    if (r.faces == 0)
      std::fprintf(stderr, "  constraint %d: no face of its own\n", r.item);
    else
      std::fprintf(stderr,
                   "  constraint %d: %d faces, stretch error %.2f%%, worst direction %.2f%%\n",
                   r.item, r.faces, 100.0 * r.error, 100.0 * r.direction_error);
  for (size_t i = 0; i < s.pin_error.size(); ++i)
    std::fprintf(stderr, "  pin %zu: %.3g px from its source position\n", i, s.pin_error[i]);
}

/// Declares every output with the checks of its name and format, before any work: a run
/// that cannot write one of them fails before solving and writes none.
void plan_outputs(const Args& a, ff::app::OutputFiles& files) {
  files.add_input("the input image", a.input);
  if (!a.constraints.empty()) files.add_input("-c", a.constraints);
  if (!a.map_in.empty()) files.add_input("--map-in", a.map_in);
  const auto image_format = [](const std::string& p) { ff::check_image_format(p); };
  files.add("-o", a.output, image_format);
  if (!a.mesh_out.empty()) {
    files.add("--mesh-out", a.mesh_out, [](const std::string& p) {
      if (ff::app::lower_extension(p) != ".obj")
        throw ff::IoError("'" + p + "': the mesh is written as OBJ, the name must end in .obj");
    });
    files.add("the .mtl of --mesh-out", ff::app::with_extension(a.mesh_out, ".mtl"));
  }
  if (!a.map_out.empty())
    files.add("--map-out", a.map_out, [](const std::string& p) { ff::check_warp_map_format(p); });
  if (!a.hatch.empty()) {
    files.add("--hatch", a.hatch, image_format);
    files.add("the deformed hatching of --hatch", ff::app::with_suffix(a.hatch, "_warped"),
              image_format);
  }
  if (!a.stats.empty()) files.add("--stats", a.stats);
}

/// Refuses an output canvas above the pixel limit before it is allocated.
void check_canvas_size(const ff::Canvas& canvas, std::int64_t max_pixels) {
  if (static_cast<double>(canvas.width) * static_cast<double>(canvas.height) >
      static_cast<double>(max_pixels)) {
    throw ff::InvalidInput("the warped image would be " + std::to_string(canvas.width) + " x " +
                           std::to_string(canvas.height) + " pixels, above the limit of " +
                           std::to_string(max_pixels) + " (--max-pixels raises it)");
  }
}

int run(Args& a) {
  StageLog log;
  log.verbose = a.verbose;
  log.bar = !a.quiet && isatty(STDERR_FILENO);
  a.options.progress = &StageLog::callback;
  a.options.progress_user = &log;
  ff::app::OutputFiles files("framewarp");
  plan_outputs(a, files);
  ff::ImageReadOptions limits;
  limits.max_pixels = a.max_pixels;
  limits.max_pixels_hint = "--max-pixels";

  double io = 0.0;
  double t = now_seconds();
  ff::Image source = ff::read_image(a.input, limits);
  io += now_seconds() - t;

  if (!a.map_in.empty()) {
    const ff::WarpMap map =
        ff::app::naming_flag("--map-in", [&] { return ff::read_warp_map(a.map_in, limits); });
    ff::Image out = ff::apply_warp_map(source, map, a.options.resample);
    out.icc_profile = source.icc_profile;
    files.write(a.output, [&](const std::string& p) { ff::write_image(p, out); });
    files.commit();
    if (!a.quiet)
      std::fprintf(stderr, "%s: %lld x %lld, applied %s\n", a.output.c_str(),
                   static_cast<long long>(out.width), static_cast<long long>(out.height),
                   a.map_in.c_str());
    return 0;
  }

  const double w = static_cast<double>(source.width), h = static_cast<double>(source.height);
  const ff::ConstraintSet constraints = ff::read_constraints(a.constraints, w, h);
  ff::WarpSolution solution = ff::solve_warp(w, h, constraints, a.options);
  const ff::Canvas canvas = ff::warp_canvas(solution, a.options.canvas);
  check_canvas_size(canvas, a.max_pixels);
  ff::Image warped = ff::render_warp(source, solution, canvas, a.options.resample,
                                     a.options.progress, a.options.progress_user);
  warped.icc_profile = source.icc_profile;

  log.update("write", 0.0);
  t = now_seconds();
  files.write(a.output, [&](const std::string& p) { ff::write_image(p, warped); });
  if (!a.mesh_out.empty()) {
    files.write(a.mesh_out,
                [&](const std::string& p) { ff::write_warp_obj(p, solution, a.input); });
  }
  if (!a.map_out.empty()) {
    files.write(a.map_out, [&](const std::string& p) {
      ff::write_warp_map(p, ff::warp_map(solution, canvas));
    });
  }
  io += now_seconds() - t;
  if (!a.hatch.empty()) {
    log.update("hatch", 0.0);
    t = now_seconds();
    // Both pictures at the source's scale, so the warped cells compare with the source's.
    ff::HatchOptions ho = ff::picture_hatch_options(source.width, source.height);
    ho.threads = a.options.resample.threads;
    ff::Image hatch = ff::hatch_image(source, solution.mesh, solution.field, ho);
    hatch.icc_profile = source.icc_profile;
    ff::TriMesh deformed = solution.mesh;
    deformed.V = solution.deformation.V;
    deformed.V.col(0).array() -= canvas.origin_x;
    deformed.V.col(1).array() -= canvas.origin_y;
    ff::update_geometry(deformed, "deformed mesh");
    const ff::DeformedField moved =
        ff::deformed_frame_field(solution.mesh, deformed, solution.field);
    ff::Image hatch_warped = ff::hatch_image(warped, deformed, moved.frames, ho);
    hatch_warped.icc_profile = source.icc_profile;
    solution.timings.hatch = now_seconds() - t;
    t = now_seconds();
    files.write(a.hatch, [&](const std::string& p) { ff::write_image(p, hatch); });
    files.write(ff::app::with_suffix(a.hatch, "_warped"),
                [&](const std::string& p) { ff::write_image(p, hatch_warped); });
    io += now_seconds() - t;
  }
  t = now_seconds();
  if (!a.stats.empty()) {
    files.write(a.stats,
                [&](const std::string& p) { ff::write_warp_stats(p, solution, canvas, io); });
  }
  files.commit();
  log.clear();
  io += now_seconds() - t;
  print_report(a, solution, canvas, io);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "framewarp " FRAMEFIELD_VERSION
      ": warp an image with sparse frame constraints (local scale, anisotropy, skew, "
      "orientation).\nThe constraints are interpolated into a smooth frame field, the image mesh "
      "is deformed so that\nevery constrained region gets its requested stretch, and the image is "
      "resampled through it."};
  app.footer(
      "Examples:\n"
      "  framewarp images/astronaut.png -c images/astronaut_magnify.json -o warped.png\n"
      "  framewarp photo.jpg -c c.json -o out.png --stats stats.json --hatch field.png -v\n"
      "  framewarp labels.png --map-in warp.exr --interp nearest -o labels_warped.png\n\n"
      "Exit codes: 0 ok, 1 usage error, 2 bad input or I/O error, 3 solver failure.");
  app.option_defaults()->always_capture_default();
  app.set_version_flag("--version", "framewarp " FRAMEFIELD_VERSION);
  Args args;
  add_flags(app, args);
  return ff::app::main_guarded(
      app, argc, argv, "framewarp",
      [&] {
        if (args.constraints.empty() && args.map_in.empty())
          throw CLI::ValidationError("--constraints",
                                     "one of --constraints or --map-in is required");
        if (!args.map_in.empty())
          for (const char* flag : kSolveOnlyFlags)
            if (app.count(flag) > 0)
              throw CLI::ValidationError(
                  flag, std::string("has no effect with --map-in, which applies a saved warp "
                                    "without solving"));
        std::map<std::string, std::string> flags = ff::app::deform_flag_names("deform.");
        flags.insert({{"triangulate.target_triangles", "--triangles"},
                      {"triangulate.min_angle_deg", "--min-angle"},
                      {"resample.threads", "--threads"}});
        ff::app::validate_options(flags, [&] { args.options.validate(); });
      },
      [&] { return run(args); });
}
