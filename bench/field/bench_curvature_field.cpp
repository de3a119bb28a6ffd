// Curvature fields before and after issue 8 §1, in one process:
//
//   bench_curvature_field [mesh ...]
//
// Default meshes: fandisk (and its 1-to-4 subdivision), camelhead, three_peaks and bumpy_cube
// from meshes/, plus the scans of the shared data set when FRAMEFIELD_SHARED_DATA (or the
// configured directory) holds them. "before": the 1-ring shape operator (one averaging
// step) made a hard constraint on every anisotropic face, then interpolate_frame_field
// (the library's former curvature_constraints, kept below). "after": curvature_frame_field
// with default options, then interpolate_frame_field of its constraints (what framequad
// --curvature runs). Singular vertices count interior and boundary vertices with a nonzero
// index. Times are one run each, mesh reading excluded.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "framefield/core/error.h"
#include "framefield/core/mesh_io.h"
#include "framefield/field/curvature_field.h"
#include "framefield/field/frame_field_interpolation.h"
#include "framefield/field/singularities.h"
#include "../../tests/field/field_test_util.h"  // subdivide_midpoint, shared_mesh_path

using namespace framefield;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The former source: 1-ring curvature, a hard constraint on every anisotropic face.
FrameConstraints one_ring_constraints(const TriMesh& mesh) {
  const FaceCurvature k = face_curvature(mesh, 1);
  const double diag = mesh.bbox_diagonal(), lo = 0.005 * diag, hi = 0.05 * diag;
  auto length = [&](double kappa) {
    return std::abs(kappa) > 0.0 ? std::clamp(1.0 / std::abs(kappa), lo, hi) : hi;
  };
  FrameConstraints c;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const double a1 = std::abs(k.k1(f)), a2 = std::abs(k.k2(f));
    if (!(a1 * diag >= 2.0) || (a1 - a2) / a1 < 0.5) continue;
    const Vec2 d1 = k.d1.row(f).transpose(), d2(-d1(1), d1(0));
    Mat2 frame;
    frame.col(0) = length(k.k1(f)) * d1;
    frame.col(1) = length(k.k2(f)) * d2;
    c.faces.push_back(f);
    c.frames.push_back(frame);
  }
  return c;
}

int singular(const Singularities& s) {
  return s.positive + s.negative + s.boundary_positive + s.boundary_negative;
}

void row(const std::string& name, const TriMesh& m) {
  auto t0 = Clock::now();
  const FrameConstraints before_c = one_ring_constraints(m);
  const FrameField before = interpolate_frame_field(m, before_c);
  const double t_before = seconds_since(t0);
  t0 = Clock::now();
  const CurvatureField cf = curvature_frame_field(m);
  const FrameField after = interpolate_frame_field(m, cf.constraints);
  const double t_after = seconds_since(t0);
  const Singularities sb = cross_field_singularities(m, before.theta);
  const Singularities sa = cross_field_singularities(m, after.theta);
  const Singularities sd = cross_field_singularities(m, cf.field.theta);
  std::printf("%-26s %7d %7d %4.0f%% %7d %7d %4.0f%% %7d %8.3f %8.3f %6.1fx %5g\n", name.c_str(),
              m.num_faces(), singular(sb), 100.0 * before_c.faces.size() / m.num_faces(),
              singular(sa), sa.boundary_positive + sa.boundary_negative,
              100.0 * cf.constraints.faces.size() / m.num_faces(), singular(sd), t_before, t_after,
              t_after / t_before, sa.total_index_sum - euler_characteristic(m));
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::vector<std::string> paths;
    for (int i = 1; i < argc; ++i) paths.push_back(argv[i]);
    const std::string repo = std::string(FRAMEFIELD_SOURCE_DIR) + "/meshes/";
    if (paths.empty()) {
      for (const char* n : {"fandisk.off", "camelhead.off", "three_peaks.off", "bumpy_cube.off"})
        paths.push_back(repo + n);
      for (const char* n : {"bunny_stanford_scan.off", "armadillo.off", "horse.off", "face.off"})
        if (!test::shared_mesh_path(n).empty()) paths.push_back(test::shared_mesh_path(n));
    }
    std::printf("%-26s %7s %7s %5s %7s %7s %5s %7s %8s %8s %7s %5s\n", "mesh", "faces", "sing.",
                "hard", "sing.", "(bnd)", "hard", "dense", "before s", "after s", "ratio",
                "PH");
    std::printf("%-26s %7s %13s %21s %7s\n", "", "", "before", "after (interpolated)", "after");
    for (const std::string& p : paths) {
      MeshReadOptions options;
      options.components = ComponentMode::keep_largest;
      const TriMesh m = read_mesh(p, options);
      const std::string name = p.substr(p.find_last_of('/') + 1);
      row(name, m);
      if (name == "fandisk.off") row("fandisk.off 1-to-4", test::subdivide_midpoint(m));
    }
    std::printf("\nPH: interior + boundary index sum minus the Euler characteristic (0 expected)\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_curvature_field: %s\n", e.what());
    return 1;
  }
  return 0;
}
