// The fold-free deformation against the paper's unlimited local/global iteration
// on every constraint set of tests/data/flipfree (a 600 x 400 image domain, the
// default triangulation): per set, the worst per-direction stretch error of any
// item (max |sigma - 1| over the singular values of J S^-1, area-weighted), flipped triangles, the smallest area ratio (det J over the requested
// det S), the solver's status, iterations and seconds. Times are printed as the
// ratio fold-free / unlimited measured in the same run, best of `repeats` (and the
// fold-free solve's milliseconds, triangulation and interpolation included).
// The last column checks the promise of issue 6 §1 (README "bench_flipfree"): no
// flipped triangle, no triangle below 1e-3 of its requested area, and the error
// within 6% wherever the unlimited solver gets there without flips, otherwise
// within 2 points of the unlimited solver's error; the exit status is 1 if any set
// breaks it.
//
// usage: bench_flipfree [repeats (3)] [barrier_threshold] [barrier_weight]

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "framefield/warp2d/frame_warp.h"

namespace ff = framefield;
using Clock = std::chrono::steady_clock;

namespace {

struct Figures {
  double worst_error = 0.0;  // max over items of the area-weighted max |sigma - 1|
  double min_area_ratio = 1e300;
  int flips = 0;
  const char* status = "";
  int iterations = 0;
  double seconds = 1e300;
};

Figures measure(const ff::ConstraintSet& set, const ff::WarpOptions& options, int repeats) {
  Figures out;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = Clock::now();
    const ff::WarpSolution s = ff::solve_warp(600, 400, set, options);
    out.seconds = std::min(out.seconds, std::chrono::duration<double>(Clock::now() - t0).count());
    if (r > 0) continue;
    std::vector<double> err(set.items.size(), 0.0), area(set.items.size(), 0.0);
    std::vector<char> constrained(s.mesh.num_faces(), 0);
    for (size_t i = 0; i < s.face_stretch.faces.size(); ++i) {
      const int f = s.face_stretch.faces[i];
      const ff::Mat2 J = ff::image_jacobian(s.mesh, s.deformation.V, f);
      const ff::Mat2& S = s.face_stretch.stretch[i];
      constrained[f] = 1;
      out.min_area_ratio = std::min(out.min_area_ratio, J.determinant() / S.determinant());
      const int item = s.face_stretch.item[i];
      if (item < 0) continue;
      const Eigen::JacobiSVD<ff::Mat2> svd(J * S.inverse());  // 1 iff J = Q S
      const double e = std::max(std::abs(svd.singularValues()(0) - 1.0),
                                std::abs(svd.singularValues()(1) - 1.0));
      err[item] += s.mesh.area(f) * e;
      area[item] += s.mesh.area(f);
    }
    for (int f = 0; f < s.mesh.num_faces(); ++f)
      if (!constrained[f])
        out.min_area_ratio = std::min(
            out.min_area_ratio, ff::image_jacobian(s.mesh, s.deformation.V, f).determinant());
    for (size_t k = 0; k < err.size(); ++k)
      if (area[k] > 0.0) out.worst_error = std::max(out.worst_error, err[k] / area[k]);
    out.flips = s.deformation.flipped_triangles;
    out.status = ff::to_string(s.deformation.status);
    out.iterations = s.deformation.iterations;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  ff::WarpOptions fold_free;
  if (argc > 2) fold_free.deform.barrier_threshold = std::atof(argv[2]);
  if (argc > 3) fold_free.deform.barrier_weight = std::atof(argv[3]);
  ff::WarpOptions unlimited = fold_free;
  unlimited.deform.prevent_flips = false;

  std::vector<std::filesystem::path> files;
  for (const auto& e :
       std::filesystem::directory_iterator(FRAMEFIELD_SOURCE_DIR "/tests/data/flipfree"))
    if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());

  std::printf("%-18s | %-34s | %-44s | %-10s | %s\n", "constraints",
              "unlimited: error flips min-area", "fold-free: error flips min-area status it",
              "ms, ratio", "promise (bound)");
  double ratio_sum = 0.0;
  int broken = 0;
  for (const auto& path : files) {
    const ff::ConstraintSet set = ff::read_constraints(path.string(), 600, 400);
    const Figures u = measure(set, unlimited, repeats);
    const Figures f = measure(set, fold_free, repeats);
    const double ratio = f.seconds / u.seconds;
    ratio_sum += ratio;
    const double bound =
        (u.worst_error <= 0.06 && u.flips == 0) ? 0.06 : u.worst_error + 0.02;
    const bool kept = f.flips == 0 && f.min_area_ratio > 1e-3 && f.worst_error <= bound;
    if (!kept) ++broken;
    std::printf(
        "%-18s | %6.1f%% %5d %9.2g %10s | %6.1f%% %5d %9.2g %-13s %4d | %4.0f %5.2f | %s (%.1f%%)\n",
        path.stem().c_str(), 100 * u.worst_error, u.flips, u.min_area_ratio, "",
        100 * f.worst_error, f.flips, f.min_area_ratio, f.status, f.iterations, 1e3 * f.seconds,
        ratio,
        kept ? "kept" : "BROKEN", 100 * bound);
  }
  std::printf("mean time ratio fold-free / unlimited: %.2f (best of %d runs each)\n",
              ratio_sum / files.size(), repeats);
  std::printf("promise kept on %d of %zu sets\n", static_cast<int>(files.size()) - broken,
              files.size());
  return broken == 0 ? 0 : 1;
}
