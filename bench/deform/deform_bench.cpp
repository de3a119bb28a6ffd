// Frame-driven deformation on a real mesh: E_d against wall time for the plain
// local/global iteration and the Anderson-accelerated one (issue 3).
//
//   deform_bench [mesh.off] [constraints.txt] [lambda]
//
// Defaults: meshes/bumpy_cube.off with meshes/bumpy_cube_frame_constraints.txt and
// lambda = 0.1. Every row is a fresh run (factorisation included) with a fixed
// iteration count and tolerance 0; the last rows use the default stopping rule.

#include <chrono>
#include <cstdio>
#include <exception>
#include <string>

#include "framefield/core/mesh_io.h"
#include "framefield/core/sparse_solver.h"
#include "framefield/deform/frame_deformer.h"
#include "framefield/field/constraint_sources.h"
#include "framefield/field/frame_field_interpolation.h"

using namespace framefield;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct Run {
  DeformResult result;
  double seconds = 0.0;
};

Run run(const TriMesh& mesh, const FrameField& field, DeformOptions o) {
  const auto t0 = Clock::now();
  Run r;
  r.result = deform_to_frame_field(mesh, field, {}, {}, o);
  r.seconds = seconds_since(t0);
  return r;
}

void print(const char* mode, const Run& r) {
  std::printf("%-12s %6d %6d %9.3f %9.4f %12.6e %6d %s\n", mode, r.result.iterations,
              r.result.accelerated_steps, r.seconds, r.result.E_d,
              r.result.energy.empty() ? r.result.initial_energy : r.result.energy.back(),
              r.result.flipped_triangles, r.result.converged ? "yes" : "no");
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string root = FRAMEFIELD_SOURCE_DIR;
    const std::string mesh_path = argc > 1 ? argv[1] : root + "/meshes/bumpy_cube.off";
    const std::string cons_path =
        argc > 2 ? argv[2] : root + "/meshes/bumpy_cube_frame_constraints.txt";
    const double lambda = argc > 3 ? std::stod(argv[3]) : 0.1;

    auto t0 = Clock::now();
    const TriMesh mesh = read_mesh(mesh_path);
    const FrameConstraints cons = read_face_constraints_text(cons_path, mesh);
    const double t_read = seconds_since(t0);
    t0 = Clock::now();
    const FrameField field = interpolate_frame_field(mesh, cons);
    const double t_interp = seconds_since(t0);
    std::printf("mesh %s: %d vertices, %d faces, %zu constrained; solver %s\n", mesh_path.c_str(),
                mesh.num_vertices(), mesh.num_faces(), cons.faces.size(), SpdSolver::backend());
    std::printf("read %.3f s, interpolation %.3f s, lambda %g\n", t_read, t_interp, lambda);
    std::printf("E_d of the rest shape: %.4f\n\n", deformation_error(mesh, mesh.V, field));

    std::printf("%-12s %6s %6s %9s %9s %12s %6s %s\n", "mode", "iters", "accel", "seconds", "E_d",
                "energy", "flips", "converged");
    DeformOptions o;
    o.lambda = lambda;
    o.tolerance = 0.0;
    for (int iterations : {1, 10, 20, 30, 50, 100}) {
      o.max_iterations = iterations;
      o.accelerate = false;
      print("plain", run(mesh, field, o));
      o.accelerate = true;
      print("anderson", run(mesh, field, o));
    }
    std::printf("\ndefault stopping rule (tolerance %g, cap %d):\n", DeformOptions().tolerance,
                DeformOptions().max_iterations);
    o = DeformOptions();
    o.lambda = lambda;
    o.accelerate = false;
    print("plain", run(mesh, field, o));
    o.accelerate = true;
    print("anderson", run(mesh, field, o));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "deform_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
