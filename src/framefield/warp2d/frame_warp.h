#pragma once
/// \file frame_warp.h
/// The whole 2D pipeline of framewarp (paper §3, §5, §6, Fig. 13), shared by the
/// command line and the viewer: triangulate the image domain with the constraint
/// outlines, turn the constraints into per-face frames (frame = S^-1), interpolate
/// the frame field, deform the mesh, and resample the image through the warp.

#include <string>
#include <vector>

#include "framefield/core/frame_field.h"
#include "framefield/core/image.h"
#include "framefield/deform/frame_deformer.h"
#include "framefield/field/frame_field_interpolation.h"
#include "framefield/warp2d/constraints.h"
#include "framefield/warp2d/resample.h"
#include "framefield/warp2d/triangulate.h"

namespace framefield {

/// Deformation defaults for images: fidelity 10 on user-constrained faces and
/// flip prevention on (DESIGN §5: 1-6% stretch error instead of 10-16%).
DeformOptions image_deform_defaults();

/// Options of every stage; the defaults are those of framewarp.
struct WarpOptions {
  TriangulateOptions triangulate;
  InterpolationOptions interpolation;
  DeformOptions deform = image_deform_defaults();
  ResampleOptions resample;
  enum class CanvasMode { bbox, source };
  /// The output frame; a solution with Border::fixed always has the source's.
  CanvasMode canvas = CanvasMode::bbox;
  /// Optional stage report (the library never prints): called with (stage, 0) as
  /// each stage starts, with fractions in between where the stage measures them
  /// (the deformation, once per iteration, as a fraction of the iteration cap),
  /// and with (stage, 1) as it ends. Stages: "triangulate", "interpolate",
  /// "deform" (solve_warp), "resample" (render_warp). Unless `deform.progress` is
  /// set, the deformation reports through this callback.
  ProgressCallback progress = nullptr;
  void* progress_user = nullptr;  ///< passed to `progress`

  /// Checks every value against the range documented above (the nested options too;
  /// their fields are named "deform.lambda", "triangulate.min_angle_deg", ...) (the library calls it at
  /// entry, the command lines after parsing their flags).
  /// \throw InvalidOption naming the first field out of range.
  void validate() const;
};

/// A constraint whose per-direction error (ConstraintReport::direction_error)
/// ends above this gets a warning (the README's accuracy promise).
constexpr double kConstraintErrorWarning = 0.06;

/// Requested against achieved stretch over one constraint item, over the faces it
/// owns (where items overlap, the later one owns the faces). An item that owns no
/// face (`faces` == 0: covered by later items, or too thin) has no figures: `requested`,
/// `achieved` and both errors are 0 then, and WarpSolution::warnings says so.
struct ConstraintReport {
  int item = -1;
  int faces = 0;
  double area = 0.0;              ///< pixels^2 covered by the item's faces
  Mat2 requested = Mat2::Zero();  ///< area-weighted mean of sqrt(S^T S)
  Mat2 achieved = Mat2::Zero();   ///< area-weighted mean of sqrt(J^T J)
  /// Relative Frobenius error, area-weighted over the faces:
  /// ||sqrt(J^T J) - sqrt(S^T S)||_F / ||sqrt(S^T S)||_F. It hides failures in the
  /// small direction of an anisotropic request.
  double error = 0.0;
  /// Worst per-direction error, area-weighted over the faces: max_i |sigma_i - 1|
  /// over the singular values sigma_i of J S^-1 (S requested, J achieved, image
  /// coordinates). sigma_max and sigma_min are the largest and smallest ratio
  /// |J d| / |S d| over source directions d, so it is 0 exactly when J = Q S with
  /// a rotation Q (the deformation's free rotation), and 0.05 means some direction
  /// came out 5% longer or shorter than requested. The accuracy promise uses it.
  double direction_error = 0.0;
};

/// Seconds spent in each stage.
struct WarpTimings {
  double triangulate = 0.0;
  double interpolate = 0.0;
  double deform = 0.0;
  double resample = 0.0;
  double hatch = 0.0;  ///< the --hatch pictures, when drawn (set by the caller)
};

/// The geometric solution of a warp: everything but the pixels.
struct WarpSolution {
  double width = 0.0, height = 0.0;  ///< source image size (pixels)
  TriMesh mesh;                      ///< the triangulated source domain (pixels, z = 0)
  FaceStretch face_stretch;  ///< per-face requested stretch (assign_constraints), pins as vertices
  FrameField field;          ///< interpolated frame field on `mesh`
  DeformResult deformation;  ///< deformed positions (source pixel frame) and E_d
  std::vector<ConstraintReport> reports;  ///< one per constraint item
  std::vector<double> pin_error;          ///< pixels, one per pin (distinct vertex)
  ConstraintSet::Border border = ConstraintSet::Border::fixed;  ///< the file's mode
  /// How far the image-border vertices moved (pixels): median and maximum
  /// (0 with Border::fixed).
  double border_motion_median = 0.0, border_motion_max = 0.0;
  /// What a user should know about the result, one sentence each, naming the
  /// constraints file and the item: items that own no face (covered by later
  /// items) and items whose direction_error ends above kConstraintErrorWarning.
  /// The library never prints them.
  std::vector<std::string> warnings;
  WarpTimings timings;
};

/// Runs triangulation, interpolation and deformation for an image of the given size.
/// With Border::fixed every vertex on the image border is a hard pin at its place
/// (soft with options.deform.soft_pins) besides the file's pins.
/// \throw InvalidInput (constraints, options); SolverError if a stage fails on
///   constraints that passed parse_constraints (the message names the constraints
///   file and the most extreme item, the one whose stretch is farthest from a
///   rotation).
WarpSolution solve_warp(double width, double height, const ConstraintSet& constraints,
                        const WarpOptions& options = {});

/// The stages after triangulation, shared by solve_warp and solve_mesh_warp: with
/// s.mesh and s.face_stretch filled, interpolates the field, deforms the mesh and fills
/// reports, pin_error, warnings, timings and the border motion, measured over
/// `outline_vertices` (the image border, or a mesh's boundary vertices).
/// \throw SolverError as solve_warp.
void finish_warp(WarpSolution& s, const ConstraintSet& constraints, const WarpOptions& options,
                 const std::vector<int>& outline_vertices);

/// The output canvas of a solution: the source's frame with Border::fixed or mode
/// source, else the bounding box of the deformed mesh.
Canvas warp_canvas(const WarpSolution& solution, WarpOptions::CanvasMode mode);

/// Resamples `source` through the solution onto `canvas`; adds the time to
/// solution.timings.resample and reports the stage "resample" (0, then 1) through
/// `progress` if given. \throw InvalidInput if the image size differs.
Image render_warp(const Image& source, WarpSolution& solution, const Canvas& canvas,
                  const ResampleOptions& options = {}, ProgressCallback progress = nullptr,
                  void* progress_user = nullptr);

/// The map from output pixels to source positions of a solution (for --map-out).
WarpMap warp_map(const WarpSolution& solution, const Canvas& canvas, int threads = 0);

/// Writes the deformed mesh as OBJ: `v` = deformed positions in the source's pixel
/// frame (x right, y down, z = 0), `vt` = source texture coordinates
/// (u = x / width, v = 1 - y / height), and an .mtl beside it naming `image_path`.
/// \throw IoError
void write_warp_obj(const std::string& obj_path, const WarpSolution& solution,
                    const std::string& image_path);

/// Writes the --stats JSON: sizes, E_d, flipped triangles, iterations, `status`
/// (to_string(DeformStatus)), `border` (the file's mode), per item `faces`, `area` and, for items
/// that own faces, `requested`/`achieved` stretch, `error` and `direction_error`; the maxima of
/// both errors, pin errors, `border_motion`, `warnings` and `timings` (the stages, `hatch` and
/// `io`). \throw IoError
void write_warp_stats(const std::string& path, const WarpSolution& solution, const Canvas& canvas,
                      double io_seconds);

/// Per-face frames (face basis) that the constraints ask for: frame = S^-1.
FrameConstraints frame_constraints_from_stretch(const TriMesh& mesh, const FaceStretch& stretch);

/// The Jacobian of the warp on face f in image coordinates (2 x 2).
Mat2 image_jacobian(const TriMesh& mesh, const MatXd& deformed, int f);

/// The per-direction error of a face whose warp Jacobian is J (image_jacobian) where the
/// stretch S was asked for: max_i |sigma_i - 1| over the signed singular values of J S^-1
/// (sigma_max >= |sigma_min|, sigma_min < 0 when det < 0: a reflection counts as a wrong
/// direction).
/// ConstraintReport::direction_error (and LiveResult::item_error) is its area-weighted
/// mean over an item's faces.
double direction_error(const Mat2& J, const Mat2& S);

}  // namespace framefield
