// Using the framefield library directly: the two halves of the paper in a few
// calls. Built and run by ctest, so this example is known to work.
//
// 1. An image warp: constraints -> frame field -> deformation -> resampled image.
// 2. A surface: per-face frame constraints -> frame field -> deformation -> E_d.

#include <cstdio>
#include <string>

#include "framefield/core/mesh_io.h"
#include "framefield/deform/frame_deformer.h"
#include "framefield/field/constraint_sources.h"
#include "framefield/field/frame_field_interpolation.h"
#include "framefield/field/singularities.h"
#include "framefield/warp2d/frame_warp.h"
#include "framefield/imageio/image_io.h"

namespace ff = framefield;

int main(int argc, char** argv) {
  const std::string root = argc > 1 ? argv[1] : ".";

  // --- 1. Warp a photo: magnify a disk 1.6x, keep the border.
  const ff::Image photo = ff::read_image(root + "/images/astronaut.png");
  const ff::ConstraintSet constraints = ff::parse_constraints(
      R"({"version": 1, "constraints": [{"point": [226, 112], "radius": 72, "scale": [1.6, 1.6]}]})",
      "inline", photo.width, photo.height);
  ff::WarpOptions options;  // framewarp's defaults: fidelity 10, no flips, bilinear
  ff::WarpSolution warp = ff::solve_warp(photo.width, photo.height, constraints, options);
  const ff::Canvas canvas = ff::warp_canvas(warp, ff::WarpOptions::CanvasMode::bbox);
  const ff::Image warped = ff::render_warp(photo, warp, canvas, options.resample);
  ff::write_image("library_example_warped.png", warped);
  std::printf("warp: %d triangles, stretch error %.2f%%, %d flipped, output %lld x %lld\n",
              warp.mesh.num_faces(), 100.0 * warp.reports[0].error,
              warp.deformation.flipped_triangles, static_cast<long long>(warped.width),
              static_cast<long long>(warped.height));

  // --- 2. A surface field from the reference constraint file.
  const ff::TriMesh mesh = ff::read_mesh(root + "/meshes/bumpy_cube.off");
  const ff::FrameConstraints c =
      ff::read_face_constraints_text(root + "/meshes/bumpy_cube_frame_constraints.txt", mesh);
  const ff::FrameField field = ff::interpolate_frame_field(mesh, c);
  const ff::Singularities s = ff::cross_field_singularities(mesh, field.theta);
  ff::DeformOptions deform;  // lambda 0.1, Anderson acceleration, tolerance 1e-6
  const ff::DeformResult result = ff::deform_to_frame_field(mesh, field, c.faces, {}, deform);
  std::printf(
      "surface: %d faces, index sum %g (Euler characteristic %d), E_d %.4f after %d iterations\n",
      mesh.num_faces(), s.index_sum, ff::euler_characteristic(mesh), result.E_d, result.iterations);
  return warp.reports[0].error < 0.06 && result.E_d < 0.04 ? 0 : 1;
}
