// The fold-free solver: L-BFGS on the energy plus the injectivity barriers, with the
// factored global matrix (reweighted by the barrier's curvature) as the initial
// inverse Hessian, every step limited to before the first inversion
// (docs/deformation.md, "Fold-free").

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "framefield/core/error.h"
#include "framefield/deform/detail/deform_checks.h"
#include "framefield/deform/detail/deformer_state.h"
#include "framefield/deform/detail/line_search.h"
#include "framefield/deform/injectivity.h"
#include "framefield/deform/lbfgs.h"

namespace framefield {
namespace detail {

void DeformerState::solve_fold_free(MatXd& P, DeformResult& res) {
  const DeformOptions& o = opt;
  // Every solve starts from the unweighted preconditioner, so that its result does not
  // depend on earlier solves.
  if (n_free > 0 && (precond_weight.array() != 1.0).any()) {
    precond_weight = VecXd::Ones(nf);
    refactor_preconditioner(precond_weight);
  }
  std::vector<Mat32> T(nf), Tc(nf);
  MatXd grad, grad_c;
  update_frame_normals(P);
  double E = objective(P, T, &grad);
  if (!std::isfinite(E))
    throw SolverError(
        "FrameDeformer::solve: the start shape has a degenerate or inverted triangle");
  if (!planar && pins.empty() && n_free > 0 && o.max_iterations > 0) {
    // Surfaces: first the size the frames ask for (a scaling folds nothing).
    MatXd S = scaled_to_fit(P);
    MatXd grad_s;
    update_frame_normals(S);
    const double Es = objective(S, Tc, &grad_s);
    if (std::isfinite(Es) && Es < E) {
      P.swap(S);
      T.swap(Tc);
      grad.swap(grad_s);
      E = Es;
    } else {
      update_frame_normals(P);
    }
  }
  res.initial_energy = E;
  if (n_free == 0 || o.max_iterations == 0) {
    res.status = n_free == 0 ? DeformStatus::converged : DeformStatus::iteration_cap;
    return;
  }
  // H0 = (1/2) A^-1: A is the Hessian of the quadratic model of one local/global
  // step (gradient 2 (A x - b)), so the first full step is a local/global step.
  const auto apply_h0 = [this](const VecXd& g) {
    MatXd B(n_free, dim);
    for (int k = 0; k < dim; ++k) B.col(k) = g.segment(k * n_free, n_free);
    const MatXd X = precond.solve(B);
    VecXd r(g.size());
    for (int k = 0; k < dim; ++k) r.segment(k * n_free, n_free) = 0.5 * X.col(k);
    return r;
  };
  const auto full_motion = [this](const VecXd& d) {
    MatXd D = MatXd::Zero(nv, 3);
    for (int i = 0; i < n_free; ++i)
      for (int k = 0; k < dim; ++k) D(free_vertices[i], k) = d(k * n_free + i);
    return D;
  };

  LbfgsHistory history(o.lbfgs_memory);
  VecXd g = flatten(grad);
  int quiet_iterations = 0, last_refactor = 0;
  bool last_step_full = true;
  double last_step = 0.0;  // surfaces: the previous accepted step length
  for (int it = 1; it <= o.max_iterations; ++it) {
    if (stop_requested) {
      res.status = DeformStatus::stopped;
      return;
    }
    // Refactor the preconditioner where the barrier's curvature has changed a face's
    // weight by more than 2x since the last factorisation, at most every fourth
    // iteration unless the last line search had to shorten its step (on surfaces, whose
    // line searches are often shortened by the hinges, at most every eighth).
    if (it - last_refactor >= (planar ? 4 : 8) || (planar && !last_step_full)) {
      const VecXd omega = barrier_curvature_weights(P);
      if (((omega.array() / precond_weight.array()).log().abs() > std::log(2.0)).any()) {
        precond_weight = omega;
        refactor_preconditioner(precond_weight);
        res.refactorisations++;
        last_refactor = it;
      }
    }
    VecXd d;
    if (it == 1 && o.perturbation > 0.0) {
      // A seeded perturbation of the first rotations: the first direction is the
      // perturbed local/global step.
      std::mt19937 rng(o.seed);
      std::vector<Mat32> Tp(nf);
      local_step(P, Tp, &rng);
      d = flatten(global_step(Tp)) - flatten(P);
    } else {
      d = history.direction(g, apply_h0);
    }
    if (!(g.dot(d) < 0.0)) {
      history.clear();
      d = -apply_h0(g);
    }
    const MatXd D = full_motion(d);
    const double a_max = planar ? max_step_keeping_orientation_2d(P, D, mesh.F)
                                : max_step_keeping_orientation(P, D, mesh.F, frame_normal);
    MatXd C, Nc;
    const double slope = g.dot(d);
    // On surfaces a trial must also keep every face oriented in the planes carried to
    // the trial itself (a_max only bounds the step in the planes at P), so that no
    // accepted iterate has a flipped face; the step is measured in the planes at P,
    // which then move to the new positions. Trials are valued without a gradient, and
    // the planes of those that fail the decrease test are not computed.
    // Surfaces: the first trial is at most 4x the previous step, which the hinges
    // often cut far below a_max (it saves the halvings down to it); such a capped
    // first trial does not count as a full step.
    const double a_try = !planar && last_step > 0.0 ? std::min(a_max, 4.0 * last_step / 0.9) : a_max;
    const LineSearchResult step = backtracking_before_inversion(a_try, E, slope, [&](double a) {
      C = P + a * D;
      if (planar) return objective(C, Tc, &grad_c);
      const double e = objective(C, Tc, nullptr);
      if (!std::isfinite(e) || e > E + armijo_c1 * a * slope) return e;
      Nc = carried_normals(C);
      return oriented_in(C, Nc) ? e : std::numeric_limits<double>::infinity();
    });
    if (!step.found) {
      if (a_try < a_max) {  // retry without the cap
        last_step = 0.0;
        --it;
        continue;
      }
      if (history.size() > 0) {  // retry once along the preconditioned gradient
        history.clear();
        --it;
        continue;
      }
      res.status = DeformStatus::stalled;
      return;
    }
    double Ec = step.energy;
    check_finite(Ec, C, it);
    const double decrease = E - Ec;
    if (!planar) {
      frame_normal.swap(Nc);
      Ec = objective(C, Tc, &grad_c);
      check_finite(Ec, C, it);
    }
    const VecXd gc = flatten(grad_c);
    history.push(step.step * d, gc - g);
    const bool full_step = step.first_trial && a_try == a_max;
    last_step_full = full_step;
    last_step = step.step;
    res.energy.push_back(Ec);
    res.iterations = it;
    P.swap(C);
    T.swap(Tc);
    g = gc;
    const double E_before = E;
    E = Ec;
    if (o.progress)
      o.progress("deform", static_cast<double>(it) / o.max_iterations, o.progress_user);
    // A quiet full step has converged; a step the line search had to shorten only
    // counts if the next one is quiet too (it may have followed a poor direction).
    // On surfaces a quiet step cut to a millionth of a first trial that promised a
    // real decrease is blocked by the barriers, not converged: stalled.
    const double tol = o.tolerance * std::abs(E_before);
    if (decrease <= tol) {
      if (full_step || ++quiet_iterations >= 2) {
        const double a0 = std::min(1.0, 0.9 * a_max);
        const bool blocked = !planar && !full_step && step.step < 1e-6 * a0 &&
                             -slope * a0 > std::max(tol, 1e-14);
        res.status = blocked ? DeformStatus::stalled : DeformStatus::converged;
        return;
      }
    } else {
      quiet_iterations = 0;
    }
  }
  res.status = DeformStatus::iteration_cap;
}

}  // namespace detail
}  // namespace framefield
