// Integer-grid parametrisation timings:
//
//   bench_param [--no-baseline] [--cells N] [mesh ...]
//
// Default: meshes/bumpy_cube.off with the cross part of its constraints
// (bumpy_cube_frame_constraints.txt), at about 2700 cells. Any other mesh gets its smoothest
// cross field (no constraint) at about #F / 15 cells; --cells N sets the count for all. Prints faces, singularities, integer
// and continuous unknowns, the stage times of integer_grid_map (wall) and its CPU time,
// stiffening rounds and flips.
//
// Baseline, in the same run: the greedy rounding the reference does, re-factoring the whole
// sparse system (continuous and still-free integer unknowns) after each batch of rounded
// unknowns, 36 batches as measured on the reference. It is compared with integer_grid_map
// without stiffening (the same work: one rounded map), by time and by energy (the
// area-weighted mean of |h J - target|^2; lower is better).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "framefield/core/frame.h"
#include "framefield/core/mesh_io.h"
#include "framefield/core/sparse_solver.h"
#include "framefield/field/constraint_sources.h"
#include "framefield/field/frame_field_interpolation.h"
#include "framefield/param/cut_graph.h"
#include "framefield/param/integer_grid_map.h"
#include "framefield/param/integer_rounding.h"
#include "framefield/param/seamless_system.h"

using namespace framefield;
using Clock = std::chrono::steady_clock;

namespace {

struct Timer {
  Clock::time_point wall = Clock::now();
  std::clock_t cpu = std::clock();
  double wall_s() const { return std::chrono::duration<double>(Clock::now() - wall).count(); }
  double cpu_s() const { return double(std::clock() - cpu) / CLOCKS_PER_SEC; }
};

struct Baseline {
  double wall = 0.0, cpu = 0.0, energy = 0.0;
  int factorisations = 0;
};

// Greedy rounding by re-factoring: the unknowns are [xc, w] (w = the free integer unknowns
// after the seam constraints, x_i = P w); each batch fixes the free w nearest to integers.
Baseline refactoring_baseline(const TriMesh& m, const MatXd& dir, double h, double fan_weight) {
  Baseline out;
  const Timer t;
  VecXd theta(m.num_faces());
  for (int f = 0; f < m.num_faces(); ++f)
    theta(f) = std::atan2(dir.row(f).dot(m.B2.row(f)), dir.row(f).dot(m.B1.row(f)));
  const CombedCut cut = comb_and_cut(m, theta);
  const SeamlessLayout layout = build_seamless_layout(m, cut);
  VecXd weights = VecXd::Ones(m.num_faces());
  for (int f = 0; f < m.num_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      if (cut.singular(m.F(f, k))) weights(f) = fan_weight;
  const SeamlessSystem sys = assemble_seamless_system(m, cut, layout, h, weights);
  const MatXd P = integer_constraint_basis(layout.constraints, layout.num_integer);
  const SpMat Ps = P.sparseView();
  const SpMat Aw = sys.Ai * Ps;
  const int nc = layout.num_continuous, nw = static_cast<int>(P.cols());
  std::vector<char> fixed(nw, 0);
  VecXd w = VecXd::Zero(nw), xc;
  const int batch = std::max(1, (nw + 35) / 36);
  for (int left = nw;;) {
    std::vector<int> free_ids;
    for (int j = 0; j < nw; ++j)
      if (!fixed[j]) free_ids.push_back(j);
    std::vector<Triplet> tr;
    for (int k = 0; k < sys.Ac.outerSize(); ++k)
      for (SpMat::InnerIterator it(sys.Ac, k); it; ++it) tr.emplace_back(it.row(), it.col(), it.value());
    VecXd rhs = sys.b;
    for (int j = 0; j < nw; ++j)
      if (fixed[j]) rhs -= Aw.col(j) * w(j);
    for (size_t q = 0; q < free_ids.size(); ++q)
      for (SpMat::InnerIterator it(Aw, free_ids[q]); it; ++it)
        tr.emplace_back(it.row(), nc + static_cast<int>(q), it.value());
    SpMat A(sys.Ac.rows(), nc + static_cast<int>(free_ids.size()));
    A.setFromTriplets(tr.begin(), tr.end());
    const SpMat At = A.transpose();
    SpdSolver s;
    s.factor(At * A, "baseline");
    ++out.factorisations;
    const VecXd x = s.solve(At * rhs).col(0);
    xc = x.head(nc);
    for (size_t q = 0; q < free_ids.size(); ++q) w(free_ids[q]) = x(nc + static_cast<int>(q));
    if (left == 0) break;
    std::sort(free_ids.begin(), free_ids.end(), [&](int a, int b) {
      return std::abs(w(a) - std::round(w(a))) < std::abs(w(b) - std::round(w(b)));
    });
    for (int q = 0; q < batch && q < static_cast<int>(free_ids.size()); ++q) {
      w(free_ids[q]) = std::round(w(free_ids[q]));
      fixed[free_ids[q]] = 1;
      --left;
    }
  }
  out.wall = t.wall_s();
  out.cpu = t.cpu_s();
  const SeamlessSystem unit =
      assemble_seamless_system(m, cut, layout, h, VecXd::Ones(m.num_faces()));
  const VecXd r = unit.Ac * xc + unit.Ai * (P * w) - unit.b;
  out.energy = r.squaredNorm() / m.total_area();
  return out;
}

void run(const std::string& path, bool baseline, double cells_option) {
  const TriMesh m = read_mesh(path);
  const std::string stem = std::filesystem::path(path).stem().string();
  const std::string constraints =
      (std::filesystem::path(path).parent_path() / (stem + "_frame_constraints.txt")).string();
  std::vector<int> faces;
  std::vector<double> theta;
  double cells = m.num_faces() / 15.0;
  if (std::filesystem::exists(constraints)) {
    const FrameConstraints fc = read_face_constraints_text(constraints, m);
    faces = fc.faces;
    for (const Mat2& F : fc.frames) theta.push_back(decompose_frame(F).theta);
    cells = 2700;
  }
  if (cells_option > 0) cells = cells_option;
  const VecXd field = smooth_cross_field(m, faces, theta);
  MatXd dir(m.num_faces(), 3);
  for (int f = 0; f < m.num_faces(); ++f)
    dir.row(f) = m.to_world(f, Vec2(std::cos(field(f)), std::sin(field(f)))).normalized();
  const double h = edge_length_for_quad_count(m, cells);
  IntegerGridOptions o;
  o.allow_flips = true;
  Timer t;
  const IntegerGridMap map = integer_grid_map(m, dir, h, o);
  const double cpu = t.cpu_s();
  std::printf("%-16s faces %7d  singular %4zu  integer %5d  continuous %7d  cells %6.0f\n",
              stem.c_str(), m.num_faces(), map.singular_vertices.size(),
              map.num_integer_variables, map.num_continuous_variables, cells);
  std::printf("%-16s integer_grid_map: wall %.3f s (cut %.3f, factor %.3f, rounding %.3f), "
              "cpu %.3f s, stiffening rounds %d, flipped %zu, energy %.4f, max distortion %.2f\n",
              "", map.timings.total, map.timings.cut, map.timings.factor, map.timings.rounding,
              cpu, map.stiffening_rounds, map.flipped_faces.size(), map.energy,
              map.max_distortion);
  if (!baseline) return;
  o.stiffening_rounds = 0;
  t = Timer();
  const IntegerGridMap once = integer_grid_map(m, dir, h, o);
  const double once_wall = t.wall_s(), once_cpu = t.cpu_s();
  const Baseline b = refactoring_baseline(m, dir, h, o.singular_fan_weight);
  std::printf("%-16s one rounded map: factored once %.3f s wall / %.3f s cpu, energy %.4f; "
              "re-factoring %d times %.3f s wall / %.3f s cpu, energy %.4f; ratio (cpu) %.1fx\n",
              "", once_wall, once_cpu, once.energy, b.factorisations, b.wall, b.cpu, b.energy,
              b.cpu / std::max(once_cpu, 1e-9));
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> meshes;
  bool baseline = true;
  double cells = 0.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--no-baseline")
      baseline = false;
    else if (a == "--cells" && i + 1 < argc)
      cells = std::atof(argv[++i]);
    else
      meshes.push_back(a);
  }
  if (meshes.empty()) meshes.push_back(std::string(FRAMEFIELD_SOURCE_DIR) + "/meshes/bumpy_cube.off");
  try {
    for (const auto& p : meshes) run(p, baseline, cells);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_param: %s\n", e.what());
    return 1;
  }
  return 0;
}
