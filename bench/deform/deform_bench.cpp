// Frame-driven deformation on a real mesh: E_d against wall time for the plain
// local/global iteration and the Anderson-accelerated one (issue 3), in the same
// process.
//
//   deform_bench [mesh.off] [constraints.txt] [lambda] [repeats] [resolve]   ("" = default)
//
// With a fifth argument "resolve" only the re-solving figures are taken.
//
// Defaults: meshes/bumpy_cube.off with meshes/bumpy_cube_frame_constraints.txt,
// lambda = 0.1, repeats = 3. Every row is a fresh run (construction with the
// factorisation, then solve) with a fixed iteration count and tolerance 0; its time
// is the minimum over `repeats` runs (the machine is shared). "setup" is the
// constructor (assembly and factorisation), "solve" the iterations plus the final
// E_d and flip count, "per it" = solve / iterations.
//
// Time to E_d <= 0.040: the smallest iteration count reaching it (bisection over the
// count, E_d taken as non-increasing in it), then the timed run with that count.
// Ratio: against the reference implementation (3.4 s for E_d = 0.047).
//
// Re-solving (issue 7 §5): eight vertices pinned, then moved by 1% of the bounding-box
// diagonal (or the face weights changed), solved by the same FrameDeformer
// (set_pin_positions / set_face_weights, then solve from the previous answer) against
// a fresh FrameDeformer for the new inputs solved from the rest shape, best of
// `repeats`, in the same process.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "framefield/core/mesh_io.h"
#include "framefield/core/sparse_solver.h"
#include "framefield/deform/frame_deformer.h"
#include "framefield/field/constraint_sources.h"
#include "framefield/field/frame_field_interpolation.h"

using namespace framefield;
using Clock = std::chrono::steady_clock;

namespace {

constexpr double kTarget = 0.040;          // E_d to reach
constexpr double kReferenceTime = 3.4;     // reference implementation: seconds ...
constexpr double kReferenceError = 0.047;  // ... for this E_d

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct Run {
  DeformResult result;
  double setup = 0.0;  // constructor: assembly and factorisation
  double solve = 0.0;  // iterations, final E_d and flip count
  double total() const { return setup + solve; }
};

Run run_once(const TriMesh& mesh, const FrameField& field, const DeformOptions& o) {
  Run r;
  auto t0 = Clock::now();
  FrameDeformer deformer(mesh, field, {}, {}, o);
  r.setup = seconds_since(t0);
  t0 = Clock::now();
  r.result = deformer.solve();
  r.solve = seconds_since(t0);
  return r;
}

/// The fastest of `repeats` identical runs.
Run run(const TriMesh& mesh, const FrameField& field, const DeformOptions& o, int repeats) {
  Run best = run_once(mesh, field, o);
  for (int i = 1; i < repeats; ++i) {
    Run r = run_once(mesh, field, o);
    if (r.total() < best.total()) best = std::move(r);
  }
  return best;
}

void print(const char* mode, const Run& r) {
  const int it = std::max(1, r.result.iterations);
  std::printf("%-9s %6d %6d %8.3f %8.3f %8.4f %8.3f %8.4f %12.6e %5d\n", mode, r.result.iterations,
              r.result.accelerated_steps, r.setup, r.solve, r.solve / it, r.total(), r.result.E_d,
              r.result.energy.empty() ? r.result.initial_energy : r.result.energy.back(),
              r.result.flipped_triangles);
}

void print_header() {
  std::printf("%-9s %6s %6s %8s %8s %8s %8s %8s %12s %5s\n", "mode", "iters", "accel", "setup",
              "solve", "per it", "seconds", "E_d", "energy", "flips");
}

/// Smallest iteration count in [1, cap] whose run reaches E_d <= target (cap + 1 if none).
int iterations_to_reach(const TriMesh& mesh, const FrameField& field, DeformOptions o,
                        double target, int cap) {
  int lo = 1, hi = cap + 1;  // invariant: the answer is in [lo, hi]
  while (lo < hi) {
    const int mid = (lo + hi) / 2;
    o.max_iterations = mid;
    if (run_once(mesh, field, o).result.E_d <= target)
      hi = mid;
    else
      lo = mid + 1;
  }
  return lo;
}

/// Best of `repeats` of f() in seconds.
template <class F>
double best_seconds(int repeats, F&& f) {
  double best = 1e300;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = Clock::now();
    f();
    best = std::min(best, seconds_since(t0));
  }
  return best;
}

void resolve_figures(const TriMesh& mesh, const FrameField& field, double lambda, int repeats) {
  DeformOptions o;
  o.lambda = lambda;
  std::vector<Pin> pins, moved;
  const double step = 0.01 * mesh.bbox_diagonal();
  for (int k = 0; k < 8; ++k) {
    const int v = static_cast<int>((static_cast<long long>(k) * mesh.num_vertices()) / 8);
    pins.push_back({v, mesh.V.row(v).transpose()});
    moved.push_back({v, mesh.V.row(v).transpose() + Vec3(step, -0.5 * step, 0.25 * step)});
  }
  std::vector<Vec3> moved_positions;
  for (const Pin& p : moved) moved_positions.push_back(p.position);
  std::vector<int> weighted;  // every third face weighted 10x
  for (int f = 0; f < mesh.num_faces(); f += 3) weighted.push_back(f);
  VecXd weights = VecXd::Ones(mesh.num_faces());
  for (int f : weighted) weights(f) = 10.0;

  std::printf("\nre-solving (8 pins moved by 1%% of the diagonal; tolerance %g):\n", o.tolerance);
  std::printf("%-34s %8s %8s %6s %8s\n", "", "update", "solve", "iters", "E_d");
  FrameDeformer reused(mesh, field, {}, pins, o);
  const DeformResult previous = reused.solve();
  DeformResult r_fresh, r_reused;
  double fresh_setup = 1e300, fresh_solve = 1e300;
  for (int i = 0; i < repeats; ++i) {
    auto t0 = Clock::now();
    FrameDeformer fresh(mesh, field, {}, moved, o);
    fresh_setup = std::min(fresh_setup, seconds_since(t0));
    t0 = Clock::now();
    r_fresh = fresh.solve();
    fresh_solve = std::min(fresh_solve, seconds_since(t0));
  }
  const double t_set = best_seconds(repeats, [&] { reused.set_pin_positions(moved_positions); });
  const double t_warm = best_seconds(repeats, [&] { r_reused = reused.solve(previous.V); });
  std::printf("%-34s %8.3f %8.3f %6d %8.4f\n", "fresh FrameDeformer, from rest", fresh_setup,
              fresh_solve, r_fresh.iterations, r_fresh.E_d);
  std::printf("%-34s %8.3f %8.3f %6d %8.4f\n", "set_pin_positions + warm start", t_set, t_warm,
              r_reused.iterations, r_reused.E_d);
  std::printf("%-34s -> %.1fx faster (update %.0fx, solve %.1fx)\n", "",
              (fresh_setup + fresh_solve) / (t_set + t_warm), fresh_setup / t_set,
              fresh_solve / t_warm);

  // New face weights: a numeric refactorisation against a fresh deformer.
  double fresh_w = 1e300;
  DeformResult r_fresh_w, r_reused_w;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = Clock::now();
    FrameDeformer fresh(mesh, field, weighted, moved, [&] {
      DeformOptions w = o;
      w.fidelity = 10.0;
      return w;
    }());
    fresh_w = std::min(fresh_w, seconds_since(t0));
    if (i == 0) r_fresh_w = fresh.solve(previous.V);
  }
  const double t_weights = best_seconds(repeats, [&] { reused.set_face_weights(weights); });
  r_reused_w = reused.solve(previous.V);
  double max_diff = (r_fresh_w.V - r_reused_w.V).cwiseAbs().maxCoeff();
  std::printf("%-34s %8.3f\n", "fresh FrameDeformer, new weights", fresh_w);
  std::printf("%-34s %8.3f   -> %.1fx faster; same warm solve to %.1e of the diagonal\n",
              "set_face_weights (numeric only)", t_weights, fresh_w / t_weights,
              max_diff / mesh.bbox_diagonal());
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string root = FRAMEFIELD_SOURCE_DIR;
    // An empty argument keeps the default.
    auto arg = [&](int i) { return argc > i && argv[i][0] != '\0' ? std::string(argv[i]) : ""; };
    const std::string mesh_path = !arg(1).empty() ? arg(1) : root + "/meshes/bumpy_cube.off";
    const std::string cons_path =
        !arg(2).empty() ? arg(2) : root + "/meshes/bumpy_cube_frame_constraints.txt";
    const double lambda = !arg(3).empty() ? std::stod(arg(3)) : 0.1;
    const int repeats = !arg(4).empty() ? std::max(1, std::stoi(arg(4))) : 3;

    auto t0 = Clock::now();
    const TriMesh mesh = read_mesh(mesh_path);
    const FrameConstraints cons = read_face_constraints_text(cons_path, mesh);
    const double t_read = seconds_since(t0);
    t0 = Clock::now();
    const FrameField field = interpolate_frame_field(mesh, cons);
    const double t_interp = seconds_since(t0);
    std::printf("mesh %s: %d vertices, %d faces, %zu constrained; core solver %s\n",
                mesh_path.c_str(), mesh.num_vertices(), mesh.num_faces(), cons.faces.size(),
                SpdSolver::backend());
    std::printf("read %.3f s, interpolation %.3f s, lambda %g, best of %d runs\n", t_read, t_interp,
                lambda, repeats);
    std::printf("E_d of the rest shape: %.4f\n\n", deformation_error(mesh, mesh.V, field));
    if (arg(5) == "resolve") {
      resolve_figures(mesh, field, lambda, repeats);
      return 0;
    }

    DeformOptions o;
    o.lambda = lambda;
    o.tolerance = 0.0;

    std::printf("E_d against time (tolerance 0, fixed iteration counts):\n");
    print_header();
    for (int iterations : {10, 20, 50, 100}) {
      o.max_iterations = iterations;
      o.accelerate = false;
      print("plain", run(mesh, field, o, repeats));
      o.accelerate = true;
      print("anderson", run(mesh, field, o, repeats));
    }

    std::printf("\ntime to reach E_d <= %.3f (reference: %.1f s for E_d %.3f):\n", kTarget,
                kReferenceTime, kReferenceError);
    print_header();
    for (bool accelerate : {false, true}) {
      const char* mode = accelerate ? "anderson" : "plain";
      o.accelerate = accelerate;
      const int k = iterations_to_reach(mesh, field, o, kTarget, 200);
      if (k > 200) {
        std::printf("%-9s: E_d %.3f not reached in 200 iterations\n", mode, kTarget);
        continue;
      }
      o.max_iterations = k;
      const Run r = run(mesh, field, o, repeats);
      print(mode, r);
      std::printf("%-16s -> %.2fx faster than the reference\n", "", kReferenceTime / r.total());
    }

    std::printf("\ndefault stopping rule (tolerance %g, cap %d):\n", DeformOptions().tolerance,
                DeformOptions().max_iterations);
    print_header();
    o = DeformOptions();
    o.lambda = lambda;
    for (bool accelerate : {false, true}) {
      o.accelerate = accelerate;
      print(accelerate ? "anderson" : "plain", run(mesh, field, o, 1));
    }
    resolve_figures(mesh, field, lambda, repeats);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "deform_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
