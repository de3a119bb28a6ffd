// framewarp: warp an image from the command line with sparse frame constraints.
// Parses flags into the library's options, runs the pipeline, writes the outputs.
// Exit codes: 0 ok, 1 usage, 2 bad input or I/O error, 3 solver failure.

#include <unistd.h>
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "app_main.h"
#include "stage_log.h"
#include "batch.h"
#include "framefield/core/error.h"
#include "framefield/deform/frame_deformer.h"
#include "framefield/warp2d/frame_warp.h"
#include "framefield/imageio/image_io.h"
#include "framefield/render/deformed_hatch.h"
#include "framefield/render/hatch.h"
#include "mesh_mode.h"
#include "output_files.h"
#include "framefield/warp2d/mesh_warp.h"

namespace ff = framefield;

namespace {

struct Args {
  std::vector<std::string> inputs;
  std::string list, constraints, output, mesh_out, stats, hatch, map_out, map_in, edges;
  std::string texture, render;  ///< mesh input only
  ff::WarpOptions options;
  std::int64_t max_pixels = ff::kDefaultMaxPixels;
  bool quiet = false, verbose = false, refine = false;
  int jobs = 0;
  bool keep_going = false, skip_existing = false;
};

/// One image's job: its input and its outputs, fields ({stem}, ...) filled in.
struct Paths {
  std::string input, constraints, output, mesh_out, stats, hatch, map_out, map_in;
};

/// The outputs of `p` with the flags that name them (the derived .mtl and _warped files too).
std::vector<std::pair<std::string, std::string>> outputs_of(const Paths& p) {
  std::vector<std::pair<std::string, std::string>> out = {{"-o", p.output}};
  if (!p.mesh_out.empty()) {
    out.emplace_back("--mesh-out", p.mesh_out);
    out.emplace_back("the .mtl of --mesh-out", ff::app::with_extension(p.mesh_out, ".mtl"));
  }
  if (!p.map_out.empty()) out.emplace_back("--map-out", p.map_out);
  if (!p.hatch.empty()) {
    out.emplace_back("--hatch", p.hatch);
    out.emplace_back("the deformed hatching of --hatch", ff::app::with_suffix(p.hatch, "_warped"));
  }
  if (!p.stats.empty()) out.emplace_back("--stats", p.stats);
  return out;
}

/// The job of the `index`-th input.
Paths paths_of(const Args& a, const std::string& input, std::size_t index) {
  const auto fill = [&](const std::string& pattern, const char* flag) {
    return pattern.empty() ? pattern : ff::app::expand_fields(pattern, input, index, flag);
  };
  Paths p;
  p.input = input;
  p.constraints = fill(a.constraints, "-c");
  p.output = fill(a.output, "-o");
  p.mesh_out = fill(a.mesh_out, "--mesh-out");
  p.stats = fill(a.stats, "--stats");
  p.hatch = fill(a.hatch, "--hatch");
  p.map_out = fill(a.map_out, "--map-out");
  p.map_in = fill(a.map_in, "--map-in");
  return p;
}

/// Warps solved once for the images of one size with one constraints file (a clip, a data
/// set): the first job of a key solves, the jobs that ask meanwhile wait for it, later ones
/// take it. At most `capacity` solutions are kept (the least recently used is dropped; a key
/// asked for again is solved again, to the same result), so memory follows the jobs.
class SolutionCache {
 public:
  using Key = std::tuple<std::string, std::int64_t, std::int64_t>;
  using Solution = std::shared_ptr<const ff::WarpSolution>;

  explicit SolutionCache(std::size_t capacity) : capacity_(capacity) {}

  template <class Solve>
  Solution get(const Key& key, Solve&& solve) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (auto it = entries_.find(key); it != entries_.end()) {
      it->second.last_use = ++clock_;
      std::shared_future<Solution> f = it->second.future;
      lock.unlock();
      return f.get();
    }
    std::promise<Solution> promise;
    std::shared_future<Solution> f = promise.get_future().share();
    entries_[key] = {f, ++clock_};
    while (entries_.size() > capacity_) {
      auto oldest = entries_.end();
      for (auto it = entries_.begin(); it != entries_.end(); ++it)
        if (it->first != key && (oldest == entries_.end() ||
                                 it->second.last_use < oldest->second.last_use))
          oldest = it;
      if (oldest == entries_.end()) break;
      entries_.erase(oldest);  // a job waiting on it holds its own copy of the future
    }
    lock.unlock();
    try {
      promise.set_value(std::make_shared<const ff::WarpSolution>(solve()));
    } catch (...) {
      promise.set_exception(std::current_exception());
    }
    return f.get();
  }

 private:
  struct Entry {
    std::shared_future<Solution> future;
    std::uint64_t last_use = 0;
  };
  std::mutex mutex_;
  std::map<Key, Entry> entries_;
  std::size_t capacity_;
  std::uint64_t clock_ = 0;
};

std::string file_key(const std::string& path) {
  std::error_code ec;
  const auto key = std::filesystem::weakly_canonical(std::filesystem::absolute(path), ec);
  return ec ? path : key.string();
}

/// The flags that only the solve reads: given with --map-in they would be ignored.
const char* const kSolveOnlyFlags[] = {"--constraints", "--mesh-out",  "--stats",        "--hatch",
                                       "--map-out",     "--triangles", "--min-angle",    "--canvas",
                                       "--fidelity",    "--soft-pins", "--allow-flips",  "--lambda",
                                       "--iterations",  "--tolerance", "--perturbation", "--seed",
                                       "--barrier-threshold", "--barrier-weight"};

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

using ff::app::StageLog;

void add_flags(CLI::App& app, Args& a) {
  ff::WarpOptions& o = a.options;
  app.add_option("images", a.inputs,
                 "Source images (PNG, JPEG, TIFF, EXR, PPM, ...); with several, the output "
                 "names need {stem}, {name}, {dir} or {index}");
  app.add_option("--list", a.list, "Read the source images from this file, one path a line");
  app.add_option("-c,--constraints", a.constraints,
                 "Constraints file (JSON, version 1); may hold {stem} etc. (one per image)");
  app.add_option("-o,--output", a.output,
                 "Warped image to write (alpha outside the warp); fields {stem}, {name}, {dir}, "
                 "{index} are filled in per image, as in every output name")
      ->required();
  app.add_option("-j,--jobs", a.jobs, "Images warped at once (0: one per core)")
      ->check(CLI::Range(0, 1024));
  app.add_flag("--keep-going", a.keep_going,
               "Go on after an image fails (reported by name, exit code 2 at the end)");
  app.add_flag("--skip-existing", a.skip_existing,
               "Skip the images whose outputs all exist (outputs are written whole or not at "
               "all, so an existing one is complete): resumes a batch");
  app.add_option("--mesh-out", a.mesh_out,
                 "Write the deformed mesh as OBJ (+ .mtl naming the image)");
  app.add_option("--stats", a.stats, "Write sizes, errors and timings as JSON");
  app.add_option("--edges", a.edges,
                 "Mesh input only: draw the mesh's edges before (grey) and after (blue) as an "
                 "image");
  app.add_flag("--refine", a.refine,
               "Mesh input only: solve on a refined copy of the mesh (the region outlines and "
               "pins inserted, --triangles and --min-angle as for images) and move the mesh's "
               "vertices with it; for coarse meshes");
  app.add_option("--texture", a.texture,
                 "Mesh input only: the image the mesh's vt refer to (with --render)");
  app.add_option("--render", a.render,
                 "Mesh input only: draw the warped mesh textured by --texture through its vt, "
                 "at the texture's resolution on the unwarped mesh");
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
                 "Refuse images above this many pixels (input, --map-in map, output canvas)");
  app.add_flag("-q,--quiet", a.quiet, "Print nothing but errors");
  app.add_flag("-v,--verbose", a.verbose, "Print every stage and every constraint's error");
}

void print_report(const Args& a, const Paths& p, const ff::WarpSolution& s,
                  const ff::Canvas& canvas, double io_seconds, bool summary_line) {
  if (a.quiet) return;
  double worst = 0.0, worst_direction = 0.0;
  for (const auto& r : s.reports) {
    worst = std::max(worst, r.error);
    worst_direction = std::max(worst_direction, r.direction_error);
  }
  if (summary_line)
  std::fprintf(stderr,
               "%s: %lld x %lld, %d triangles, E_d %.4f, %d flipped, worst constraint error "
               "%.1f%% (%.1f%% in the worst direction)\n",
               p.output.c_str(), static_cast<long long>(canvas.width),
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
void plan_outputs(const Paths& a, ff::app::OutputFiles& files) {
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

/// Warps one image. `batch`: one of several jobs (no stage lines or bars, the summary line
/// only with -v); `cache` shares solves between images (may be null).
int run_one(const Args& args, const Paths& a, bool batch, SolutionCache* cache) {
  StageLog log;
  log.app = "framewarp";
  log.verbose = args.verbose && !batch;
  log.bar = !args.quiet && !batch && isatty(STDERR_FILENO);
  ff::WarpOptions options = args.options;
  options.progress = &StageLog::callback;
  options.progress_user = &log;
  ff::app::OutputFiles files("framewarp");
  plan_outputs(a, files);
  ff::ImageReadOptions limits;
  limits.max_pixels = args.max_pixels;
  limits.max_pixels_hint = "--max-pixels";

  double io = 0.0;
  double t = now_seconds();
  ff::Image source = ff::read_image(a.input, limits);
  io += now_seconds() - t;

  if (!a.map_in.empty()) {
    const ff::WarpMap map =
        ff::app::naming_flag("--map-in", [&] { return ff::read_warp_map(a.map_in, limits); });
    ff::Image out = ff::apply_warp_map(source, map, options.resample);
    out.icc_profile = source.icc_profile;
    files.write(a.output, [&](const std::string& p) { ff::write_image(p, out); });
    files.commit();
    if (!args.quiet && (!batch || args.verbose))
      std::fprintf(stderr, "%s: %lld x %lld, applied %s\n", a.output.c_str(),
                   static_cast<long long>(out.width), static_cast<long long>(out.height),
                   a.map_in.c_str());
    return 0;
  }

  const double w = static_cast<double>(source.width), h = static_cast<double>(source.height);
  const auto solve = [&] {
    const ff::ConstraintSet constraints = ff::read_constraints(a.constraints, w, h);
    return ff::solve_warp(w, h, constraints, options);
  };
  ff::WarpSolution solution =
      cache ? *cache->get({file_key(a.constraints), source.width, source.height}, solve)
            : solve();
  const ff::Canvas canvas = ff::warp_canvas(solution, options.canvas);
  check_canvas_size(canvas, args.max_pixels);
  ff::Image warped = ff::render_warp(source, solution, canvas, options.resample,
                                     options.progress, options.progress_user);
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
    ho.threads = options.resample.threads;
    ff::Image hatch = ff::hatch_image(source, solution.mesh, solution.field, ho);
    hatch.icc_profile = source.icc_profile;
    ff::Image hatch_warped =
        ff::hatch_deformed_image(warped, solution.mesh, solution.deformation.V, solution.field,
                                 ff::Vec2(canvas.origin_x, canvas.origin_y), ho);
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
  print_report(args, a, solution, canvas, io, !batch || args.verbose);
  return 0;
}

/// True if every output of `p` exists as a file.
bool outputs_exist(const Paths& p) {
  for (const auto& [flag, path] : outputs_of(p)) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return false;
  }
  return true;
}

int run(Args& a) {
  if (a.inputs.size() == 1 && a.list.empty() && ff::is_mesh_path(a.inputs[0])) {
    ff::app::MeshRun r;
    r.input = a.inputs[0];
    r.constraints = a.constraints;
    r.output = a.output;
    r.stats = a.stats;
    r.edges = a.edges;
    r.texture = a.texture;
    r.hatch = a.hatch;
    r.refine = a.refine;
    r.render = a.render;
    r.max_pixels = a.max_pixels;
    r.options = a.options;
    r.quiet = a.quiet;
    r.verbose = a.verbose;
    return ff::app::run_mesh(r);
  }
  std::vector<std::string> inputs = a.inputs;
  if (!a.list.empty()) {
    const std::vector<std::string> listed = ff::app::read_list(a.list);
    inputs.insert(inputs.end(), listed.begin(), listed.end());
  }
  std::vector<Paths> jobs;
  std::vector<ff::app::BatchItem> items;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    jobs.push_back(paths_of(a, inputs[i], i));
    items.push_back({inputs[i], outputs_of(jobs.back())});
  }
  const bool batch = inputs.size() > 1 || !a.list.empty();
  if (!batch) {
    if (a.skip_existing && outputs_exist(jobs[0])) {
      if (!a.quiet) std::fprintf(stderr, "%s: skipped, its outputs exist\n", jobs[0].output.c_str());
      return 0;
    }
    return run_one(a, jobs[0], false, nullptr);
  }
  ff::app::check_plan(items);

  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  ff::app::BatchOptions bo;
  bo.jobs = a.jobs > 0 ? a.jobs : cores;
  bo.keep_going = a.keep_going;
  bo.quiet = a.quiet;
  bo.progress = !a.quiet && isatty(STDERR_FILENO);
  // The cores left to each image's resampling (its result does not depend on the count).
  if (a.options.resample.threads == 0)
    a.options.resample.threads = std::max(1, cores / std::min<int>(bo.jobs, inputs.size()));
  // Images of one size with one constraints file share a solve.
  SolutionCache cache(2 * static_cast<std::size_t>(bo.jobs));
  return ff::app::run_batch(
             items,
             [&](std::size_t i) {
               const Paths& p = jobs[i];
               if (a.skip_existing && outputs_exist(p)) return -1;
               return run_one(a, p, true, &cache);
             },
             bo)
      .exit_code;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app;
  ff::app::init_app(
      app, "framewarp",
      "warp an image with sparse frame constraints (local scale, anisotropy, skew, "
      "orientation).\nThe constraints are interpolated into a smooth frame field, the image mesh "
      "is deformed so that\nevery constrained region gets its requested stretch, and the image is "
      "resampled through it.");
  app.footer(
      "Examples:\n"
      "  framewarp images/astronaut.png -c images/astronaut_magnify.json -o warped.png\n"
      "  framewarp photo.jpg -c c.json -o out.png --stats stats.json --hatch field.png -v\n"
      "  framewarp labels.png --map-in warp.exr --interp nearest -o labels_warped.png\n"
      "  framewarp plate.obj -c c.json -o plate_warped.obj --stats s.json --edges edges.png\n"
      "  framewarp plate.obj -c c.json -o out.obj --refine --texture photo.png --render out.png\n\n"
      "Exit codes: 0 ok, 1 usage error, 2 bad input or I/O error, 3 solver failure.");
  Args args;
  add_flags(app, args);
  return ff::app::main_guarded(
      app, argc, argv, "framewarp",
      [&] {
        if (args.inputs.empty() && args.list.empty())
          throw CLI::ValidationError("images", "give a source image, several, or --list FILE");
        if (args.constraints.empty() && args.map_in.empty())
          throw CLI::ValidationError("--constraints",
                                     "one of --constraints or --map-in is required");
        bool mesh = false;
        for (const std::string& in : args.inputs) mesh = mesh || ff::is_mesh_path(in);
        if (mesh && (args.inputs.size() > 1 || !args.list.empty()))
          throw CLI::ValidationError("images", "a mesh (.obj, .off, .ply) is warped on its own; "
                                               "batch mode takes images only");
        if (mesh)
          for (const char* flag : {"--map-in", "--map-out", "--mesh-out", "--canvas"})
            if (app.count(flag) > 0)
              throw CLI::ValidationError(flag, "is for images; a mesh input takes -c, -o "
                                               "(.obj/.off/.ply), --stats, --edges, --hatch, "
                                               "--refine, --texture and --render");
        if (!mesh)
          for (const char* flag : {"--edges", "--texture", "--render", "--refine"})
            if (app.count(flag) > 0)
              throw CLI::ValidationError(flag, "is for mesh inputs (.obj, .off, .ply)");
        if (mesh && !args.refine)
          for (const char* flag : {"--triangles", "--min-angle"})
            if (app.count(flag) > 0)
              throw CLI::ValidationError(flag, "sizes the refinement of a mesh: give --refine too "
                                               "(without it the mesh's own faces are solved on)");
        if (!args.render.empty() && args.texture.empty())
          throw CLI::ValidationError("--render", "needs --texture IMAGE, the image the mesh's vt "
                                                 "refer to");
        if (!args.texture.empty() && args.render.empty())
          throw CLI::ValidationError("--texture", "is drawn by --render FILE; give both");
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
        ff::ImageReadOptions limits;
        limits.max_pixels = args.max_pixels;
        ff::app::validate_options({{"max_pixels", "--max-pixels"}}, [&] { limits.validate(); });
      },
      [&] { return run(args); });
}
