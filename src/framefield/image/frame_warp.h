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
#include "framefield/image/constraints.h"
#include "framefield/image/resample.h"
#include "framefield/image/triangulate.h"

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
  CanvasMode canvas = CanvasMode::bbox;
};

/// Requested against achieved stretch over one constraint item.
struct ConstraintReport {
  int item = -1;
  int faces = 0;
  double area = 0.0;           ///< pixels^2 covered by the item's faces
  Mat2 requested = Mat2::Identity();  ///< area-weighted mean of sqrt(S^T S)
  Mat2 achieved = Mat2::Identity();   ///< area-weighted mean of sqrt(J^T J)
  /// area-weighted mean over the faces of ||sqrt(J^T J) - sqrt(S^T S)||_F / ||sqrt(S^T S)||_F
  double error = 0.0;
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
  TriMesh mesh;                 ///< the triangulated source domain (pixels, z = 0)
  FaceStretch constraints;      ///< per-face requested stretch, pins as vertices
  FrameField field;             ///< interpolated frame field on `mesh`
  DeformResult deformation;     ///< deformed positions (source pixel frame) and E_d
  std::vector<ConstraintReport> reports;  ///< one per constraint item
  std::vector<double> pin_error;          ///< pixels, one per pin
  WarpTimings timings;
};

/// Runs triangulation, interpolation and deformation for an image of the given size.
/// \throw InvalidInput (constraints, options), SolverError
WarpSolution solve_warp(double width, double height, const ConstraintSet& constraints,
                        const WarpOptions& options = {});

/// The output canvas of a solution.
Canvas warp_canvas(const WarpSolution& solution, WarpOptions::CanvasMode mode);

/// Resamples `source` through the solution onto `canvas`; adds the time to
/// solution.timings.resample. \throw InvalidInput if the image size differs.
Image render_warp(const Image& source, WarpSolution& solution, const Canvas& canvas,
                  const ResampleOptions& options = {});

/// The map from output pixels to source positions of a solution (for --map-out).
WarpMap warp_map(const WarpSolution& solution, const Canvas& canvas, int threads = 0);

/// Writes the deformed mesh as OBJ: `v` = deformed positions in the source's pixel
/// frame (x right, y down, z = 0), `vt` = source texture coordinates
/// (u = x / width, v = 1 - y / height), and an .mtl beside it naming `image_path`.
/// \throw IoError
void write_warp_obj(const std::string& obj_path, const WarpSolution& solution,
                    const std::string& image_path);

/// Writes the --stats JSON: sizes, E_d, flipped triangles, iterations, per-item
/// requested/achieved stretch, pin errors and `timings` (the stages plus `io`).
/// \throw IoError
void write_warp_stats(const std::string& path, const WarpSolution& solution, const Canvas& canvas,
                      double io_seconds);

/// Per-face frames (face basis) that the constraints ask for: frame = S^-1.
FrameConstraints frame_constraints_from_stretch(const TriMesh& mesh, const FaceStretch& stretch);

/// The Jacobian of the warp on face f in image coordinates (2 x 2).
Mat2 image_jacobian(const TriMesh& mesh, const MatXd& deformed, int f);

}  // namespace framefield
