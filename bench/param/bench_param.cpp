// Integer-grid parametrisation timings:
//
//   bench_param [mesh ...]
//
// Default: meshes/bumpy_cube.off with the cross part of its constraints
// (bumpy_cube_frame_constraints.txt), at about 2700 cells. Any other mesh gets its smoothest
// cross field (no constraint) at about #F / 15 cells. Prints faces, singularities, integer
// and continuous unknowns, the stage times of integer_grid_map, stiffening rounds and flips.

#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "framefield/core/frame.h"
#include "framefield/core/mesh_io.h"
#include "framefield/field/constraint_sources.h"
#include "framefield/field/frame_field_interpolation.h"
#include "framefield/param/integer_grid_map.h"

using namespace framefield;

namespace {

void run(const std::string& path) {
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
  const VecXd field = smooth_cross_field(m, faces, theta);
  MatXd dir(m.num_faces(), 3);
  for (int f = 0; f < m.num_faces(); ++f)
    dir.row(f) = m.to_world(f, Vec2(std::cos(field(f)), std::sin(field(f)))).normalized();
  IntegerGridOptions o;
  o.allow_flips = true;
  const IntegerGridMap map = integer_grid_map(m, dir, edge_length_for_quad_count(m, cells), o);
  std::printf("%-22s faces %7d  singular %4zu  integer %5d  continuous %7d  cells %6.0f\n",
              stem.c_str(), m.num_faces(), map.singular_vertices.size(),
              map.num_integer_variables, map.num_continuous_variables, cells);
  std::printf("%-22s cut %.3f s  factor %.3f s  rounding %.3f s  total %.3f s  rounds %d  "
              "flipped %zu  max distortion %.2f\n",
              "", map.timings.cut, map.timings.factor, map.timings.rounding, map.timings.total,
              map.stiffening_rounds, map.flipped_faces.size(), map.max_distortion);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> meshes;
  for (int i = 1; i < argc; ++i) meshes.push_back(argv[i]);
  if (meshes.empty()) meshes.push_back(std::string(FRAMEFIELD_SOURCE_DIR) + "/meshes/bumpy_cube.off");
  try {
    for (const auto& p : meshes) run(p);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_param: %s\n", e.what());
    return 1;
  }
  return 0;
}
