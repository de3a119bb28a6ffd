// Assembly of the deformer's state: option and pin checks, per-face operators and
// weights, the regulariser, the choice of unknowns and the factored global matrix
// (docs/deformation.md, "Local/global"). Everything here runs in the constructor
// and again, in part, when pins or face weights change.

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include <Eigen/Eigenvalues>

#include "framefield/core/error.h"
#include "framefield/core/laplacian.h"
#include "framefield/core/topology.h"
#include "framefield/deform/detail/deform_checks.h"
#include "framefield/deform/detail/deformer_state.h"

namespace framefield {
namespace detail {
namespace {

/// Gradient operator of face f: J = sum_i p_i G.row(i), rows indexed by corner.
Mat32 gradient_operator(const TriMesh& mesh, int f) {
  const Mat2 Einv = mesh.local_edges(f).inverse();
  Mat32 G;
  G.row(0) = -(Einv.row(0) + Einv.row(1));
  G.row(1) = Einv.row(0);
  G.row(2) = Einv.row(1);
  return G;
}

}  // namespace

void DeformerState::validate(const DeformOptions& o) { o.validate(); }

void DeformerState::set_targets(const FrameField& f) {
  check_field(mesh, f, "FrameDeformer");
  field = f;
  W_inverse.resize(nf);
  barrier_tensor.resize(nf);
  barrier_scale.resize(nf);
  barrier_tensor_max.resize(nf);
  for (int t = 0; t < nf; ++t) {
    const Mat2 W = field.tensor(t);
    W_inverse[t] = W.inverse();
    // The barrier measures a face against the smaller of its rest size and its
    // requested size in each direction: W with its eigenvalues raised to >= 1
    // (a frame that asks a face to grow does not move the barrier closer).
    // On surfaces W itself: a face is measured against the size its frame asks for,
    // so that the barrier acts long before a face that must grow (a curvature field
    // asks for 10x) comes near collapse in its orientation plane.
    const double floor = planar ? 1.0 : 0.0;
    const Eigen::SelfAdjointEigenSolver<Mat2> eig(W);
    barrier_tensor[t] = eig.eigenvectors() * eig.eigenvalues().cwiseMax(floor).asDiagonal() *
                        eig.eigenvectors().transpose();
    // ||Wt^-1||^2 / 2 is the scale of J per unit of M = J Wt (1 / k^2 for k I), so
    // the barrier weighs like the data term.
    barrier_scale[t] = 0.5 * barrier_tensor[t].inverse().squaredNorm();
    barrier_tensor_max[t] = eig.eigenvalues().cwiseMax(floor).maxCoeff();
  }
}

std::vector<int> DeformerState::check_pins(const std::vector<Pin>& new_pins) const {
  std::vector<int> pin_of(nv, -1);
  for (size_t i = 0; i < new_pins.size(); ++i) {
    const Pin& p = new_pins[i];
    if (p.vertex < 0 || p.vertex >= nv)
      throw InvalidInput("FrameDeformer: pins[" + str(i) + "].vertex = " + str(p.vertex) +
                         " is out of range [0, " + str(nv) + ")");
    if (!p.position.allFinite())
      throw InvalidInput("FrameDeformer: pins[" + str(i) + "].position is not finite");
    if (pin_of[p.vertex] >= 0)
      throw InvalidInput("FrameDeformer: pins[" + str(i) + "] repeats vertex " + str(p.vertex) +
                         " of pins[" + str(pin_of[p.vertex]) + "]");
    if (planar && p.position.z() != 0.0)
      throw InvalidInput("FrameDeformer: pins[" + str(i) +
                         "].position has z != 0 on a planar mesh");
    pin_of[p.vertex] = static_cast<int>(i);
  }
  return pin_of;
}

void DeformerState::assemble_faces() {
  data_weight.resize(nf);
  grad_op.resize(nf);
  weighted_grad.resize(nf);
  for (int t = 0; t < nf; ++t) {
    grad_op[t] = gradient_operator(mesh, t);
    data_weight(t) = face_weight(t) * mesh.area(t) / total_area;
    weighted_grad[t] = data_weight(t) * grad_op[t];
  }
  // Data-term matrix D (the same for every coordinate column).
  std::vector<Triplet> trip;
  trip.reserve(9 * nf);
  for (int t = 0; t < nf; ++t) {
    const Mat3 C = weighted_grad[t] * grad_op[t].transpose();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) trip.emplace_back(mesh.F(t, i), mesh.F(t, j), C(i, j));
  }
  data_matrix = SpMat(nv, nv);
  data_matrix.setFromTriplets(trip.begin(), trip.end());
}

void DeformerState::assemble_regulariser() {
  stiffness = cotan_laplacian(mesh);
  vertex_area = vertex_areas(mesh);
  // R(d) = (1 / n) sum_k d_k^T K_I^T M_I^-1 K_I d_k, n = number of vertices in faces:
  // the mean over vertices of M_v |Laplacian of d|_v^2 (dimensionless).
  int n_used = 0;
  for (int v = 0; v < nv; ++v)
    if (vertex_area(v) > 0.0) ++n_used;
  reg_inv_mass = VecXd::Zero(nv);
  for (int v = 0; v < nv; ++v)
    if (!mesh.boundary_vertex(v) && vertex_area(v) > 0.0)
      reg_inv_mass(v) = 1.0 / (n_used * vertex_area(v));
  reg_laplacian = SpMat();
  if (opt.lambda > 0.0) {
    const SpMat DK = reg_inv_mass.asDiagonal() * stiffness;
    reg_laplacian = SpMat(stiffness.transpose()) * DK;
  }
}

void DeformerState::assemble_soft_pins() {
  mu = 0.0;
  soft_pin_matrix = SpMat();
  if (pins.empty() || !opt.soft_pins) return;
  // mu is relative to the mean diagonal entry of D + lambda L.
  VecXd reg_diag = VecXd::Zero(nv);  // diagonal of L = K_I^T M_I^-1 K_I
  if (opt.lambda > 0.0) {
    // K in row-major order: row v of K_I is one inner vector.
    const Eigen::SparseMatrix<double, Eigen::RowMajor> K_rows(stiffness);
    for (int u = 0; u < nv; ++u)
      if (reg_inv_mass(u) > 0.0)
        for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(K_rows, u); it; ++it)
          reg_diag(it.col()) += reg_inv_mass(u) * it.value() * it.value();
  }
  double diag = 0.0;
  int used = 0;
  for (int v = 0; v < nv; ++v)
    if (vertex_area(v) > 0.0) {
      diag += data_matrix.coeff(v, v) + opt.lambda * reg_diag(v);
      ++used;
    }
  mu = opt.pin_weight * diag / std::max(1, used);
  std::vector<Triplet> pt;
  for (const Pin& p : pins) pt.emplace_back(p.vertex, p.vertex, mu);
  soft_pin_matrix = SpMat(nv, nv);
  soft_pin_matrix.setFromTriplets(pt.begin(), pt.end());
}

MatXd DeformerState::start_shape(const std::vector<Pin>& new_pins) const {
  MatXd P = P0;
  if (!opt.soft_pins)
    for (const Pin& p : new_pins) P.row(p.vertex) = p.position.transpose();
  return P;
}

void DeformerState::choose_unknowns() {
  std::vector<char> fixed(nv, 0);
  const bool hard = !(opt.soft_pins && !pins.empty());
  if (hard)
    for (const Pin& p : pins) fixed[p.vertex] = 1;
  // Start shape; vertices of no face and one vertex per unpinned component are fixed.
  Pstart = start_shape(pins);
  const std::vector<int> comp = vertex_components(mesh);  // -1: a vertex of no face
  std::vector<char> anchored(nv, 0);
  for (const Pin& p : pins)
    if (comp[p.vertex] >= 0) anchored[comp[p.vertex]] = 1;
  std::vector<int> anchor_vertex(nv, -1);  // per component
  for (int v = 0; v < nv; ++v) {
    if (comp[v] < 0) {
      fixed[v] = 1;
      continue;
    }
    const int r = comp[v];
    if (!anchored[r]) {
      anchored[r] = 1;
      fixed[v] = 1;
      anchor_vertex[r] = v;
    }
  }
  anchor_of.assign(nv, -1);
  for (int v = 0; v < nv; ++v)
    if (comp[v] >= 0) anchor_of[v] = anchor_vertex[comp[v]];
  free_id.assign(nv, -1);
  free_vertices.clear();
  for (int v = 0; v < nv; ++v)
    if (!fixed[v]) {
      free_id[v] = static_cast<int>(free_vertices.size());
      free_vertices.push_back(v);
    }
  n_free = static_cast<int>(free_vertices.size());
}

void DeformerState::assemble_global_matrix() {
  global_matrix = data_matrix;
  if (soft_pin_matrix.rows() == nv) global_matrix += soft_pin_matrix;
  if (opt.lambda > 0.0) global_matrix += opt.lambda * reg_laplacian;
}

SpMat DeformerState::reduced_global_matrix() const {
  return restrict_to_free(global_matrix);
}

void DeformerState::assemble_rhs() {
  MatXd rhs_full = MatXd::Zero(nv, dim);  // mu x_pin + lambda L p0
  if (soft_pin_matrix.rows() == nv)
    for (const Pin& p : pins) rhs_full.row(p.vertex) += mu * p.position.head(dim).transpose();
  if (opt.lambda > 0.0) rhs_full += opt.lambda * (reg_laplacian * P0.leftCols(dim));
  rhs_const = MatXd::Zero(n_free, dim);
  for (int i = 0; i < n_free; ++i) rhs_const.row(i) = rhs_full.row(free_vertices[i]);
  // Fixed vertices move to the right-hand side: - A_fc x_c.
  for (int j = 0; j < global_matrix.outerSize(); ++j)
    for (SpMat::InnerIterator it(global_matrix, j); it; ++it) {
      const int fr = free_id[it.row()], c = static_cast<int>(it.col());
      if (fr >= 0 && free_id[c] < 0) rhs_const.row(fr) -= it.value() * Pstart.row(c).leftCols(dim);
    }
}

namespace {

bool same_pattern(const SpMat& a, const SpMat& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols() || a.nonZeros() != b.nonZeros() ||
      !a.isCompressed() || !b.isCompressed())
    return false;
  return std::equal(a.outerIndexPtr(), a.outerIndexPtr() + a.outerSize() + 1, b.outerIndexPtr()) &&
         std::equal(a.innerIndexPtr(), a.innerIndexPtr() + a.nonZeros(), b.innerIndexPtr());
}

}  // namespace

void DeformerState::factor() {
  if (n_free > 0) {
    SpMat A = reduced_global_matrix();
    if (symbolic_factorisations > 0 && same_pattern(A, global_reduced)) {
      global_solver.refactor(A);
      ++numeric_factorisations;
    } else {
      global_solver.factor(A, "FrameDeformer: global step matrix");
      ++symbolic_factorisations;
    }
    global_reduced = std::move(A);
  }
  if (!opt.prevent_flips) return;
  // The fold-free solver's preconditioner: the global matrix with per-face
  // weights (all 1 to start), refactored with the same pattern as they change.
  SpMat C = soft_pin_matrix.rows() == nv ? soft_pin_matrix : SpMat(nv, nv);
  if (opt.lambda > 0.0) C += opt.lambda * reg_laplacian;
  precond_const = restrict_to_free(C);
  precond_weight = VecXd::Ones(nf);
  if (n_free == 0) return;
  SpMat A = preconditioner_matrix(precond_weight);
  const bool numeric_only = precond_matrix.nonZeros() > 0 && same_pattern(A, precond_matrix);
  precond_matrix = std::move(A);
  if (numeric_only) {
    precond.refactor(precond_matrix);
    ++numeric_factorisations;
  } else {
    precond.factor(precond_matrix, "FrameDeformer: fold-free preconditioner");
    ++symbolic_factorisations;
  }
  // Where each contribution lands in the compressed matrix.
  const auto slot = [this](int r, int c) {
    const int* begin = precond_matrix.innerIndexPtr() + precond_matrix.outerIndexPtr()[c];
    const int* end = precond_matrix.innerIndexPtr() + precond_matrix.outerIndexPtr()[c + 1];
    return static_cast<int>(std::lower_bound(begin, end, r) - precond_matrix.innerIndexPtr());
  };
  precond_slot.assign(9 * static_cast<size_t>(nf), -1);
  for (int t = 0; t < nf; ++t)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        const int r = free_id[mesh.F(t, i)], c = free_id[mesh.F(t, j)];
        if (r >= 0 && c >= 0) precond_slot[9 * t + 3 * i + j] = slot(r, c);
      }
  for (int j = 0; j < precond_const.outerSize(); ++j)
    for (SpMat::InnerIterator it(precond_const, j); it; ++it)
      precond_slot.push_back(slot(static_cast<int>(it.row()), static_cast<int>(it.col())));
}

void DeformerState::refactor_preconditioner(const VecXd& omega) {
  // The same sums in the same order as preconditioner_matrix(omega).
  double* value = precond_matrix.valuePtr();
  std::fill(value, value + precond_matrix.nonZeros(), 0.0);
  for (int t = 0; t < nf; ++t) {
    const Mat3 C = omega(t) * (weighted_grad[t] * grad_op[t].transpose());
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        const int k = precond_slot[9 * t + 3 * i + j];
        if (k >= 0) value[k] += C(i, j);
      }
  }
  size_t next = 9 * static_cast<size_t>(nf);
  for (int j = 0; j < precond_const.outerSize(); ++j)
    for (SpMat::InnerIterator it(precond_const, j); it; ++it)
      value[precond_slot[next++]] += it.value();
  precond.refactor(precond_matrix);
}

SpMat DeformerState::restrict_to_free(const SpMat& A) const {
  std::vector<Triplet> ff;
  ff.reserve(A.nonZeros());
  for (int j = 0; j < A.outerSize(); ++j)
    for (SpMat::InnerIterator it(A, j); it; ++it) {
      const int fr = free_id[it.row()], fc = free_id[it.col()];
      if (fr >= 0 && fc >= 0) ff.emplace_back(fr, fc, it.value());
    }
  SpMat out(n_free, n_free);
  out.setFromTriplets(ff.begin(), ff.end());
  return out;
}

SpMat DeformerState::preconditioner_matrix(const VecXd& omega) const {
  // Every entry of the pattern is kept (explicit zeros included) so that the
  // symbolic factorisation can be reused.
  std::vector<Triplet> trip;
  trip.reserve(9 * nf + precond_const.nonZeros());
  for (int t = 0; t < nf; ++t) {
    const Mat3 C = omega(t) * (weighted_grad[t] * grad_op[t].transpose());
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        const int r = free_id[mesh.F(t, i)], c = free_id[mesh.F(t, j)];
        if (r >= 0 && c >= 0) trip.emplace_back(r, c, C(i, j));
      }
  }
  for (int j = 0; j < precond_const.outerSize(); ++j)
    for (SpMat::InnerIterator it(precond_const, j); it; ++it)
      trip.emplace_back(it.row(), it.col(), it.value());
  SpMat A(n_free, n_free);
  A.setFromTriplets(trip.begin(), trip.end());
  return A;
}

void DeformerState::check_start_flip_free(const MatXd& start, const char* function) const {
  if (!opt.prevent_flips || !planar) return;
  int f = -1;
  if (has_flip_2d(start, mesh.F, &f))
    throw InvalidInput(std::string(function) +
                       ": with options.prevent_flips the start shape (rest "
                       "shape with hard pins at their targets) must be flip-free; face " +
                       str(f) + " is inverted");
}

}  // namespace detail
}  // namespace framefield
