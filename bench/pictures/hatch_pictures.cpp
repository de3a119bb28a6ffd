// Regenerates the cross-hatching pictures of the README (paper §4):
//
//   hatch_pictures [output_dir] [width]
//
// Defaults: docs/images of the source tree, 700 pixels. Writes
//   bumpy_cube_field.png     the field interpolated from meshes/bumpy_cube_frame_constraints.txt
//   bumpy_cube_deformed.png  the deformed mesh with its (near-)cross field
//   hand_field.png           the field interpolated from principal-curvature constraints
//   hand_deformed.png        the deformed hand with its (near-)cross field

#include <chrono>
#include <cstdio>
#include <exception>
#include <string>

#include "framefield/core/mesh_io.h"
#include "framefield/deform/frame_deformer.h"
#include "framefield/field/constraint_sources.h"
#include "framefield/field/frame_field_interpolation.h"
#include "framefield/render/deformed_hatch.h"
#include "framefield/render/hatch_render.h"
#include "framefield/imageio/png_io.h"

using namespace framefield;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

void picture(const std::string& path, const TriMesh& mesh, const FrameField& field,
             const HatchRenderOptions& options) {
  const auto t0 = Clock::now();
  write_png(path, render_hatched_mesh(mesh, field, options));
  std::printf("  %s (%.2f s)\n", path.c_str(), seconds_since(t0));
}

void pictures(const std::string& name, const TriMesh& mesh, const FrameConstraints& constraints,
              const std::string& dir, const HatchRenderOptions& options) {
  auto t0 = Clock::now();
  const FrameField field = interpolate_frame_field(mesh, constraints);
  std::printf("%s: %d faces, %zu constrained, interpolation %.2f s\n", name.c_str(),
              mesh.num_faces(), constraints.faces.size(), seconds_since(t0));
  picture(dir + "/" + name + "_field.png", mesh, field, options);

  t0 = Clock::now();
  const DeformResult result = deform_to_frame_field(mesh, field, {}, {});
  const MovedFrameField moved = move_frame_field(mesh, result.V, field);
  std::printf("  deformation: %d iterations, E_d %.4f, %d flipped, %.2f s\n", result.iterations,
              result.E_d, result.flipped_triangles, seconds_since(t0));
  picture(dir + "/" + name + "_deformed.png", moved.mesh, moved.frames, options);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string root = FRAMEFIELD_SOURCE_DIR;
    const std::string dir = argc > 1 ? argv[1] : root + "/docs/images";
    HatchRenderOptions options;
    options.width = argc > 2 ? std::stoi(argv[2]) : 700;

    const TriMesh cube = read_mesh(root + "/meshes/bumpy_cube.off");
    pictures("bumpy_cube", cube,
             read_face_constraints_text(root + "/meshes/bumpy_cube_frame_constraints.txt", cube),
             dir, options);

    const TriMesh hand = read_mesh(root + "/meshes/hand.off");
    pictures("hand", hand, curvature_constraints(hand), dir, options);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hatch_pictures: %s\n", e.what());
    return 1;
  }
}
