// The fold-free warp's accuracy rounds (detail/accuracy_rounds.h): reweighting the
// faces of the items that end above the warning until they meet it without folding.

#include "framefield/warp2d/detail/accuracy_rounds.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>

#include "framefield/deform/barrier.h"

namespace framefield {
namespace detail {

namespace {

/// Per face of `stretch` (in its order), the per-direction error at V.
std::vector<double> face_errors(const TriMesh& mesh, const FaceStretch& stretch, const MatXd& V) {
  std::vector<double> e(stretch.faces.size(), 0.0);
  for (size_t i = 0; i < stretch.faces.size(); ++i) {
    const Vec2 sigma = signed_singular_values(image_jacobian(mesh, V, stretch.faces[i]) *
                                              stretch.stretch[i].inverse());
    e[i] = std::max(std::abs(sigma(0) - 1.0), std::abs(sigma(1) - 1.0));
  }
  return e;
}

}  // namespace

std::vector<double> item_direction_errors(const TriMesh& mesh, const FaceStretch& stretch,
                                          const MatXd& V, size_t items) {
  const std::vector<double> e = face_errors(mesh, stretch, V);
  std::vector<double> err(items, 0.0), area(items, 0.0);
  for (size_t i = 0; i < e.size(); ++i) {
    const int item = stretch.item[i];
    if (item < 0) continue;
    const double a = mesh.area(stretch.faces[i]);
    err[item] += a * e[i];
    area[item] += a;
  }
  for (size_t k = 0; k < items; ++k) err[k] = area[k] > 0.0 ? err[k] / area[k] : 0.0;
  return err;
}

namespace {

double worst_of(const std::vector<double>& e) {
  return e.empty() ? 0.0 : *std::max_element(e.begin(), e.end());
}

/// Smallest det J / det S over the faces (S = I where nothing is requested).
double smallest_area_ratio(const TriMesh& mesh, const FaceStretch& stretch, const MatXd& V) {
  std::vector<double> requested(mesh.num_faces(), 1.0);
  for (size_t i = 0; i < stretch.faces.size(); ++i)
    requested[stretch.faces[i]] = stretch.stretch[i].determinant();
  double smallest = std::numeric_limits<double>::infinity();
  for (int f = 0; f < mesh.num_faces(); ++f)
    smallest = std::min(smallest, image_jacobian(mesh, V, f).determinant() / requested[f]);
  return smallest;
}

}  // namespace

int run_accuracy_rounds(const TriMesh& mesh, const FrameField& field, const FaceStretch& stretch,
                        size_t items, const std::vector<int>& weighted,
                        const std::vector<Pin>& pins, const DeformOptions& options,
                        DeformResult& result) {
  // A solve cut short by the iteration cap (or a stop request) stays as the caller
  // limited it.
  if (!options.prevent_flips || items == 0 || result.status == DeformStatus::iteration_cap ||
      result.status == DeformStatus::stopped)
    return 0;
  std::vector<double> errors = item_direction_errors(mesh, stretch, result.V, items);
  double best = worst_of(errors);
  if (!(best > kConstraintErrorWarning)) return 0;
  // A round may not squash a face below this fraction of its requested area (nor
  // below what the first solve left).
  const double area_floor =
      std::min(kAccuracyAreaFloor, smallest_area_ratio(mesh, stretch, result.V));

  // The rounds start with the lowered barrier threshold; a round that squashes a face
  // below the floor is repeated, once, with the caller's threshold, which then stays.
  // Every round starts from the last one's result, so each needs less accuracy than a
  // single solve: 100 x the caller's tolerance (not above 1e-3 unless the caller's is).
  DeformOptions strict_options = options;
  strict_options.tolerance =
      std::min(100.0 * options.tolerance, std::max(options.tolerance, 1e-3));
  DeformOptions loose = strict_options;
  loose.barrier_threshold = 0.4 * options.barrier_threshold;
  std::unique_ptr<FrameDeformer> deformer =
      std::make_unique<FrameDeformer>(mesh, field, weighted, pins, loose);
  bool strict = false;
  std::vector<double> gain(items, 1.0);
  int total_iterations = result.iterations, rounds = 0;
  MatXd V = result.V;
  constexpr double kFloor = 0.02;  // keeps the weights of faces near 0 error bounded
  for (int round = 1; round <= kAccuracyRounds; ++round) {
    for (size_t k = 0; k < items; ++k)
      if (errors[k] > kConstraintErrorWarning) gain[k] *= 3.0;
    // Mean of 1 / (e_f + floor) over each item's area, so that the item's mean weight
    // is fidelity x gain.
    const std::vector<double> e = face_errors(mesh, stretch, V);
    std::vector<double> inv_sum(items, 0.0), area(items, 0.0);
    for (size_t i = 0; i < e.size(); ++i) {
      const int k = stretch.item[i];
      if (k < 0) continue;
      const double a = mesh.area(stretch.faces[i]);
      inv_sum[k] += a / (e[i] + kFloor);
      area[k] += a;
    }
    VecXd w = VecXd::Ones(mesh.num_faces());
    for (size_t i = 0; i < e.size(); ++i) {
      const int k = stretch.item[i];
      if (k < 0) continue;
      w(stretch.faces[i]) =
          options.fidelity * gain[k] * area[k] / (inv_sum[k] * (e[i] + kFloor));
    }
    if (!w.allFinite()) break;  // a fidelity near the largest double
    deformer->set_face_weights(w);
    DeformResult r = deformer->solve(V);
    ++rounds;
    total_iterations += r.iterations;
    if (!(smallest_area_ratio(mesh, stretch, r.V) >= area_floor)) {
      if (strict) break;
      strict = true;
      deformer =
          std::make_unique<FrameDeformer>(mesh, field, weighted, pins, strict_options);
      deformer->set_face_weights(w);
      r = deformer->solve(V);
      total_iterations += r.iterations;
      if (!(smallest_area_ratio(mesh, stretch, r.V) >= area_floor)) break;
    }
    const DeformStatus status = r.status;
    V = r.V;
    errors = item_direction_errors(mesh, stretch, V, items);
    const double worst = worst_of(errors);
    const bool improved = worst < best - 1e-3;
    if (worst < best) {
      best = worst;
      result = std::move(r);
    }
    if (!improved || !(best > kConstraintErrorWarning) || status == DeformStatus::stopped)
      break;
  }
  result.iterations = total_iterations;
  return rounds;
}

}  // namespace detail
}  // namespace framefield
