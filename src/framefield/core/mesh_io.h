#pragma once
/// \file mesh_io.h
/// Reading and writing triangle meshes: OFF (ASCII and binary), OBJ and PLY (ASCII,
/// binary little endian, binary big endian), with validation (DESIGN §4).
///
/// Two levels:
/// * read_mesh_data() parses a file into raw arrays. It refuses what it cannot parse
///   (a bad header, a bad number, a truncated file, a count that exceeds the data, an
///   index out of range) but keeps NaN coordinates, unused vertices, degenerate faces
///   and bad topology, so a caller can inspect them.
/// * read_mesh() parses, validates and performs the documented safe repairs, and returns
///   a TriMesh plus a MeshReport of what was changed.
///
/// Every message starts with the file name and names the line (text formats) or the
/// element index (binary formats) and the field that is wrong.

#include <string>
#include <vector>

#include "framefield/core/tri_mesh.h"

namespace framefield {

/// What to do with faces that have more than three vertices.
enum class PolygonMode {
  /// Split into triangles (polygon_triangulation.h): a fan from the first corner when the
  /// polygon is convex in its best-fit plane (Newell normal), else ear clipping of the
  /// polygon projected to that plane, in near-linear time. Refused with an IoError naming
  /// the file, the face (and line) and the reason: zero area in that plane, two edges
  /// that cross there (naming them by their corners), an overlap that leaves no ear, or
  /// more than kMaxPolygonCorners (100000) corners.
  triangulate,
  /// Refuse the file with an IoError naming the first such face and its vertex count.
  refuse,
};

/// What read_mesh() does when the faces form several edge-connected components.
enum class ComponentMode {
  /// Throw InvalidInput naming the number of components and their sizes in faces.
  refuse,
  /// Keep only the component with the most faces (the first one in file order on a tie);
  /// the others are dropped and counted in MeshReport. Their vertices become unused and
  /// are removed.
  keep_largest,
  /// Keep every component.
  keep_all,
};

/// Options of read_mesh_data() and read_mesh().
struct MeshReadOptions {
  PolygonMode polygons = PolygonMode::triangulate;   ///< faces with > 3 vertices
  ComponentMode components = ComponentMode::refuse;  ///< several components (read_mesh only)
  /// read_mesh only. true: vertices referenced by no face are removed (a safe repair: no
  /// face changes; vertex ids are compacted in file order, see MeshReport::vertex_source).
  /// false: the first unused vertex is refused with InvalidInput.
  bool remove_unused_vertices = true;

  /// Checks that `polygons` and `components` hold values of their enums (read_mesh_data
  /// and read_mesh call it at entry). \throw InvalidOption naming the field.
  void validate() const;
};

/// Raw mesh arrays as read from a file, before validation.
struct MeshData {
  MatXd V;    ///< #V x 3 positions
  MatXi F;    ///< #F x 3 triangles (polygons already split, see face_source)
  MatXd TC;   ///< #TC x 2 texture coordinates (OBJ `vt`, PLY `u v` / `s t`, OFF `ST`), may be empty
  MatXi FTC;  ///< #F x 3 texture coordinate ids per corner, empty if not every face has them
  /// The file's faces as given: corner vertex ids in file order, one entry per file face.
  std::vector<std::vector<int>> polygons;
  /// Texture coordinate id per corner of each file face; empty for a face without them.
  std::vector<std::vector<int>> polygon_tc;
  /// #N x 3 normals: OBJ `vn`, or one per vertex (PLY `nx ny nz`, OFF `N`); may be empty.
  MatXd N;
  /// Normal id per corner of each file face (OBJ `v/t/n`, `v//n`; the vertex id for
  /// per-vertex normals); empty for a face without them, or all empty.
  std::vector<std::vector<int>> polygon_n;
  /// #V x 3 (RGB) or #V x 4 (RGBA) per-vertex colours in [0, 1], empty unless every vertex
  /// has one: OBJ `v x y z r g b` (as written), PLY `red green blue [alpha]` (integer types
  /// divided by their maximum, 255 for uchar; float types as they are), OFF `COFF`
  /// (integers divided by 255, floats as they are).
  MatXd VC;
  VecXi face_source;           ///< #F index of the face in the file that each triangle comes from
  int num_file_faces = 0;      ///< faces (polygons) in the file
  int num_polygons_split = 0;  ///< file faces with more than three vertices that were split
  std::string format;  ///< "OFF", "OFF binary", "OBJ", "PLY ascii", "PLY binary_little_endian", ...
};

/// What read_mesh() found and repaired.
struct MeshReport {
  std::string format;                   ///< as MeshData::format
  int num_file_vertices = 0;            ///< vertices in the file
  int num_file_faces = 0;               ///< faces (polygons) in the file
  int num_polygons_split = 0;           ///< file faces with more than three vertices, triangulated
  int num_unused_vertices_removed = 0;  ///< vertices referenced by no face in the file, removed
  int num_components = 0;               ///< edge-connected components in the file
  std::vector<int> component_sizes;     ///< triangles of each component, by first triangle
  int num_components_dropped = 0;       ///< removed by ComponentMode::keep_largest
  int num_faces_dropped = 0;            ///< triangles of the dropped components
  int num_vertices_dropped = 0;         ///< vertices used only by the dropped components
  VecXi vertex_source;                  ///< #V (of the result) index of each vertex in the file
  VecXi face_source;  ///< #F (of the result) index of the file face each triangle comes from
};

/// Reads OFF, OBJ or PLY (chosen by the extension, case-insensitive) into raw arrays.
/// OBJ: `v` (with `r g b` colours after x y z when there are six numbers; a fourth
/// number alone, the weight, is ignored), `vt`, `vn`, `f` with `v`, `v/t`, `v/t/n`, `v//n`
/// corners, negative (relative) indices, `#` comments and `\` line continuation (an index
/// must refer to an element defined earlier in the file, as the format requires); `l`,
/// `p`, groups, materials and unknown statements are ignored.
/// OFF: `OFF` with the optional `ST`, `C`, `N` prefixes (vertex lines x y z [nx ny nz]
/// [r g b [a]] [s t]; `N` gives per-vertex normals, `C` colours, `ST` texture
/// coordinates), comments, and the binary variant `OFF BINARY` (32-bit big-endian); the
/// `4OFF` and `nOFF` variants are refused by name.
/// PLY: ASCII and binary (both endiannesses); `vertex` with `x y z` of any numeric type
/// and optional `u v` / `s t` / `texture_u texture_v`, `nx ny nz`, `red green blue
/// [alpha]`; `face` with a list property `vertex_indices` or `vertex_index` of any count
/// and index type; other properties and elements are skipped.
/// Memory grows with the data actually present: counts in a header are never trusted for
/// allocation.
/// \throw IoError if the file cannot be opened or parsed, is truncated, has a count that
///   exceeds the data, an index out of range, a face with fewer than three vertices, or
///   (PolygonMode::refuse) a face with more than three. The message names the file and
///   the line or element index and the field; InvalidOption (MeshReadOptions::validate).
MeshData read_mesh_data(const std::string& path, const MeshReadOptions& options = {});

/// Reads, validates and repairs a mesh.
///
/// Refused, with a message naming the file and the first offending vertex or face (in
/// file numbering, with its line for text formats): non-finite coordinates (checked for
/// every vertex, used or not), a face that repeats a vertex, a zero-area face (threshold
/// of make_tri_mesh), and everything else make_tri_mesh() checks (non-manifold edges,
/// inconsistent orientation, non-manifold vertices). Several components are refused
/// unless options.components says otherwise. Unused vertices are removed (see
/// MeshReadOptions::remove_unused_vertices) and counted in `report`.
/// Texture coordinates are not part of TriMesh; use read_mesh_data() for them.
/// \param report if not null, receives what was read and repaired.
/// \throw IoError (as read_mesh_data), InvalidInput for the validation failures above.
TriMesh read_mesh(const std::string& path, const MeshReadOptions& options = {},
                  MeshReport* report = nullptr);

/// Writes a triangle mesh as OBJ, with texture coordinates when TC is not empty
/// (one `vt` per vertex, same indexing as V) and an optional `mtllib` line.
/// The file is written to a temporary name and renamed, so it is never half-written.
/// F may have any number of columns >= 3 (quads for framequad).
/// \throw IoError if the file cannot be written; InvalidInput if V is not #V x 2 or
///   #V x 3 or F refers to a vertex out of range.
void write_obj(const std::string& path, const MatXd& V, const MatXi& F, const MatXd& TC = MatXd(),
               const std::string& mtllib = "", const std::string& material = "");

/// Writes an ASCII OFF file (17 significant digits, so doubles round-trip exactly).
/// F may have any number of columns >= 3. Written via a temporary file and a rename.
/// \throw IoError if the file cannot be written; InvalidInput as write_obj.
void write_off(const std::string& path, const MatXd& V, const MatXi& F);

/// Writes a binary little-endian PLY file: `vertex` with `double x y z` (and `double u v`
/// when TC is #V x 2), `face` with `list uchar int vertex_indices`. Doubles round-trip
/// exactly. F may have 3 to 255 columns. Written via a temporary file and a rename.
/// \throw IoError if the file cannot be written; InvalidInput as write_obj, or if TC is
///   neither empty nor #V x 2.
void write_ply(const std::string& path, const MatXd& V, const MatXi& F, const MatXd& TC = MatXd());

}  // namespace framefield
