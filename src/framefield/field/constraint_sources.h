#pragma once
/// \file constraint_sources.h
/// Where frame constraints come from (DESIGN §4): files (the reference text format
/// and versioned JSON), principal curvature (paper Fig. 11), the Jacobian of an
/// existing UV map (paper Fig. 12) and constraint quads (paper §8).
///
/// Every source returns FrameConstraints: frames in the bases of their faces
/// (columns = the two frame vectors in TriMesh::B1, B2 coordinates), det > 0,
/// faces in increasing order unless the file gives another order.

#include <array>
#include <string>
#include <vector>

#include "framefield/core/tri_mesh.h"
#include "framefield/field/curvature_field.h"
#include "framefield/field/frame_field_interpolation.h"

namespace framefield {

/// Reads the reference text format: one constrained face per line,
/// `face_id v1x v1y v1z v2x v2y v2z` (0-based face, two world-space vectors).
/// Blank lines and lines starting with `#` are skipped. Vectors are projected onto
/// the face's tangent plane; if the projected pair has det < 0 the second vector is
/// negated (the cross and tensor parts do not change, Lemma 3.1).
/// \throw IoError if the file cannot be opened or a line cannot be parsed (missing or
///   extra field, not a number); InvalidInput for a face id out of range, a non-finite
///   value, zero or parallel (projected) vectors, or a face listed twice. Every message
///   names the file, the line and the field (`face`, `v1x`, ...).
FrameConstraints read_face_constraints_text(const std::string& path, const TriMesh& mesh);

/// Parses the JSON form
/// `{"version": 1, "faces": [{"face": id, "u": [x, y, z], "v": [x, y, z]}, ...],
///   "quads": [{"corners": [[x, y, z], [x, y, z], [x, y, z], [x, y, z]]}, ...]}`
/// (world-space vectors, handled as in read_face_constraints_text). Either list may be
/// left out. Quads constrain the faces they cover (quad_constraints) unless a `faces`
/// item names the face.
/// \param name names the input in error messages (a file name, say).
/// \throw InvalidInput on malformed JSON (core/json_error.h: line, column and the field
///   being read), a missing/unsupported version, an unknown or mistyped field, an id out
///   of range, a non-finite value, parallel vectors, a repeated face or a degenerate quad.
///   Messages name the input, `faces[i]` or `quads[i]`, and the field.
FrameConstraints parse_face_constraints_json(const std::string& text, const TriMesh& mesh,
                                             const std::string& name = "json");

/// Reads a JSON constraint file (see parse_face_constraints_json).
/// \throw IoError, InvalidInput
FrameConstraints read_face_constraints_json(const std::string& path, const TriMesh& mesh);

/// Writes constraints as JSON version 1 (world-space vectors, one face per item).
/// \throw InvalidInput on bad face ids or sizes; IoError if the file cannot be written.
void write_face_constraints_json(const std::string& path, const TriMesh& mesh,
                                 const FrameConstraints& constraints);

// face_curvature, curvature_constraints and curvature_frame_field: see curvature_field.h.

/// UV-Jacobian constraints (paper Fig. 12): frame = (dp/du, dp/dv) * scale on every
/// face whose three corners are off seams, for a UV map given per corner (OBJ `vt`,
/// MeshData::TC / FTC with the mesh's face order). A vertex is on a seam when its
/// corners do not all carry the same (u, v). Faces with a degenerate UV triangle are
/// skipped; on mirrored UV triangles (det < 0) the second vector is negated.
/// \param TC #TC x 2 texture coordinates; \param FTC #F x 3 texture ids per corner.
/// \param scale uv length of one cell (> 0).
/// \throw InvalidInput on wrong shapes, ids out of range, non-finite TC, scale <= 0.
FrameConstraints uv_jacobian_constraints(const TriMesh& mesh, const MatXd& TC, const MatXi& FTC,
                                         double scale = 1.0);

/// A constraint quad (paper §8): four corner points in 3D, in order around the quad.
/// P(s, t) = (1-s)(1-t) q0 + s(1-t) q1 + s t q2 + (1-s) t q3, s, t in [0, 1].
struct ConstraintQuad {
  std::array<Vec3, 4> corners;
};

struct QuadConstraintOptions {
  /// A face is covered when its centroid's closest point P(s, t) has s, t in [0, 1],
  /// lies within max_distance * (quad diagonal) of the centroid, and the face normal
  /// agrees with the quad normal there (dot > min_normal_dot).
  double max_distance = 0.25;  ///< finite and > 0
  double min_normal_dot = 0.0;  ///< in [-1, 1)

  /// Checks the ranges above (quad_constraints calls it at entry).
  /// \throw InvalidOption naming the first field out of range.
  void validate() const;
};

/// Constraint-quad constraints (paper §8): for each face whose centroid projects
/// into a quad, the bilinear coordinates (s, t) of the projection, and the frame
/// vectors dP/ds = (1-t)(q1-q0) + t(q2-q3) and dP/dt = (1-s)(q3-q0) + s(q2-q1)
/// (bilinear interpolation of the opposite edge pairs) projected onto the face.
/// Where several quads cover a face, the closest one wins.
/// \throw InvalidInput on a non-finite corner, a degenerate quad (index named), or
///   options out of range.
FrameConstraints quad_constraints(const TriMesh& mesh, const std::vector<ConstraintQuad>& quads,
                                  const QuadConstraintOptions& options = {});

}  // namespace framefield
