#pragma once
/// \file deformer_state.h
/// Internal: the state FrameDeformer holds between solves and the steps that work on
/// it. Not part of the public interface (namespace detail); docs/deformation.md
/// explains the energy and the solvers. The members are defined, by job, in
/// system_assembly.cpp (validation, per-face operators, the factored global matrix),
/// local_global.cpp (the paper's iteration), fold_free_energy.cpp (objective,
/// barriers, orientation planes) and fold_free_solve.cpp (the L-BFGS loop).

#include <array>
#include <atomic>
#include <random>
#include <vector>

#include "framefield/core/sparse_solver.h"
#include "framefield/deform/detail/rotation_fit.h"
#include "framefield/deform/frame_deformer.h"

namespace framefield {
namespace detail {

using Mat32 = Eigen::Matrix<double, 3, 2>;

struct DeformerState {
  // --- input -----------------------------------------------------------------
  TriMesh mesh;
  FrameField field;
  DeformOptions opt;
  bool planar = false;  ///< is_planar(mesh): positions in (x, y), rotations in SO(2)
  int dim = 3;          ///< coordinates solved for: 2 planar, 3 on surfaces
  int nv = 0, nf = 0;
  double total_area = 0.0;

  // --- per face (system_assembly.cpp) -----------------------------------------
  std::vector<Mat32> grad_op;        ///< G_t: J_t = sum_i p_i G_t.row(i), rows by corner
  std::vector<Mat32> weighted_grad;  ///< data_weight(t) G_t (right-hand side of the global step)
  std::vector<Mat2> W_inverse;       ///< W_t^-1 (targets Q_t W_t^-1)
  VecXd face_weight;  ///< #F: c_t (options.fidelity on weighted faces, or set_face_weights)
  VecXd data_weight;  ///< #F: c_t A_t / A
  std::vector<Mat2> barrier_tensor;        ///< W_t with eigenvalues raised to >= 1 (set_targets)
  std::vector<double> barrier_scale;       ///< ||barrier_tensor^-1||^2 / 2
  std::vector<double> barrier_tensor_max;  ///< largest eigenvalue of barrier_tensor

  // --- regulariser and placement ------------------------------------------------
  MatXd P0;             ///< #V x 3 rest positions
  MatXd Pstart;         ///< #V x 3 start: rest with hard pins at their targets
  SpMat stiffness;      ///< K, the cotan stiffness matrix (#V x #V)
  VecXd reg_inv_mass;   ///< #V: 1 / (n M_v) on interior vertices with an area, 0 elsewhere
  VecXd vertex_area;    ///< #V lumped areas (final placement)
  SpMat data_matrix;    ///< #V x #V: sum_t data_weight(t) G_t G_t^T (without pins or regulariser)
  SpMat reg_laplacian;  ///< #V x #V: K^T diag(reg_inv_mass) K (empty if lambda = 0)
  SpMat global_matrix;  ///< #V x #V: data_matrix + soft pins + lambda reg_laplacian

  // --- pins and unknowns ----------------------------------------------------------
  std::vector<Pin> pins;
  double mu = 0.0;           ///< soft pin weight
  SpMat soft_pin_matrix;     ///< #V x #V, mu on soft-pinned vertices (empty without)
  std::vector<int> free_id;  ///< #V: index among free vertices, -1 if fixed
  std::vector<int> free_vertices;
  int n_free = 0;
  std::vector<int> anchor_of;  ///< #V: the fixed anchor vertex of v's unpinned component, or -1

  // --- the factored global step ---------------------------------------------------
  /// Constant part of the right-hand side (#free x dim): lambda L p0 + mu x_pin - A_fc x_c.
  MatXd rhs_const;
  SpMat global_reduced;             ///< reduced_global_matrix() as last factored
  SpdSolver global_solver;          ///< global_reduced, factored
  int symbolic_factorisations = 0;  ///< full (symbolic + numeric) factorisations so far
  int numeric_factorisations = 0;   ///< numeric-only refactorisations outside the solves

  // --- fold-free solver -------------------------------------------------------------
  SpMat precond_const;   ///< #free x #free: regulariser and soft pins
  VecXd precond_weight;  ///< #F: face weights of the factored preconditioner
  SpMat precond_matrix;  ///< preconditioner_matrix(precond_weight), pattern fixed at factor()
  /// Index into precond_matrix's values of each contribution, in the order
  /// preconditioner_matrix() sums them (9 per face, -1 for a fixed vertex, then one per
  /// entry of precond_const), so that refilling sums exactly as setFromTriplets does.
  std::vector<int> precond_slot;
  SpdSolver precond;   ///< factored preconditioner_matrix(precond_weight)
  MatXd frame_normal;  ///< #F x 3: plane in which each face keeps its orientation
  /// Surfaces: interior edges below 90 degrees at rest, as (face, face) pairs, with the
  /// cosine below which their hinge barrier acts.
  std::vector<std::array<int, 2>> hinges;
  std::vector<FaceNeighbourhood> neighbourhoods;  ///< surfaces: of every face (find_hinges)
  std::vector<double> hinge_threshold;

  std::atomic<bool> stop_requested{false};

  // === system_assembly.cpp ==========================================================
  /// Checks every option (InvalidInput naming it).
  static void validate(const DeformOptions& o);
  /// Checks and stores the field and everything derived from its tensors.
  void set_targets(const FrameField& f);
  /// Checks `pins` (InvalidInput naming pins[i]) and returns the pin of each vertex or -1.
  std::vector<int> check_pins(const std::vector<Pin>& new_pins) const;
  /// Per-face operators and data weights from face_weight; the data matrix.
  void assemble_faces();
  /// The regulariser's stiffness, masses and matrix (independent of weights and pins).
  void assemble_regulariser();
  /// mu and the soft pin matrix for `pins` (depends on the data matrix).
  void assemble_soft_pins();
  /// Free vertices, anchors and Pstart for `pins`.
  void choose_unknowns();
  /// global_matrix from the data matrix, the soft pins and the regulariser.
  void assemble_global_matrix();
  /// The rows and columns of global_matrix of the free vertices.
  SpMat reduced_global_matrix() const;
  /// rhs_const for the current pins and Pstart.
  void assemble_rhs();
  /// Factors the global matrix and, with prevent_flips, the preconditioner (weights
  /// 1); each is only refactored numerically where its pattern is that of its last
  /// factorisation.
  void factor();
  /// The start shape for `new_pins`: the rest shape with hard pins at their targets.
  MatXd start_shape(const std::vector<Pin>& new_pins) const;
  /// The rows and columns of the free vertices of a #V x #V matrix.
  SpMat restrict_to_free(const SpMat& A) const;
  /// The global matrix on the free vertices with face t's data term scaled by omega(t).
  SpMat preconditioner_matrix(const VecXd& omega) const;
  /// precond_matrix's values for the weights omega (same pattern, no allocation), then
  /// the numeric refactorisation of precond.
  void refactor_preconditioner(const VecXd& omega);
  /// prevent_flips on planar meshes: InvalidInput if `start` has an inverted face.
  void check_start_flip_free(const MatXd& start, const char* function) const;

  // === local_global.cpp =============================================================
  /// Free coordinates of P, column-major (x of every free vertex, then y, ...).
  VecXd flatten(const MatXd& P) const;
  /// Pstart with the free coordinates replaced by x.
  MatXd unflatten(const VecXd& x) const;
  /// Local step at P: fills T_t = Q_t W_t^-1 and returns E(P, Q).
  double local_step(const MatXd& P, std::vector<Mat32>& T, std::mt19937* rng) const;
  /// Global step: the minimiser of E(., Q) for the targets T.
  MatXd global_step(const std::vector<Mat32>& T) const;
  /// The paper's local/global iteration with Anderson acceleration (may fold).
  void solve_local_global(MatXd& P, DeformResult& res);

  // === fold_free_energy.cpp =========================================================
  /// Jacobian of face t at positions P (3 x 2, from the rest face basis).
  Mat32 jacobian(const MatXd& P, int t) const {
    const int a = mesh.F(t, 0), b = mesh.F(t, 1), c = mesh.F(t, 2);
    const Mat32& G = grad_op[t];
    Mat32 J;
    for (int k = 0; k < 3; ++k) {
      J(k, 0) = P(a, k) * G(0, 0) + P(b, k) * G(1, 0) + P(c, k) * G(2, 0);
      J(k, 1) = P(a, k) * G(0, 1) + P(b, k) * G(1, 1) + P(c, k) * G(2, 1);
    }
    return J;
  }
  /// Orthonormal 3 x 2 basis of the plane normal to frame_normal.row(t); planar: (x, y).
  Mat32 orientation_frame(int t) const;
  /// Surfaces: the orientation planes at P (carried_rest_normal of every face, #F x 3).
  MatXd carried_normals(const MatXd& P) const;
  /// frame_normal = carried_normals(P) (nothing on planar meshes).
  void update_frame_normals(const MatXd& P);
  /// True if every face of P has a positive signed area in the plane normal to N.row(f)
  /// (its unit normal more than 1e-6 on the positive side).
  bool oriented_in(const MatXd& P, const MatXd& N) const;
  /// Surfaces without pins: P scaled about each component's anchor by the factor s > 0
  /// that minimises the energy of local_step (data and regulariser, rotations of P),
  /// in closed form. A scaling flips no face and bends no edge, and the frames of a
  /// field often ask for another size than the mesh's (a curvature field on a mesh of
  /// size 1.5 asks for 10x), which the fold-free steps would otherwise reach slowly.
  MatXd scaled_to_fit(const MatXd& P) const;
  /// The hinges of the rest mesh (surfaces only).
  void find_hinges();
  /// Face weights for the preconditioner at P (1 + the barrier's relative curvature).
  VecXd barrier_curvature_weights(const MatXd& P) const;
  /// Energy of local_step plus the barriers; +inf if a face is degenerate or inverted.
  /// `grad` receives dE/dP (#V x dim), `data_grad` the part without the barriers.
  double objective(const MatXd& P, std::vector<Mat32>& T, MatXd* grad,
                   MatXd* data_grad = nullptr) const;
  double barrier_term(const MatXd& P, MatXd* grad) const;
  double face_barrier_term(const MatXd& P, MatXd* grad) const;
  double hinge_term(const MatXd& P, MatXd* grad) const;

  // === fold_free_solve.cpp ==========================================================
  /// L-BFGS on the energy plus the barriers, preconditioned by the global matrix, with
  /// steps limited to before the first inversion.
  void solve_fold_free(MatXd& P, DeformResult& res);
};

}  // namespace detail
}  // namespace framefield
