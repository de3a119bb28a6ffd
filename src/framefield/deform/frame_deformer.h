#pragma once
/// \file frame_deformer.h
/// Frame-driven deformation (paper §6, Eq. 5-8): moves the vertices so that every
/// triangle's Jacobian J_t is as close as possible to Q_t W_t^-1 (Q_t a free
/// rotation, W_t the tensor part of the frame), by local/global iterations with
/// the global matrix factored once.
///
/// Energy (dimensionless, so the result does not depend on the mesh's units):
///
///   E(p) = (1/A) sum_t c_t A_t ||J_t(p) - Q_t W_t^-1||_F^2 + lambda R(p - p0) + E_pin(p)
///
/// * J_t: Jacobian of the affine map of face t from its rest face basis
///   (TriMesh::local_edges) to the deformed positions; 2 x 2 on planar meshes
///   (see is_planar), 3 x 2 on surfaces. A the total rest area, A_t the face area.
/// * Q_t: the best rotation, in SO(2) on planar meshes (closed form; a reflected
///   J_t W_t^-1 gets the nearest proper rotation), a 3 x 2 matrix with orthonormal
///   columns on surfaces (polar factor of J_t W_t^-1, SVD when it is nearly rank
///   deficient).
/// * c_t = options.fidelity on `weighted_faces`, 1 elsewhere.
/// * R(d) = (1/n) sum_k d_k^T K_I^T M_I^-1 K_I d_k over the coordinate columns d_k
///   (paper Eq. 8's ||L (p' - p)||^2): K_I the rows of the cotan stiffness matrix K
///   (core/laplacian.h) of the interior vertices only, M_I their lumped areas, n the
///   number of vertices. (K d)_v^2 / M_v ~ M_v |Laplacian d|^2 is dimensionless, so R
///   is the vertex mean of a local quantity like the data term's face mean: the
///   energy is invariant under scaling the mesh, and lambda means the same on a
///   coarse and a fine mesh of the same size (it penalises roughness at the scale of
///   the triangles, so a smooth global change such as shrinking a curved surface is
///   only mildly resisted). R vanishes on constant displacements and, on a planar
///   mesh, on every affine one (interior rows of K kill linear functions; boundary
///   rows would not and are left out), so W = 2 I yields exactly a half-size planar
///   copy for any lambda. (The unscaled d^T K_I^T M_I^-1 K_I d would weigh the
///   regulariser n times more, which on a 20k-vertex surface blocks the deformation.)
/// * E_pin = mu sum_{soft pins} ||p_v - x_v||^2 with mu = pin_weight times the mean
///   diagonal entry of the data term's matrix (the stiffness with which a vertex
///   is held by its faces).
///
/// Hard pins are eliminated from the system. A connected component without any
/// pin has one vertex fixed (the energy does not see translations) and is moved
/// at the end by the final placement (DeformOptions::rigid_placement).

#include <vector>

#include "framefield/core/frame_field.h"
#include "framefield/core/tri_mesh.h"

namespace framefield {

/// A vertex held at a position (hard) or pulled towards it (soft).
struct Pin {
  int vertex = -1;
  Vec3 position = Vec3::Zero();
};

/// How the global step's linear system is solved. Every choice computes the same
/// minimiser (to rounding, about 1e-12 relative); they differ only in speed. Measured on
/// bumpy_cube (20k vertices, lambda 0.1, 2 cores, bench/deform): all three factors have
/// about 2.6e6 nonzeros, the factorisations take about the same time, and the `direct`
/// triangular solves are about twice as fast, so `direct` is the default.
enum class GlobalSolver {
  /// The reduced matrix D + (lambda / n) K_I^T M_I^-1 K_I factored by core's SpdSolver
  /// (CHOLMOD where available): the reference path. The default.
  direct,
  /// The quasi-definite augmented system [[D, K_I^T S], [S K_I, -d I]] [x; z] = [r; s],
  /// S = diag(sqrt(d lambda / (n M_I))), d the mean diagonal entry of D (D the data and
  /// soft-pin matrix on the free vertices, y = S z = (lambda / (n M_I)) K_I (p - p0)),
  /// factored once by Eigen's simplicial LDL^T with AMD ordering. A quasi-definite
  /// matrix has an LDL^T factorisation for every symmetric ordering and its graph is
  /// that of the cotan operator on #free + #interior nodes; on closed surfaces its
  /// separators are nevertheless as wide as the bi-Laplacian's (a vertex line carries
  /// both x and y), so the fill is about the same as `direct`'s.
  augmented,
  /// The reduced matrix of `direct` factored by Eigen's SimplicialLLT (no BLAS).
  direct_simplicial,
};

/// Options of the deformation. Every value is checked by the FrameDeformer constructor.
struct DeformOptions {
  double lambda = 0.1;       ///< weight of the regulariser R (Eq. 8), >= 0
  int max_iterations = 500;  ///< iteration cap, in [0, 1e6] (0 returns the start shape)
  double tolerance = 1e-6;   ///< stop when the relative energy decrease is below this, >= 0
  double fidelity =
      1.0;  ///< extra weight of the faces flagged in `weighted_faces` (1 = paper), > 0
  /// Magnitude (radians, >= 0) of the seeded perturbation of the initial rotations:
  /// the first local step's Q_t is multiplied by R(phi_t), phi_t uniform in
  /// [-perturbation, perturbation] drawn from std::mt19937(seed).
  double perturbation = 0.0;
  unsigned seed = 1;  ///< seed of the perturbation
  /// Fold-free deformation: minimise the energy plus an injectivity barrier
  /// (barrier.h: zero while every face keeps at least `barrier_threshold` of its
  /// requested size in each direction, unbounded as a face collapses) by L-BFGS
  /// preconditioned with the global matrix, every step limited to before the first
  /// inversion (Smith & Schaefer 2015) and then backtracked until the energy drops.
  /// Planar meshes keep every triangle's orientation; on surfaces each face keeps its
  /// orientation against the mean normal of its edge neighbours. The start shape
  /// (rest shape with hard pins at their targets) must be flip-free (planar meshes:
  /// InvalidInput otherwise). Off: the paper's local/global iteration, which may fold.
  bool prevent_flips = false;
  double barrier_threshold = 0.25;  ///< size fraction below which the barrier acts, (0, 1]
  double barrier_weight = 1.0;      ///< weight of the barrier relative to the data term, > 0
  int lbfgs_memory = 8;             ///< (s, y) pairs of the fold-free solver, >= 1
  /// Anderson acceleration of the fixed point p -> global(local(p)), safeguarded:
  /// an accelerated iterate is used only if it lowers the energy (and, with
  /// prevent_flips, flips nothing); otherwise the plain step is taken.
  bool accelerate = true;
  int anderson_depth = 5;   ///< number of previous iterates used by the acceleration, >= 1
  bool soft_pins = false;   ///< pins as a penalty instead of hard constraints
  double pin_weight = 1e3;  ///< weight of soft pins (relative to the mean face term), > 0
  /// Final placement: with pins the pins are kept; without, the result is moved by
  /// the best rigid motion (area-weighted Procrustes, no scaling) onto the rest
  /// shape, so it neither drifts nor spins.
  bool rigid_placement = true;
  /// Factorisation used by the global step (see GlobalSolver).
  GlobalSolver global_solver = GlobalSolver::direct;
  /// Optional progress report ("deform", fraction of max_iterations) after every iteration.
  ProgressCallback progress = nullptr;
  void* progress_user = nullptr;  ///< passed to `progress`

  /// Checks every value against the range documented above (the library calls it at
  /// entry, the command lines after parsing their flags).
  /// \throw InvalidOption naming the first field out of range.
  void validate() const;
};

/// Why a deformation stopped.
enum class DeformStatus {
  converged,      ///< the relative energy decrease fell below the tolerance
  iteration_cap,  ///< options.max_iterations were done first
  stalled,        ///< no step lowers the energy any more (the line search found none)
  stopped,        ///< FrameDeformer::request_stop() was called during the solve
};

/// "converged", "iteration_cap", "stalled" or "stopped" (the names used in --stats).
const char* to_string(DeformStatus status);

/// Progress and outcome of a deformation.
struct DeformResult {
  MatXd V;  ///< #V x 3 deformed positions (z = 0 for planar input)
  int iterations = 0;
  DeformStatus status = DeformStatus::iteration_cap;  ///< why the iteration stopped
  bool converged = false;       ///< status == DeformStatus::converged
  std::vector<double> energy;   ///< E(p) after every iteration (`iterations` entries)
  double initial_energy = 0.0;  ///< E at the start shape with the initial (perturbed) rotations
  int accelerated_steps = 0;    ///< iterations that used the Anderson iterate
  int refactorisations = 0;     ///< fold-free solver: numeric refactorisations of its preconditioner
  double E_d = 0.0;             ///< paper §8 error of the deformed frame field
  int flipped_triangles = 0;    ///< see count_flipped_triangles
  int folded_edges = 0;         ///< see count_folded_edges
};

/// Holds the factorised global matrix; solve() may be called repeatedly (the
/// viewer re-solves when only the targets change).
class FrameDeformer {
 public:
  /// \param field the frame field on `mesh` (its tensor part drives the targets).
  /// \param weighted_faces faces whose term is multiplied by options.fidelity.
  /// \param pins vertices to keep (hard) or pull (soft); positions in mesh units.
  /// \throw InvalidInput on sizes, bad ids, non-SPD tensors, bad options; SolverError.
  FrameDeformer(const TriMesh& mesh, const FrameField& field,
                const std::vector<int>& weighted_faces, const std::vector<Pin>& pins,
                const DeformOptions& options);
  ~FrameDeformer();
  FrameDeformer(FrameDeformer&&) noexcept;
  FrameDeformer& operator=(FrameDeformer&&) noexcept;

  /// Runs the iteration from the rest shape.
  /// \throw SolverError if the iteration produces non-finite positions.
  DeformResult solve();

  /// Runs the iteration from `start` (#V x 3, or #V x 2 on planar meshes), e.g. the
  /// previous result when only the targets changed: hard pins are put at their
  /// targets and each connected component without a pin is translated so that its
  /// anchor vertex is at its rest position (the energy does not see translations).
  /// \throw InvalidInput on a wrong size, non-finite values, or (prevent_flips on a
  ///   planar mesh) an inverted triangle in the start; SolverError as solve().
  DeformResult solve(const MatXd& start);

  /// Asks a solve() running on another thread to return after its current iteration
  /// (status DeformStatus::stopped, the positions reached so far). Thread-safe; a
  /// request made while no solve() runs is dropped when the next one starts.
  void request_stop();

  /// Replaces the frame field (the targets only enter the right-hand side, so
  /// nothing is refactored). \throw InvalidInput as the constructor.
  void set_field(const FrameField& field);

 private:
  struct Impl;
  Impl* impl_;
};

/// One-shot convenience wrapper around FrameDeformer.
DeformResult deform_to_frame_field(const TriMesh& mesh, const FrameField& field,
                                   const std::vector<int>& weighted_faces,
                                   const std::vector<Pin>& pins, const DeformOptions& options = {});

/// Jacobian of the map rest -> deformed on face f, from the rest face basis
/// (TriMesh::B1, B2) to world coordinates: D_f E_f^-1 with D_f the deformed edge
/// vectors p1 - p0, p2 - p0 and E_f = rest.local_edges(f). For planar use (see
/// is_planar) the top 2 x 2 block is the 2D Jacobian and the last row is zero.
/// \param V_deformed #V x 3 (or #V x 2, z = 0) deformed positions.
/// \throw InvalidInput on a wrong size of V_deformed or f out of range.
Eigen::Matrix<double, 3, 2> face_jacobian(const TriMesh& rest, const MatXd& V_deformed, int f);

/// E_d = (1 / A) sum_t A_t ||W'_t - I||_F, W'_t the SPD part of J_t f_t (paper §8),
/// computed from the singular values s_1, s_2 of J_t f_t as sqrt((s_1-1)^2 + (s_2-1)^2)
/// (independent of the face bases; a reflected face keeps its singular values).
/// \throw InvalidInput on sizes, non-finite values or non-SPD tensors (naming the face).
double deformation_error(const TriMesh& rest, const MatXd& V_deformed, const FrameField& field);

/// Triangles whose orientation is inverted (or collapsed) by the deformation.
/// Planar rest mesh: the signed area in (x, y) of the deformed triangle is <= 0.
/// Surface: the deformed normal makes an angle >= 90 degrees with the rest normal
/// carried by the best rotation (Kabsch, det = +1) of the face's edge neighbourhood
/// (its three vertices and the opposite vertices of its adjacent faces) onto the
/// deformed neighbourhood; a collapsed triangle also counts. A rigid motion or a
/// scaling flips nothing; a triangle folded over its neighbours does.
/// \throw InvalidInput on a wrong size or non-finite V_deformed.
int count_flipped_triangles(const TriMesh& rest, const MatXd& V_deformed);

/// Interior edges whose dihedral angle (between the normals of its two faces) is
/// at least 90 degrees in V_deformed but below 90 degrees in the rest mesh: the
/// creases that the deformation bends over (0 for a planar rest mesh that stays
/// flip-free).
/// \throw InvalidInput on a wrong size or non-finite V_deformed.
int count_folded_edges(const TriMesh& rest, const MatXd& V_deformed);

/// The frame field carried to the deformed mesh (J_t f_t, in the deformed faces'
/// bases) and its nearest cross field (the polar rotation, det < 0 handled: the
/// rotation R maximising tr(R^T J_t f_t), i.e. the nearest proper rotation).
struct DeformedField {
  FrameField frames;  ///< J_t f_t split into cross and tensor, on the deformed mesh
  VecXd cross;        ///< #F nearest cross angle of J_t f_t
};
/// \param deformed the mesh with the deformed positions and the same faces as `rest`.
/// \throw InvalidInput if the faces differ (naming the first), on bad field sizes,
///   non-finite values or non-SPD tensors.
DeformedField deformed_frame_field(const TriMesh& rest, const TriMesh& deformed,
                                   const FrameField& field);

/// True if every vertex has z = 0 (|z| <= 1e-12 times the bounding-box diagonal)
/// and every normal is +z (an image mesh).
bool is_planar(const TriMesh& mesh);

}  // namespace framefield
