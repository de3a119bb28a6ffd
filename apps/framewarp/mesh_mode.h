#pragma once
/// \file mesh_mode.h
/// framewarp on a planar mesh (OBJ/OFF/PLY input): reads the mesh and the
/// constraints (mesh units, y up), solves with warp2d/mesh_warp.h and writes the
/// moved mesh in the format of -o's extension, optionally --stats and --edges.

#include <string>

#include "framefield/warp2d/frame_warp.h"

namespace framefield::app {

struct MeshRun {
  std::string input, constraints, output, stats, edges;
  WarpOptions options;
  bool quiet = false, verbose = false;
};

/// Runs one mesh warp and returns the exit code (0); throws what the library throws
/// (main_guarded maps it). Every output's name is checked before the solve.
int run_mesh(const MeshRun& run);

}  // namespace framefield::app
