#pragma once
/// \file live_warp.h
/// The live-editing object of frameview (DESIGN §1): it owns the stages of the 2D
/// pipeline (frame_warp.h) and re-solves them on a worker thread while a person edits
/// the constraints, reusing what it can:
///
/// * the triangulation is kept while an edit is a drag (LiveEdit::drag): the faces are
///   re-assigned to the moved regions on the same mesh; it is redone only on a commit
///   (LiveEdit::commit, e.g. the mouse release) whose constraint outlines or pins differ
///   from those the mesh was built on;
/// * the FrameDeformer (its factorised global matrix) is kept while the constrained
///   faces, their fidelity weights and the pins stay the same: then only the field is
///   replaced (FrameDeformer::set_field) and the solve starts from the previous result;
///   during a drag it is kept even when the faces under a moved region change (the
///   fidelity weights stay on the faces of the last commit, so the preview costs no
///   refactorisation); the commit then re-weights (a numeric refactorisation) or, on a
///   new mesh, builds it afresh;
/// * the field's interpolation is kept while the constrained faces stay the same (new
///   values cost one back-substitution); a drag that moves them (a region's centre) is
///   interpolated by MovingFrameFieldInterpolator, whose one pattern serves every set of
///   faces on the mesh (a numeric refactorisation per step, the same field to rounding);
///   a commit interpolates for its faces as solve_warp does;
/// * a drag's solve is published as a preview after LiveWarpOptions::drag_iterations
///   iterations; once no newer request waits, the worker goes on from that preview to
///   the deformation's stopping rule and publishes the result again under the same
///   revision, so a drag that pauses converges;
/// * a request that a newer one replaces before the worker takes it is dropped; a solve
///   that a newer request overtakes is stopped once it has done
///   LiveWarpOptions::preview_iterations iterations and published as a preview, so the
///   picture follows a drag; a solve that nothing overtakes runs to the deformation's own
///   stopping rule;
/// * a commit's solve also runs solve_warp's accuracy rounds (docs/deformation.md) when
///   an item ends above 6% in its worst direction; a drag's previews do not.
///
/// The last finished result is exposed (latest()); results are published in the order
/// of their revisions, so a newer one never gives way to an older one.
///
/// A committed result on a fresh triangulation is solved from the rest shape with the
/// stages of solve_warp, so it is the framewarp solution of the same constraints; the
/// export (render_constraints_warp) always runs the whole pipeline afresh, exactly as
/// framewarp does.
///
/// Thread safety: every public member may be called from any thread; the worker never
/// calls back. The library never prints: failures of a solve are in LiveResult::error.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "framefield/core/error.h"
#include "framefield/core/frame_field.h"
#include "framefield/core/image.h"
#include "framefield/core/tri_mesh.h"
#include "framefield/deform/frame_deformer.h"
#include "framefield/warp2d/constraints.h"
#include "framefield/warp2d/frame_warp.h"

namespace framefield {

/// How an edit reaches the live object.
enum class LiveEdit {
  drag,   ///< a value or an outline moves: keep the mesh, re-solve from the last result
  commit  ///< the edit is done (release, typed value, undo): re-triangulate if outlines changed
};

struct LiveWarpOptions {
  /// The stages' options; the defaults are framewarp's (WarpOptions).
  /// `warp.progress` and `warp.deform.progress` are not used (the object sets its own).
  WarpOptions warp;
  /// Iterations a solve may not be stopped before, when a newer request is waiting, >= 1.
  int preview_iterations = 6;
  /// Iterations after which a drag's solve (LiveEdit::drag) is published as a preview
  /// and then refined (see the header), >= 0; 0: a drag's solve is not capped.
  int drag_iterations = 2;
  /// Checks `warp` (WarpOptions::validate, fields named "warp.<field>"),
  /// preview_iterations in [1, 1e6] and drag_iterations in [0, 1e6]; the LiveWarp
  /// constructor calls it. \throw InvalidOption naming the first field out of range.
  void validate() const;
};

/// One finished solve. Every array is on `mesh` (the rest mesh, image pixels, z = 0).
struct LiveResult {
  std::uint64_t revision = 0;  ///< the submit() it solved
  /// True when the solve ran to the deformation's stopping rule (status converged,
  /// iteration_cap or stalled); false for a preview stopped by a newer request or by
  /// LiveWarpOptions::drag_iterations.
  bool complete = false;
  bool refined = false;  ///< this result went on from the preview of the same revision
  bool retriangulated = false;  ///< this solve built a new mesh
  bool refactored = false;      ///< this solve built a new FrameDeformer
  std::shared_ptr<const TriMesh> mesh;
  MatXd deformed;          ///< #V x 3 deformed positions (source pixel frame)
  FrameField field;        ///< interpolated frame field on `mesh` (face bases)
  MatXd frame_u, frame_v;  ///< #F x 2 the two frame vectors of each face, image coordinates
  MatXd warped_u, warped_v;  ///< #F x 2 the same carried by the warp (J_t times them)
  VecXd face_error;  ///< #F paper §8 error of each face, sqrt((s1-1)^2 + (s2-1)^2)
  std::vector<int> face_item;  ///< #F item owning each face (-1: none, or the kept border)
  /// Per constraint item, as ConstraintReport::direction_error (0 for an item without faces).
  std::vector<double> item_error;
  std::vector<int> item_faces;  ///< faces per item
  DeformStatus status = DeformStatus::iteration_cap;
  int iterations = 0;
  double E_d = 0.0;
  int flipped_triangles = 0;
  double seconds = 0.0;  ///< wall time of this solve
  /// Non-empty when the solve failed (the message of the error, naming the item where
  /// the library does); the geometry is then that of the last good result, if any.
  std::string error;
};

class LiveWarp {
 public:
  /// \param width, height the source image size in pixels (>= 1).
  /// \throw InvalidInput on a bad size or options.
  LiveWarp(double width, double height, const LiveWarpOptions& options = {});
  /// Stops a running solve and joins the worker.
  ~LiveWarp();
  LiveWarp(const LiveWarp&) = delete;
  LiveWarp& operator=(const LiveWarp&) = delete;

  /// Posts the constraints to solve (a copy is taken) and returns its revision
  /// (1, 2, ...). A request still waiting is replaced (a replaced commit makes the next
  /// request a commit, so no re-triangulation is lost). The worker validates the set as
  /// a constraints file (constraints_to_json, parse_constraints); a set the file format
  /// refuses gives a result with `error` set.
  std::uint64_t submit(const ConstraintSet& constraints, LiveEdit edit);

  /// The last finished result (null before the first one). Cheap: a shared pointer.
  std::shared_ptr<const LiveResult> latest() const;

  /// The revision of the last submit() (0 before any).
  std::uint64_t revision() const;

  /// True when no request waits and no solve runs.
  bool idle() const;

  /// Blocks until idle() or until `timeout_seconds` passed; returns idle().
  bool wait_idle(double timeout_seconds) const;

  /// Results published so far (previews included).
  std::uint64_t published() const;

  double width() const;
  double height() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// What framewarp writes for `constraints`: solve_warp, the canvas of
/// options.canvas, render_warp with options.resample, and the source's ICC profile.
/// \throw as solve_warp and render_warp.
Image render_constraints_warp(const Image& source, const ConstraintSet& constraints,
                              const WarpOptions& options = {});

}  // namespace framefield
