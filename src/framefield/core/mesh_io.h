#pragma once
/// \file mesh_io.h
/// Reading and writing triangle meshes (OFF, OBJ).

#include <string>

#include "framefield/core/tri_mesh.h"

namespace framefield {

/// Raw mesh arrays as read from a file, before validation.
struct MeshData {
  MatXd V;    ///< #V x 3 positions
  MatXi F;    ///< #F x 3 triangles
  MatXd TC;   ///< #TC x 2 texture coordinates (OBJ `vt`), may be empty
  MatXi FTC;  ///< #F x 3 texture coordinate ids per corner, empty if none
};

/// Reads OFF or OBJ (chosen by extension). Polygons are split into fans.
/// \throw IoError if the file cannot be opened or parsed; the message names the
///   file and the line.
MeshData read_mesh_data(const std::string& path);

/// Reads and validates a mesh (see make_tri_mesh).
/// \throw IoError, InvalidInput
TriMesh read_mesh(const std::string& path);

/// Writes a triangle mesh as OBJ, with texture coordinates when TC is not empty
/// (one `vt` per vertex, same indexing as V) and an optional `mtllib` line.
/// The file is written to a temporary name and renamed, so it is never half-written.
/// \throw IoError
void write_obj(const std::string& path, const MatXd& V, const MatXi& F, const MatXd& TC = MatXd(),
               const std::string& mtllib = "", const std::string& material = "");

}  // namespace framefield
