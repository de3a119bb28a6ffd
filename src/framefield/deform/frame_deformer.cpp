// FrameDeformer: the public face of the deformation. Construction assembles and
// factors the system (system_assembly.cpp); solve() runs the local/global iteration
// (local_global.cpp) or the fold-free one (fold_free_solve.cpp) and measures the
// result (deformation_measures.cpp).

#include "framefield/deform/frame_deformer.h"

#include <cmath>
#include <string>
#include <utility>

#include "framefield/core/error.h"
#include "framefield/deform/detail/deform_checks.h"
#include "framefield/deform/detail/deformer_state.h"
#include "framefield/deform/detail/rotation_fit.h"

namespace framefield {

using detail::DeformerState;
using detail::str;

namespace {

/// Runs the configured solver from P and fills the result.
DeformResult run(DeformerState& s, MatXd P) {
  s.stop_requested = false;
  DeformResult res;
  if (s.opt.prevent_flips)
    s.solve_fold_free(P, res);
  else
    s.solve_local_global(P, res);
  res.converged = res.status == DeformStatus::converged;
  if (s.planar) P.col(2).setZero();
  if (s.pins.empty() && s.opt.rigid_placement)
    detail::place_rigidly(P, s.P0, s.vertex_area, s.planar);
  res.V = P;
  res.E_d = deformation_error(s.mesh, P, s.field);
  res.flipped_triangles = count_flipped_triangles(s.mesh, P);
  res.folded_edges = count_folded_edges(s.mesh, P);
  return res;
}

}  // namespace

const char* to_string(DeformStatus status) {
  switch (status) {
    case DeformStatus::converged:
      return "converged";
    case DeformStatus::iteration_cap:
      return "iteration_cap";
    case DeformStatus::stalled:
      return "stalled";
    case DeformStatus::stopped:
      return "stopped";
  }
  return "unknown";
}

FrameDeformer::FrameDeformer(const TriMesh& mesh, const FrameField& field,
                             const std::vector<int>& weighted_faces, const std::vector<Pin>& pins,
                             const DeformOptions& options)
    : impl_(std::make_unique<DeformerState>()) {
  DeformerState& s = *impl_;
  detail::check_mesh(mesh, "FrameDeformer");
  DeformerState::validate(options);
  s.mesh = mesh;
  s.opt = options;
  s.nv = mesh.num_vertices();
  s.nf = mesh.num_faces();
  s.planar = is_planar(mesh);
  s.dim = s.planar ? 2 : 3;
  s.set_targets(field);

  s.face_weight = VecXd::Ones(s.nf);
  for (size_t i = 0; i < weighted_faces.size(); ++i) {
    const int f = weighted_faces[i];
    if (f < 0 || f >= s.nf)
      throw InvalidInput("FrameDeformer: weighted_faces[" + str(i) + "] = " + str(f) +
                         " is out of range [0, " + str(s.nf) + ")");
    s.face_weight(f) = options.fidelity;
  }
  s.check_pins(pins);
  s.pins = pins;

  s.total_area = mesh.total_area();
  s.P0 = mesh.V;
  s.assemble_faces();
  s.assemble_regulariser();
  s.assemble_soft_pins();
  s.choose_unknowns();
  s.assemble_global_matrix();
  s.assemble_rhs();
  s.factor();
  if (options.prevent_flips) s.find_hinges();
  s.check_start_flip_free(s.Pstart, "FrameDeformer");
}

FrameDeformer::~FrameDeformer() = default;
FrameDeformer::FrameDeformer(FrameDeformer&&) noexcept = default;
FrameDeformer& FrameDeformer::operator=(FrameDeformer&&) noexcept = default;

DeformerState& FrameDeformer::state(const char* function) const {
  if (!impl_)
    throw InvalidInput(std::string("FrameDeformer::") + function + ": deformer was moved from");
  return *impl_;
}

void FrameDeformer::set_field(const FrameField& field) {
  state("set_field").set_targets(field);
}

void FrameDeformer::set_pin_positions(const std::vector<Vec3>& positions) {
  DeformerState& s = state("set_pin_positions");
  if (positions.size() != s.pins.size())
    throw InvalidInput("FrameDeformer::set_pin_positions: " + str(positions.size()) +
                       " positions for " + str(s.pins.size()) + " pins");
  std::vector<Pin> moved = s.pins;
  for (size_t i = 0; i < positions.size(); ++i) {
    if (!positions[i].allFinite())
      throw InvalidInput("FrameDeformer::set_pin_positions: positions[" + str(i) +
                         "] is not finite");
    if (s.planar && positions[i].z() != 0.0)
      throw InvalidInput("FrameDeformer::set_pin_positions: positions[" + str(i) +
                         "] has z != 0 on a planar mesh");
    moved[i].position = positions[i];
  }
  MatXd start = s.start_shape(moved);
  s.check_start_flip_free(start, "FrameDeformer::set_pin_positions");
  // The matrices do not depend on where the pins are: only the start shape and the
  // right-hand side change.
  s.pins = std::move(moved);
  s.Pstart = std::move(start);
  s.assemble_rhs();
}

void FrameDeformer::set_pins(const std::vector<Pin>& pins) {
  DeformerState& s = state("set_pins");
  s.check_pins(pins);
  s.check_start_flip_free(s.start_shape(pins), "FrameDeformer::set_pins");
  try {
    s.pins = pins;
    s.assemble_soft_pins();
    s.choose_unknowns();
    s.assemble_global_matrix();
    s.assemble_rhs();
    s.factor();
  } catch (...) {
    impl_.reset();  // half-updated: unusable, as if moved from
    throw;
  }
}

void FrameDeformer::set_face_weights(const VecXd& weights) {
  DeformerState& s = state("set_face_weights");
  if (weights.size() != s.nf)
    throw InvalidInput("FrameDeformer::set_face_weights: weights must have #F = " + str(s.nf) +
                       " entries, got " + str(weights.size()));
  for (int f = 0; f < s.nf; ++f)
    if (!std::isfinite(weights(f)) || !(weights(f) > 0.0))
      throw InvalidInput("FrameDeformer::set_face_weights: weights(" + str(f) +
                         ") = " + std::to_string(weights(f)) + " must be finite and > 0");
  try {
    s.face_weight = weights;
    s.assemble_faces();
    s.assemble_soft_pins();  // mu follows the data term
    s.assemble_global_matrix();
    s.assemble_rhs();
    s.factor();
  } catch (...) {
    impl_.reset();
    throw;
  }
}

FactorisationCounts FrameDeformer::factorisations() const {
  const DeformerState& s = state("factorisations");
  return {s.symbolic_factorisations, s.numeric_factorisations};
}

void FrameDeformer::request_stop() {
  if (impl_) impl_->stop_requested = true;
}

DeformResult FrameDeformer::solve() {
  DeformerState& s = state("solve");
  return run(s, s.Pstart);
}

DeformResult FrameDeformer::solve(const MatXd& start) {
  DeformerState& s = state("solve");
  detail::check_positions(s.mesh, start, "FrameDeformer::solve", "start");
  MatXd P(s.nv, 3);
  for (int v = 0; v < s.nv; ++v) P.row(v) = detail::vertex_of(start, v).transpose();
  if (s.planar) P.col(2).setZero();
  // Components without pins: translate so that the anchor sits at its rest place.
  std::vector<Vec3> shift(s.nv, Vec3::Zero());
  for (int v = 0; v < s.nv; ++v) {
    const int a = s.anchor_of[v];
    if (a >= 0) shift[v] = (s.Pstart.row(a) - P.row(a)).transpose();
  }
  for (int v = 0; v < s.nv; ++v) {
    if (s.anchor_of[v] >= 0)
      P.row(v) += shift[v].transpose();
    else if (s.free_id[v] < 0)
      P.row(v) = s.Pstart.row(v);  // hard pins and unused vertices
  }
  if (s.opt.prevent_flips && s.planar) {
    int f = -1;
    if (detail::has_flip_2d(P, s.mesh.F, &f))
      throw InvalidInput("FrameDeformer::solve: start has an inverted triangle (face " + str(f) +
                         ")");
  }
  return run(s, P);
}

DeformResult deform_to_frame_field(const TriMesh& mesh, const FrameField& field,
                                   const std::vector<int>& weighted_faces,
                                   const std::vector<Pin>& pins, const DeformOptions& options) {
  FrameDeformer deformer(mesh, field, weighted_faces, pins, options);
  return deformer.solve();
}

}  // namespace framefield
