// Quad extraction timings (issue 8 §4):
//
//   quad_bench [n]
//
// A planar n x n grid of squares (2 n^2 triangles, 100352 for the default n = 224) with a
// rotated, skewed affine map of about 1/3 quad per triangle, extracted three ways: as it
// is; with every face in its own chart (a transition across every interior edge, the worst
// case for tracing); and with the map 3x finer (9x the quads). Best of 3 wall times, with
// make_tri_mesh on the same mesh as the baseline measured in the same run.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <functional>

#include "framefield/core/primitives.h"
#include "framefield/quad/extract_quads.h"

using namespace framefield;
using Clock = std::chrono::steady_clock;

namespace {

// Best of `runs` wall times; `cpu` gets the process CPU time of that run (the machine may
// be shared, then the CPU time is the steadier figure).
double best_of(int runs, const std::function<void()>& fn, double* cpu = nullptr) {
  double best = 1e300;
  for (int r = 0; r < runs; ++r) {
    const auto t0 = Clock::now();
    const std::clock_t c0 = std::clock();
    fn();
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    if (wall < best) {
      best = wall;
      if (cpu) *cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
    }
  }
  return best;
}

MatXd affine_uv(const TriMesh& mesh, double scale) {
  const double a = 0.3;
  Mat2 A;
  A << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  Mat2 skew;
  skew << 1.0, 0.35, 0.0, 0.9;
  A = scale * A * skew;
  MatXd uv(3 * mesh.num_faces(), 2);
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      uv.row(3 * f + k) =
          (A * mesh.V.row(mesh.F(f, k)).head<2>().transpose() + Vec2(0.31, 0.17)).transpose();
  return uv;
}

MatXd scramble(MatXd uv) {
  unsigned x = 2463534242u;
  for (Eigen::Index f = 0; f < uv.rows() / 3; ++f) {
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    const int k = static_cast<int>(x % 4);
    const Vec2 t(double((x >> 4) % 41) - 20.0, double((x >> 12) % 41) - 20.0);
    for (int c = 0; c < 3; ++c) {
      Vec2 p = uv.row(3 * f + c).transpose();
      for (int i = 0; i < k; ++i) p = Vec2(-p.y(), p.x());
      uv.row(3 * f + c) = (p + t).transpose();
    }
  }
  return uv;
}

}  // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 224;
  if (n < 2 || n > 4000) {
    std::fprintf(stderr, "quad_bench: n must be in [2, 4000]\n");
    return 1;
  }
  const TriMesh mesh = make_grid(n, n);
  double base_cpu = 0.0;
  const double base = best_of(
      3, [&] { make_grid(n, n); }, &base_cpu);
  std::printf("mesh: %d triangles; baseline make_grid (builds the TriMesh) %.3f s (cpu %.3f s)\n",
              mesh.num_faces(), base, base_cpu);
  // About one quad per 3 triangles: n^2 / 1.5 quads over the unit square.
  const double scale = n / std::sqrt(1.5 * 0.9);
  struct Case {
    const char* name;
    MatXd uv;
  };
  const Case cases[] = {{"affine map", affine_uv(mesh, scale)},
                        {"a chart per face", scramble(affine_uv(mesh, scale))},
                        {"affine map, 3x finer", affine_uv(mesh, 3.0 * scale)}};
  std::printf("%-22s %8s %9s %8s %8s %10s %8s\n", "case", "quads", "non-quads", "seconds", "cpu s",
              "cpu ratio", "kquad/s");
  for (const Case& c : cases) {
    QuadExtraction r;
    double cpu = 0.0;
    const double t = best_of(
        3, [&] { r = extract_quads(mesh, c.uv); }, &cpu);
    std::printf("%-22s %8d %9d %8.3f %8.3f %10.2f %8.0f\n", c.name, r.stats.quads,
                r.stats.non_quads, t, cpu, cpu / base_cpu, r.stats.quads / cpu / 1e3);
  }
  return 0;
}
