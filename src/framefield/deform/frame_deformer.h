#pragma once
/// \file frame_deformer.h
/// Frame-driven deformation (paper §6, Eq. 5-8): moves the vertices so that every
/// triangle's Jacobian J_t is as close as possible to Q_t W_t^-1 (Q_t a free
/// rotation, W_t the tensor part of the frame), by local/global iterations with
/// the global matrix factored once.

#include <vector>

#include "framefield/core/frame_field.h"
#include "framefield/core/tri_mesh.h"

namespace framefield {

/// A vertex held at a position (hard) or pulled towards it (soft).
struct Pin {
  int vertex = -1;
  Vec3 position = Vec3::Zero();
};

struct DeformOptions {
  double lambda = 0.1;         ///< weight of the regulariser ||L (p' - p)||^2 (Eq. 8)
  int max_iterations = 500;    ///< iteration cap
  double tolerance = 1e-6;     ///< stop when the relative energy decrease is below this
  double fidelity = 1.0;       ///< extra weight of the faces flagged in `weighted_faces` (1 = paper)
  double perturbation = 0.0;   ///< magnitude (radians) of the seeded initial rotation perturbation
  unsigned seed = 1;           ///< seed of the perturbation
  bool prevent_flips = false;  ///< limit every step so that no triangle inverts (planar meshes)
  bool accelerate = true;      ///< Anderson acceleration of the local/global fixed point
  int anderson_depth = 5;      ///< number of previous iterates used by the acceleration
  bool soft_pins = false;      ///< pins as a penalty instead of hard constraints
  double pin_weight = 1e3;     ///< weight of soft pins (relative to the mean face term)
  /// Final placement: with pins the pins are kept; without, the result is moved by
  /// the best rigid motion onto the rest shape, so it neither drifts nor spins.
  bool rigid_placement = true;
};

/// Progress and outcome of a deformation.
struct DeformResult {
  MatXd V;                       ///< #V x 3 deformed positions (z = 0 for planar input)
  int iterations = 0;
  bool converged = false;        ///< the tolerance was reached before the cap
  std::vector<double> energy;    ///< energy after every iteration
  double E_d = 0.0;              ///< paper §8 error of the deformed frame field
  int flipped_triangles = 0;
};

/// Holds the factorised global matrix; solve() may be called repeatedly (the
/// viewer re-solves when only the targets change).
class FrameDeformer {
 public:
  /// \param field the frame field on `mesh` (its tensor part drives the targets).
  /// \param weighted_faces faces whose term is multiplied by options.fidelity.
  /// \param pins vertices to keep (hard) or pull (soft); positions in mesh units.
  /// \throw InvalidInput on sizes, bad ids, non-SPD tensors, bad options; SolverError.
  FrameDeformer(const TriMesh& mesh, const FrameField& field, const std::vector<int>& weighted_faces,
                const std::vector<Pin>& pins, const DeformOptions& options);
  ~FrameDeformer();
  FrameDeformer(FrameDeformer&&) noexcept;
  FrameDeformer& operator=(FrameDeformer&&) noexcept;

  /// Runs the iteration from the rest shape.
  /// \throw SolverError if the iteration produces non-finite positions.
  DeformResult solve();

 private:
  struct Impl;
  Impl* impl_;
};

/// One-shot convenience wrapper around FrameDeformer.
DeformResult deform_to_frame_field(const TriMesh& mesh, const FrameField& field,
                                   const std::vector<int>& weighted_faces,
                                   const std::vector<Pin>& pins, const DeformOptions& options = {});

/// Jacobian of the map rest -> deformed on face f: 3 x 2 (or 2 x 2 for planar
/// use, see is_planar) in the rest face basis.
Eigen::Matrix<double, 3, 2> face_jacobian(const TriMesh& rest, const MatXd& V_deformed, int f);

/// E_d = (1 / A) sum_t A_t ||W'_t - I||_F, W'_t the SPD part of J_t f_t (paper §8).
double deformation_error(const TriMesh& rest, const MatXd& V_deformed, const FrameField& field);

/// Triangles whose orientation is inverted by the deformation.
int count_flipped_triangles(const TriMesh& rest, const MatXd& V_deformed);

/// The frame field carried to the deformed mesh (J_t f_t, in the deformed faces'
/// bases) and its nearest cross field (the polar rotation, det < 0 handled).
struct DeformedField {
  FrameField frames;  ///< J_t f_t split into cross and tensor, on the deformed mesh
  VecXd cross;        ///< #F nearest cross angle of J_t f_t
};
DeformedField deformed_frame_field(const TriMesh& rest, const TriMesh& deformed,
                                   const FrameField& field);

/// True if every vertex has z = 0 and every normal is +z (an image mesh).
bool is_planar(const TriMesh& mesh);

}  // namespace framefield
