#pragma once
/// \file frame_deformer.h
/// Frame-driven deformation (paper §6, Eq. 5-8): moves the vertices so that every
/// triangle's Jacobian J_t is as close as possible to Q_t W_t^-1 (Q_t a free
/// rotation, W_t the tensor part of the frame), by the paper's local/global
/// iteration with the global matrix factored once, or (DeformOptions::prevent_flips)
/// by a fold-free solver that keeps every triangle's orientation.
///
/// The energy, dimensionless (the result does not depend on the mesh's units):
///
///   E(p) = (1/A) sum_t c_t A_t ||J_t(p) - Q_t W_t^-1||_F^2 + lambda R(p - p0) + E_pin(p)
///
/// with c_t the per-face weights, R the regulariser of Eq. 8 scaled to be a vertex
/// mean (W = 2 I yields exactly a half-size planar copy for any lambda) and E_pin the
/// soft-pin penalty. Hard pins are eliminated; a connected component without a pin
/// has one vertex fixed and is placed at the end (DeformOptions::rigid_placement).
/// The derivation, the fold-free barrier, its L-BFGS solver and the measured figures
/// are in docs/deformation.md.

#include <memory>
#include <vector>

#include "framefield/core/frame_field.h"
#include "framefield/core/tri_mesh.h"
#include "framefield/deform/deformation_measures.h"
#include "framefield/deform/deformed_field.h"

namespace framefield {

namespace detail {
struct DeformerState;
}

/// A vertex held at a position (hard) or pulled towards it (soft).
struct Pin {
  int vertex = -1;               ///< index into the mesh's vertices
  Vec3 position = Vec3::Zero();  ///< target, mesh units (z = 0 on planar meshes)
};

/// Options of the deformation. Every value is checked by the FrameDeformer constructor.
struct DeformOptions {
  double lambda = 0.1;       ///< weight of the regulariser R (Eq. 8), >= 0
  int max_iterations = 500;  ///< iteration cap, in [0, 1e6] (0 returns the start shape)
  double tolerance = 1e-6;   ///< stop when the relative energy decrease is below this, >= 0
  double fidelity = 1.0;  ///< weight c_t of the faces flagged in `weighted_faces` (1 = paper), > 0
  /// Magnitude (radians, >= 0) of the seeded perturbation of the initial rotations:
  /// the first local step's Q_t is multiplied by R(phi_t), phi_t uniform in
  /// [-perturbation, perturbation] drawn from std::mt19937(seed).
  double perturbation = 0.0;
  unsigned seed = 1;  ///< seed of the perturbation
  /// Fold-free deformation (docs/deformation.md, "Fold-free"): the energy plus an
  /// injectivity barrier (barrier.h), minimised by L-BFGS preconditioned with the
  /// global matrix, every step limited to before the first inversion (Smith &
  /// Schaefer 2015). Planar meshes keep every triangle's orientation; on surfaces each
  /// face keeps its orientation against its rest normal carried by the best rotation
  /// of its edge neighbourhood (so count_flipped_triangles finds none), and edges
  /// below 90 degrees at rest stay below. The start shape (rest shape with hard
  /// pins at their targets) must be flip-free (planar meshes: InvalidInput otherwise).
  /// Off: the paper's local/global iteration, which may fold.
  bool prevent_flips = false;
  double barrier_threshold = 0.25;  ///< size fraction below which the barrier acts, (0, 1]
  double barrier_weight = 1.0;      ///< weight of the barrier relative to the data term, > 0
  int lbfgs_memory = 8;             ///< (s, y) pairs of the fold-free solver, >= 1
  /// Anderson acceleration of the fixed point p -> global(local(p)), safeguarded:
  /// an accelerated iterate is used only if it lowers the energy; otherwise the plain
  /// step is taken (local/global solver only).
  bool accelerate = true;
  int anderson_depth = 5;   ///< number of previous iterates used by the acceleration, >= 1
  bool soft_pins = false;   ///< pins as a penalty instead of hard constraints
  double pin_weight = 1e3;  ///< weight of soft pins (relative to the mean face term), > 0
  /// Final placement: with pins the pins are kept; without, the result is moved by
  /// the best rigid motion (area-weighted Procrustes, no scaling) onto the rest
  /// shape, so it neither drifts nor spins.
  bool rigid_placement = true;
  /// Optional progress report ("deform", fraction of max_iterations) after every
  /// iteration, on the thread that runs solve().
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
  MatXd V;  ///< #V x 3 deformed positions, mesh units (z = 0 for planar input)
  int iterations = 0;
  DeformStatus status = DeformStatus::iteration_cap;  ///< why the iteration stopped
  bool converged = false;                             ///< status == DeformStatus::converged
  std::vector<double> energy;   ///< E(p) after every iteration (`iterations` entries)
  double initial_energy = 0.0;  ///< E at the start shape with the initial (perturbed) rotations
  int accelerated_steps = 0;    ///< iterations that used the Anderson iterate
  int refactorisations = 0;   ///< fold-free solver: numeric refactorisations of its preconditioner
  double E_d = 0.0;           ///< paper §8 error of the deformed frame field
  int flipped_triangles = 0;  ///< see count_flipped_triangles
  int folded_edges = 0;       ///< see count_folded_edges
};

/// How often a FrameDeformer factored its matrices outside the solves (the global
/// matrix and, with prevent_flips, the fold-free preconditioner count separately).
struct FactorisationCounts {
  int symbolic = 0;  ///< full factorisations (ordering, symbolic analysis and numeric)
  int numeric = 0;   ///< numeric refactorisations reusing the symbolic analysis
};

/// Holds the factorised global matrix; solve() may be called repeatedly, and the
/// targets, pin positions, pins and face weights changed in between without
/// refactoring from scratch (docs/deformation.md, "Re-solving"). A solve's result
/// depends only on the current inputs and its start, not on earlier solves. Not
/// thread-safe except request_stop().
class FrameDeformer {
 public:
  /// \param mesh the rest mesh (made by make_tri_mesh), planar (is_planar) or a surface.
  /// \param field the frame field on `mesh` (#F entries; its tensor part drives the targets).
  /// \param weighted_faces faces whose weight c_t is options.fidelity (1 elsewhere).
  /// \param pins vertices to keep (hard) or pull (soft); positions in mesh units.
  /// \throw InvalidInput on sizes, bad ids, repeated pins, non-SPD tensors, bad
  ///   options, or (prevent_flips, planar) a start shape with an inverted triangle;
  ///   SolverError if the global matrix cannot be factored.
  FrameDeformer(const TriMesh& mesh, const FrameField& field,
                const std::vector<int>& weighted_faces, const std::vector<Pin>& pins,
                const DeformOptions& options);
  ~FrameDeformer();
  FrameDeformer(FrameDeformer&&) noexcept;
  FrameDeformer& operator=(FrameDeformer&&) noexcept;

  /// Runs the iteration from the rest shape (hard pins at their targets).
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

  /// New target positions (mesh units) for the pinned vertices, one per pin in the
  /// order of the constructor's (or the last set_pins') pins: only the right-hand side
  /// and the start shape change, nothing is refactored. The next solve() starts from
  /// the rest shape with the new hard pin positions.
  /// \throw InvalidInput on a wrong count, a non-finite position, z != 0 on a planar
  ///   mesh, or (prevent_flips, planar) an inverted start shape; the deformer is then
  ///   unchanged.
  void set_pin_positions(const std::vector<Vec3>& positions);

  /// Replaces the pins (as the constructor's `pins`). Where the unknowns keep their
  /// matrix pattern (the same hard-pinned vertices, or soft pins on components that
  /// were pinned before), the matrices are refactored numerically only
  /// (SpdSolver::refactor); otherwise they are factored from scratch.
  /// \throw InvalidInput as the constructor (the deformer is then unchanged);
  ///   SolverError if a factorisation fails (the deformer is then unusable, as if moved
  ///   from).
  void set_pins(const std::vector<Pin>& pins);

  /// Replaces the per-face weights c_t of the data term (#F, finite, > 0; the
  /// constructor sets options.fidelity on `weighted_faces` and 1 elsewhere). The
  /// pattern of the matrices does not change: numeric refactorisation only.
  /// \throw InvalidInput on a wrong size or a bad value (naming the face; the deformer
  ///   is then unchanged); SolverError as set_pins.
  void set_face_weights(const VecXd& weights);

  /// Factorisations done so far by the constructor and the set_* calls (the fold-free
  /// solver's refactorisations during a solve are in DeformResult::refactorisations).
  FactorisationCounts factorisations() const;

 private:
  detail::DeformerState& state(const char* function) const;
  std::unique_ptr<detail::DeformerState> impl_;
};

/// One-shot convenience wrapper around FrameDeformer.
DeformResult deform_to_frame_field(const TriMesh& mesh, const FrameField& field,
                                   const std::vector<int>& weighted_faces,
                                   const std::vector<Pin>& pins, const DeformOptions& options = {});

}  // namespace framefield
