#pragma once
/// \file mesh_mode.h
/// framewarp on a planar mesh (OBJ/OFF/PLY input): reads the mesh and the
/// constraints (mesh units, y up), solves with warp2d/mesh_warp.h and writes the
/// moved mesh in the format of -o's extension, optionally --stats, --edges, --hatch and the
/// textured picture (--texture --render, warp2d/mesh_texture.h).

#include <cstdint>
#include <string>

#include "framefield/warp2d/frame_warp.h"

namespace framefield::app {

struct MeshRun {
  std::string input, constraints, output, stats, edges;
  std::string hatch;  ///< --hatch FILE: the field over the mesh (FILE) and the warped mesh (FILE_warped)
  std::string texture, render;  ///< --texture image and --render picture (both or neither)
  std::int64_t max_pixels = 0;  ///< --max-pixels: the texture and the rendered picture
  WarpOptions options;
  bool quiet = false, verbose = false;
  bool refine = false;  ///< --refine: solve on a refined copy (MeshSolve::refined)
};

/// Runs one mesh warp and returns the exit code (0); throws what the library throws
/// (main_guarded maps it). Every output's name is checked before the solve.
int run_mesh(const MeshRun& run);

}  // namespace framefield::app
