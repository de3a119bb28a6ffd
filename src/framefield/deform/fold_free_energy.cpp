// The fold-free solver's objective: the deformation energy plus the per-face
// injectivity barrier (barrier.h) in each face's orientation plane and, on surfaces,
// the hinge barrier on edges below 90 degrees (docs/deformation.md, "Fold-free").

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "framefield/deform/barrier.h"
#include "framefield/deform/detail/deformer_state.h"
#include "framefield/deform/detail/rotation_fit.h"

namespace framefield {
namespace detail {

Mat32 DeformerState::orientation_frame(int t) const {
  // t1 x t2 = the normal.
  Mat32 Fr = Mat32::Zero();
  if (planar) {
    Fr(0, 0) = Fr(1, 1) = 1.0;
    return Fr;
  }
  const Vec3 n = frame_normal.row(t).transpose();
  Vec3 t1 = mesh.B1.row(t).transpose();
  t1 -= t1.dot(n) * n;
  if (!(t1.norm() > 1e-8)) t1 = n.unitOrthogonal();
  t1.normalize();
  Fr.col(0) = t1;
  Fr.col(1) = n.cross(t1);
  return Fr;
}

MatXd DeformerState::carried_normals(const MatXd& P) const {
  // Each face's rest normal carried by the best rotation of its edge neighbourhood
  // at P: the very test of count_flipped_triangles, so a face kept oriented in this
  // plane is not flipped by that count.
  MatXd N(nf, 3);
  for (int t = 0; t < nf; ++t) N.row(t) = carried_normal(neighbourhoods[t], P).transpose();
  return N;
}

void DeformerState::update_frame_normals(const MatXd& P) {
  if (!planar) frame_normal = carried_normals(P);
}

bool DeformerState::oriented_in(const MatXd& P, const MatXd& N) const {
  for (int t = 0; t < nf; ++t) {
    const Vec3 p0 = P.row(mesh.F(t, 0)).transpose();
    const Vec3 e1 = P.row(mesh.F(t, 1)).transpose() - p0;
    const Vec3 e2 = P.row(mesh.F(t, 2)).transpose() - p0;
    const Vec3 n = e1.cross(e2);
    // A margin, so that a rigid motion of the result (rounding) cannot tip a face.
    if (!(n.dot(N.row(t).transpose()) > 1e-6 * n.norm())) return false;
  }
  return true;
}

MatXd DeformerState::scaled_to_fit(const MatXd& P) const {
  // E(s) = sum_t w_t ||s J_t - T_t||^2 + lambda sum_v m_v |s (K P)_v - (K P0)_v|^2, with
  // T_t = Q_t W_t^-1 from P (Q_t does not change with s > 0) and K's rows summing to 0
  // (the regulariser does not see the anchor's translation): s = B / A.
  std::vector<Mat32> T(nf);
  local_step(P, T, nullptr);
  double A = 0.0, B = 0.0;
  for (int t = 0; t < nf; ++t) {
    const Mat32 J = jacobian(P, t);
    A += data_weight(t) * J.squaredNorm();
    B += data_weight(t) * (J.array() * T[t].array()).sum();
  }
  if (opt.lambda > 0.0) {
    const MatXd KP = stiffness * P, KP0 = stiffness * P0;
    A += opt.lambda * (reg_inv_mass.asDiagonal() * KP.cwiseAbs2()).sum();
    B += opt.lambda * (reg_inv_mass.asDiagonal() * KP.cwiseProduct(KP0)).sum();
  }
  const double s = B / A;
  if (!std::isfinite(s) || !(s > 0.0)) return P;
  MatXd S = P;
  for (int v = 0; v < nv; ++v) {
    const int a = anchor_of[v];
    if (a >= 0) S.row(v) = P.row(a) + s * (P.row(v) - P.row(a));
  }
  return S;
}

void DeformerState::find_hinges() {
  hinges.clear();
  hinge_threshold.clear();
  neighbourhoods.clear();
  if (planar) return;
  neighbourhoods.reserve(nf);
  for (int f = 0; f < nf; ++f) neighbourhoods.push_back(face_neighbourhood(mesh, f));
  for (int f = 0; f < nf; ++f)
    for (int i = 0; i < 3; ++i) {
      const int g = mesh.TT(f, i);
      if (g <= f) continue;
      const double c = mesh.N.row(f).dot(mesh.N.row(g));
      if (!(c > 1e-3)) continue;
      hinges.push_back({f, g});
      hinge_threshold.push_back(std::min(0.25, 0.5 * c));
    }
}

VecXd DeformerState::barrier_curvature_weights(const MatXd& P) const {
  // 1 + the barrier's curvature along the face's most compressed direction relative
  // to the data term's (2 w_t per unit of J).
  VecXd omega = VecXd::Ones(nf);
  const double t0 = opt.barrier_threshold;
  for (int t = 0; t < nf; ++t) {
    const Mat2 M = orientation_frame(t).transpose() * jacobian(P, t) * barrier_tensor[t];
    const double s = signed_singular_values(M)(1);
    if (!(s < t0) || !(s > 0.0)) continue;
    const double phi2 = 2.0 * t0 / (s * s * s) * (3.0 * t0 / s - 2.0);
    const double wmax = barrier_tensor_max[t];
    omega(t) += 0.5 * opt.barrier_weight * barrier_scale[t] * wmax * wmax * phi2;
    // Surfaces: a face close to collapse in its plane would otherwise outweigh the
    // others by so much that the preconditioner cannot be factored.
    if (!planar) omega(t) = std::min(omega(t), 1e6);
  }
  return omega;
}

double DeformerState::objective(const MatXd& P, std::vector<Mat32>& T, MatXd* grad,
                                MatXd* data_grad) const {
  const double E = local_step(P, T, nullptr);
  if (!std::isfinite(E)) return E;
  if (grad) {
    grad->setZero(nv, dim);
    for (int t = 0; t < nf; ++t) {
      // d/dJ of w ||J - T||^2 at the optimal rotation (T = Q W^-1).
      const Mat3 C = (2.0 * data_weight(t) * (jacobian(P, t) - T[t])) * grad_op[t].transpose();
      for (int i = 0; i < 3; ++i)
        for (int k = 0; k < dim; ++k) (*grad)(mesh.F(t, i), k) += C(k, i);
    }
    if (opt.lambda > 0.0) {
      const MatXd Z = reg_inv_mass.asDiagonal() * (stiffness * (P - P0).leftCols(dim));
      *grad += 2.0 * opt.lambda * (stiffness.transpose() * Z);
    }
    if (opt.soft_pins)
      for (const Pin& p : pins)
        grad->row(p.vertex) +=
            2.0 * mu * (P.row(p.vertex).leftCols(dim) - p.position.head(dim).transpose());
    if (data_grad) *data_grad = *grad;
  }
  return E + barrier_term(P, grad);
}

double DeformerState::barrier_term(const MatXd& P, MatXd* grad) const {
  return face_barrier_term(P, grad) + hinge_term(P, grad);
}

double DeformerState::face_barrier_term(const MatXd& P, MatXd* grad) const {
  const double t0 = opt.barrier_threshold, beta = opt.barrier_weight;
  double barrier = 0.0;
  for (int t = 0; t < nf; ++t) {
    const Mat32 J = jacobian(P, t);
    const Mat32 Fr = orientation_frame(t);
    const Mat2 M = Fr.transpose() * J * barrier_tensor[t];
    Mat2 dM;
    const double b = injectivity_barrier(M, t0, grad ? &dM : nullptr);
    if (!std::isfinite(b)) return std::numeric_limits<double>::infinity();
    if (b == 0.0) continue;
    const double c = beta * data_weight(t) * barrier_scale[t];
    barrier += c * b;
    if (!grad) continue;
    const Mat3 C =
        (c * Fr * dM * barrier_tensor[t]) * grad_op[t].transpose();  // coordinate x corner
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < dim; ++k) (*grad)(mesh.F(t, i), k) += C(k, i);
  }
  return barrier;
}

double DeformerState::hinge_term(const MatXd& P, MatXd* grad) const {
  // For every hinge, phi(cos of the angle between the two deformed normals) with
  // barrier.h's phi and the hinge's threshold, weighted like the data terms of its
  // faces; +inf once an edge bends to 90 degrees or more. This keeps creases from
  // folding over, which the per-face orientation alone cannot (a band of faces can
  // turn over together).
  if (hinges.empty()) return 0.0;
  std::vector<Vec3> n(nf);
  for (int t = 0; t < nf; ++t) {
    const Vec3 p0 = P.row(mesh.F(t, 0)).transpose();
    const Vec3 e1 = P.row(mesh.F(t, 1)).transpose() - p0;
    const Vec3 e2 = P.row(mesh.F(t, 2)).transpose() - p0;
    n[t] = e1.cross(e2);
  }
  double total = 0.0;
  for (size_t h = 0; h < hinges.size(); ++h) {
    const int f = hinges[h][0], g = hinges[h][1];
    const double lf = n[f].norm(), lg = n[g].norm();
    if (!(lf > 0.0) || !(lg > 0.0)) return std::numeric_limits<double>::infinity();
    const Vec3 uf = n[f] / lf, ug = n[g] / lg;
    const double c = uf.dot(ug), t0 = hinge_threshold[h];
    if (!(c > 0.0)) return std::numeric_limits<double>::infinity();
    if (c >= t0) continue;
    const double u = t0 / c - 1.0;
    const double weight = opt.barrier_weight * 0.5 * (data_weight(f) + data_weight(g));
    total += weight * u * u;
    if (!grad) continue;
    const double dc = weight * (-2.0 * u * t0 / (c * c));  // dE/dc
    // dc/dn_f = (u_g - c u_f) / |n_f|, and n = e1 x e2 of each face.
    const std::array<std::pair<int, Vec3>, 2> sides = {
        std::make_pair(f, Vec3(dc * (ug - c * uf) / lf)),
        std::make_pair(g, Vec3(dc * (uf - c * ug) / lg))};
    for (const auto& [t, a] : sides) {
      const Vec3 p0 = P.row(mesh.F(t, 0)).transpose();
      const Vec3 e1 = P.row(mesh.F(t, 1)).transpose() - p0;
      const Vec3 e2 = P.row(mesh.F(t, 2)).transpose() - p0;
      const Vec3 g1 = e2.cross(a), g2 = a.cross(e1);
      grad->row(mesh.F(t, 1)) += g1.transpose();
      grad->row(mesh.F(t, 2)) += g2.transpose();
      grad->row(mesh.F(t, 0)) -= (g1 + g2).transpose();
    }
  }
  return total;
}

}  // namespace detail
}  // namespace framefield
