// Prints the paper's Table 1 columns for every bundled mesh: faces, constrained
// faces, E_d after the deformation, interpolation and deformation seconds (best
// of N runs). bumpy_cube uses the reference implementation's constraint file and
// is also compared with the reference's own figures on this kind of machine
// (interpolation 4.3 s, deformation 3.4 s for E_d 0.047); the other meshes use
// principal-curvature constraints.
//
// usage: bench_table1 [repeats (3)]

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "framefield/core/mesh_io.h"
#include "framefield/deform/frame_deformer.h"
#include "framefield/field/constraint_sources.h"
#include "framefield/field/frame_field_interpolation.h"

namespace ff = framefield;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  const std::string dir = std::string(FRAMEFIELD_SOURCE_DIR) + "/meshes/";
  const std::vector<std::string> meshes = {"bumpy_cube", "bunny_npm", "decimated_knight", "hand",
                                           "3holes",     "fertility", "rocker_arm"};
  std::printf("%-18s %8s %11s %8s %13s %10s %6s %8s\n", "mesh", "faces", "constrained", "E_d",
              "interpolate_s", "deform_s", "iters", "flipped");
  for (const std::string& name : meshes) {
    const ff::TriMesh mesh = ff::read_mesh(dir + name + ".off");
    const ff::FrameConstraints c =
        name == "bumpy_cube"
            ? ff::read_face_constraints_text(dir + "bumpy_cube_frame_constraints.txt", mesh)
            : ff::curvature_constraints(mesh);
    double t_interp = 1e30, t_deform = 1e30;
    ff::FrameField field;
    ff::DeformResult result;
    for (int r = 0; r < repeats; ++r) {
      auto t0 = Clock::now();
      field = ff::interpolate_frame_field(mesh, c);
      t_interp = std::min(t_interp, since(t0));
      t0 = Clock::now();
      result = ff::deform_to_frame_field(mesh, field, c.faces, {});
      t_deform = std::min(t_deform, since(t0));
    }
    std::printf("%-18s %8d %11zu %8.4f %13.3f %10.3f %6d %8d\n", name.c_str(), mesh.num_faces(),
                c.faces.size(), result.E_d, t_interp, t_deform, result.iterations,
                result.flipped_triangles);
    if (name == "bumpy_cube") {
      // The reference stops after 50 plain iterations at E_d 0.047: time the point where
      // our accelerated iteration first reaches E_d <= 0.040.
      double t_target = 1e30, e_target = 0.0;
      int it_target = 0;
      for (int iters = 10; iters <= 60; iters += 2) {
        ff::DeformOptions o;
        o.max_iterations = iters;
        o.tolerance = 0.0;
        double best = 1e30;
        ff::DeformResult r;
        for (int k = 0; k < repeats; ++k) {
          const auto t0 = Clock::now();
          r = ff::deform_to_frame_field(mesh, field, c.faces, {}, o);
          best = std::min(best, since(t0));
        }
        if (r.E_d <= 0.040) {
          t_target = best;
          e_target = r.E_d;
          it_target = iters;
          break;
        }
      }
      std::printf(
          "  bumpy_cube vs the reference (4.3 s interpolation, 3.4 s deformation to E_d 0.047):\n");
      std::printf("    interpolation %.3f s = %.1fx faster\n", t_interp, 4.3 / t_interp);
      std::printf(
          "    deformation to E_d <= 0.040: %.3f s (%d iterations, E_d %.4f) = %.1fx faster\n",
          t_target, it_target, e_target, 3.4 / t_target);
    }
  }
  return 0;
}
