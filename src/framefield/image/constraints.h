#pragma once
/// \file constraints.h
/// The 2D constraints file (JSON, "version": 1) of framewarp and frameview, and
/// the assignment of its items to the faces of an image mesh.
///
/// Coordinates are pixels: x right, y down, origin at the top-left corner.
/// Angles are measured from +x towards +y (clockwise on screen).

#include <string>
#include <vector>

#include "framefield/core/tri_mesh.h"

namespace framefield {

/// Where a constraint applies.
struct ConstraintRegion {
  enum class Kind { disk, polygon, stroke };
  Kind kind = Kind::disk;
  std::vector<Vec2> points;  ///< disk: one centre; polygon: vertices; stroke: polyline
  double radius = 0.0;       ///< disk radius (pixels)
  double width = 0.0;        ///< stroke width (pixels)
};

/// What a constraint asks for: the local linear map S from source to output.
/// For strokes S is given relative to the stroke's tangent (x = along the stroke)
/// and rotated with it; `stretch_end`, if set, is reached at the stroke's end
/// (linear interpolation of the scale parameters along the arc length).
struct ConstraintItem {
  ConstraintRegion where;
  Mat2 stretch = Mat2::Identity();
  bool has_stretch_end = false;
  Mat2 stretch_end = Mat2::Identity();
  std::vector<Vec2> pins;  ///< source points that stay in place
};

/// A parsed and validated constraints file.
struct ConstraintSet {
  enum class Border { identity, free };
  std::vector<ConstraintItem> items;
  Border border = Border::identity;
  std::vector<Vec2> pins;  ///< all pins: top-level "pins" and every item's pins
  std::string source;      ///< file name used in messages
};

/// Parses and validates a constraints document for an image of the given size.
/// \throw InvalidInput naming `source`, the item index and the field (malformed
///   JSON, unknown key, wrong version, NaN, zero/negative scale, det <= 0,
///   empty or self-intersecting polygon, item outside the image, contradicting pins).
ConstraintSet parse_constraints(const std::string& json_text, const std::string& source,
                                double image_width, double image_height);

/// Reads a file and parses it. \throw IoError, InvalidInput
ConstraintSet read_constraints(const std::string& path, double image_width, double image_height);

/// Serialises a constraint set in the file format (version 1).
std::string constraints_to_json(const ConstraintSet& set);

/// Outlines to insert as constrained edges into the image triangulation: closed
/// polygons (disks as regular polygons, strokes as their offset outline, clipped
/// to the image rectangle).
std::vector<std::vector<Vec2>> constraint_outlines(const ConstraintSet& set, double image_width,
                                                   double image_height);

/// Per-face constraints on an image mesh (z = 0, pixel coordinates).
struct FaceStretch {
  std::vector<int> faces;       ///< constrained faces
  std::vector<Mat2> stretch;    ///< requested S per constrained face, image coordinates
  std::vector<int> item;        ///< item index per constrained face, -1 for the kept border
  std::vector<int> pin_vertex;  ///< vertex of every pin of `set.pins`, same order
};

/// Faces whose centroid lies in an item's region get its stretch (later items win);
/// with Border::identity the faces touching the image border get S = I unless an
/// item covers them. Pins are matched to the nearest mesh vertex.
/// \throw InvalidInput if a pin has no vertex within 0.5 px.
FaceStretch assign_constraints(const TriMesh& mesh, const ConstraintSet& set, double image_width,
                               double image_height);

}  // namespace framefield
