// The paper's local/global iteration (§6, Eq. 5-8) with safeguarded Anderson
// acceleration: the local step fits a rotation per face, the global step solves the
// prefactored linear system (docs/deformation.md, "Local/global").

#include <cmath>
#include <random>

#include "framefield/core/frame.h"
#include "framefield/deform/anderson.h"
#include "framefield/deform/detail/deform_checks.h"
#include "framefield/deform/detail/deformer_state.h"
#include "framefield/deform/detail/rotation_fit.h"

namespace framefield {
namespace detail {

VecXd DeformerState::flatten(const MatXd& P) const {
  VecXd x(n_free * dim);
  for (int i = 0; i < n_free; ++i)
    for (int k = 0; k < dim; ++k) x(k * n_free + i) = P(free_vertices[i], k);
  return x;
}

MatXd DeformerState::unflatten(const VecXd& x) const {
  MatXd P = Pstart;
  for (int i = 0; i < n_free; ++i)
    for (int k = 0; k < dim; ++k) P(free_vertices[i], k) = x(k * n_free + i);
  return P;
}

double DeformerState::local_step(const MatXd& P, std::vector<Mat32>& T, std::mt19937* rng) const {
  std::uniform_real_distribution<double> uni(-opt.perturbation, opt.perturbation);
  double data = 0.0;
  for (int t = 0; t < nf; ++t) {
    const Mat32 J = jacobian(P, t);
    const Mat32 M = J * W_inverse[t];
    Mat32 Q;
    if (planar) {
      Q.topRows<2>() = best_rotation(M.topRows<2>());
      Q.row(2).setZero();
    } else {
      Q = polar_factor(M);
    }
    if (rng && opt.perturbation > 0.0) Q = Q * rotation(uni(*rng));
    T[t] = Q * W_inverse[t];
    data += data_weight(t) * (J - T[t]).squaredNorm();
  }
  double reg = 0.0;
  if (opt.lambda > 0.0) {
    const MatXd Z = stiffness * (P - P0).leftCols(dim);
    reg = opt.lambda * (reg_inv_mass.asDiagonal() * Z.cwiseAbs2()).sum();
  }
  double pin = 0.0;
  if (opt.soft_pins)
    for (const Pin& p : pins)
      pin += mu * (P.row(p.vertex).leftCols(dim) - p.position.head(dim).transpose()).squaredNorm();
  return data + reg + pin;
}

MatXd DeformerState::global_step(const std::vector<Mat32>& T) const {
  MatXd b = rhs_const;
  for (int t = 0; t < nf; ++t) {
    const Mat3 C = weighted_grad[t] * T[t].transpose();  // corner x coordinate
    for (int i = 0; i < 3; ++i) {
      const int r = free_id[mesh.F(t, i)];
      if (r < 0) continue;
      for (int k = 0; k < dim; ++k) b(r, k) += C(i, k);
    }
  }
  const MatXd X = global_solver.solve(b);
  MatXd P = Pstart;
  for (int i = 0; i < n_free; ++i)
    for (int k = 0; k < dim; ++k) P(free_vertices[i], k) = X(i, k);
  return P;
}

void DeformerState::solve_local_global(MatXd& P, DeformResult& res) {
  const DeformOptions& o = opt;
  std::mt19937 rng(o.seed);
  std::vector<Mat32> T(nf), Tc(nf);
  double E = local_step(P, T, &rng);
  check_finite(E, P, 0);
  res.initial_energy = E;
  if (n_free == 0 || o.max_iterations == 0) {
    res.status = n_free == 0 ? DeformStatus::converged : DeformStatus::iteration_cap;
    return;
  }
  AndersonAcceleration aa(o.anderson_depth);
  MatXd Pg = global_step(T);
  check_finite(0.0, Pg, 0);
  if (o.perturbation == 0.0) aa.push(flatten(P), flatten(Pg));
  for (int it = 1; it <= o.max_iterations; ++it) {
    if (stop_requested) {
      res.status = DeformStatus::stopped;
      return;
    }
    MatXd C;
    double Ec = 0.0;
    bool accepted = false;
    if (o.accelerate && aa.ready()) {
      C = unflatten(aa.extrapolate());
      if (C.allFinite()) {
        Ec = local_step(C, Tc, nullptr);
        accepted = std::isfinite(Ec) && Ec < E;
      }
      if (!accepted) {
        aa.clear();
        aa.push(flatten(P), flatten(Pg));
      }
    }
    if (accepted) {
      ++res.accelerated_steps;
    } else {
      C = Pg;
      Ec = local_step(C, Tc, nullptr);
    }
    check_finite(Ec, C, it);
    P.swap(C);
    T.swap(Tc);
    res.energy.push_back(Ec);
    res.iterations = it;
    const bool stop = (E - Ec) <= o.tolerance * std::abs(E);
    E = Ec;
    if (o.progress)
      o.progress("deform", static_cast<double>(it) / o.max_iterations, o.progress_user);
    if (stop) {
      res.status = DeformStatus::converged;
      return;
    }
    if (it == o.max_iterations) break;
    Pg = global_step(T);
    check_finite(0.0, Pg, it);
    aa.push(flatten(P), flatten(Pg));
  }
  res.status = DeformStatus::iteration_cap;
}

}  // namespace detail
}  // namespace framefield
