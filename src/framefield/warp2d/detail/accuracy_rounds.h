#pragma once
/// \file accuracy_rounds.h
/// Internal: the fold-free warp's accuracy rounds (docs/deformation.md, "Accuracy
/// rounds"). The unlimited solver meets a constraint that pins or a strong shrink
/// obstruct by folding the triangles in the way; the fold-free energy minimum there
/// keeps the surroundings intact and spreads the error over the whole region
/// instead (a 1.6x disk 10 px from three pins: 15% in its worst direction, where
/// folding reaches 7.7%). A region can only get its stretch without folding if the
/// picture around it gives way and a few faces next to the obstruction take the
/// error, so each round, for every item still above kConstraintErrorWarning:
///
///  * its faces' data weights grow 3x (starting from options.deform.fidelity), each
///    divided by (e_f + 0.02) / mean, e_f the face's per-direction error (an
///    iteratively reweighted least-squares step towards the area-weighted mean of
///    e_f, the figure the promise uses, instead of the energy's mean square);
///  * the barrier threshold is 0.4 x options.deform.barrier_threshold, so that the
///    faces around the obstruction may shear (a shear 4 already reaches the default
///    threshold 0.25 in its short direction while its area does not change);
///
/// and the deformation is solved again from the last result, to 100 x the caller's
/// tolerance, at most 1e-3 unless the caller's is larger (each round starts close to
/// its answer). A round that squashes a face below kAccuracyAreaFloor of its
/// requested area (or below the first solve's smallest ratio, if that is smaller) is
/// solved again with the caller's threshold, which then stays; if that squashes one
/// too, the rounds end there. They also end when every item is within
/// kConstraintErrorWarning, after kAccuracyRounds rounds, or when a round does not
/// lower the worst item's error by 0.1 points. The result with the smallest worst
/// item error is kept. Only fold-free solves (options.prevent_flips, planar: image
/// and planar mesh warps) that ended `converged` or `stalled` with an item above the
/// warning run rounds (one cut short by the iteration cap stays as it is); each
/// round has options.max_iterations of its own, and every round is flip-free as the
/// first solve. The live warp (live_warp.h) runs them on a commit, not on a drag's
/// previews.

#include <vector>

#include "framefield/deform/frame_deformer.h"
#include "framefield/warp2d/frame_warp.h"

namespace framefield {
namespace detail {

/// Largest number of accuracy rounds after the first solve.
constexpr int kAccuracyRounds = 6;

/// A round whose result has a face below this fraction of its requested area (of its
/// source area where nothing is requested), or below the first solve's smallest
/// fraction if that is smaller, ends the rounds and is dropped.
constexpr double kAccuracyAreaFloor = 1e-3;

/// Per item (#items), the area-weighted max |sigma - 1| over the singular values of
/// J S^-1 at positions V (signed: a reversed face counts with sigma < 0), as
/// ConstraintReport::direction_error; 0 for an item without faces.
std::vector<double> item_direction_errors(const TriMesh& mesh, const FaceStretch& stretch,
                                          const MatXd& V, size_t items);

/// Runs the accuracy rounds on `result` (the first solve's on `mesh` towards `field`,
/// with `weighted` and `pins` as given to it, `stretch` the faces' requests) and
/// replaces it by the best one; `result.iterations`
/// becomes the total over the solves. Returns the number of rounds run (0 when
/// nothing was above the warning or the solve was not fold-free).
/// \throw SolverError as FrameDeformer::solve.
int run_accuracy_rounds(const TriMesh& mesh, const FrameField& field, const FaceStretch& stretch,
                        size_t items, const std::vector<int>& weighted,
                        const std::vector<Pin>& pins, const DeformOptions& options,
                        DeformResult& result);

}  // namespace detail
}  // namespace framefield
