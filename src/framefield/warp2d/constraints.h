#pragma once
/// \file constraints.h
/// The 2D constraints file (JSON, "version": 1) of framewarp and frameview, and
/// the assignment of its items to the faces of an image mesh (DESIGN §4). Which file
/// does what, and how errors are located: docs/constraints.md.
///
/// Coordinates are pixels: x right, y down, origin at the top-left corner of the
/// image; the image is the rectangle [0, width] x [0, height]. Angles are measured
/// from +x towards +y (clockwise on screen); R(a) = [[cos a, -sin a], [sin a, cos a]].
///
/// File format:
/// \code
/// { "version": 1,
///   "border": "fixed",                     // optional: "fixed" (default), "identity" or "free"
///   "pins": [[x, y], ...],                 // optional: source points that stay in place
///   "constraints": [
///     { "point": [x, y], "radius": r,      "scale": [sx, sy], "angle_deg": a, "shear": s },
///     { "polygon": [[x, y], ...],          "stretch": [[a, b], [c, d]] },
///     { "stroke": [[x, y], ...], "width": w, "scale": [2, 1], "scale_end": [1, 1] },
///     { "polygon": [[x, y], ...],          "frame": [[vx, vy], [wx, wy]], "pins": [[x, y]] } ] }
/// \endcode
/// * *where* (exactly one): `point` + `radius` (a disk), `polygon` (>= 3 vertices,
///   simple, either orientation; a last vertex equal to the first is dropped), or
///   `stroke` (>= 2 points, no repeated consecutive point) + `width`.
/// * *what* (exactly one): `stretch` S, the local linear map from source to output,
///   row-major; or `scale` [sx, sy] (> 0) with optional `angle_deg` and `shear`:
///   S = R(angle) [[sx, shear], [0, sy]] R(angle)^T; or `frame`, the two frame
///   vectors v and w, i.e. the *columns* of the frame matrix, with frame = S^-1
///   (DESIGN §3: the deformation maps the frame to a unit cross). `stretch`
///   and `frame` must have a positive determinant.
/// * For a stroke, S is expressed in the stroke's tangent frame (x = along the
///   stroke, y = across) and rotated with the local tangent, so `"scale": [2, 1]`
///   stretches along the stroke. Optional `scale_end` (strokes with `scale` only):
///   the scale reached at the stroke's end, [sx, sy] interpolated linearly in arc
///   length (angle and shear stay).
/// * Every defining point (disk centre, polygon vertex, stroke point, pin) must lie
///   in the image rectangle (borders included). A disk whose circle crosses the
///   border and a stroke whose width crosses it are clipped to the image.
/// * Pins: top-level `pins` and per-item `pins` are merged (top-level first, then
///   items in order) and exact duplicates are dropped. Two pins that both lie in one
///   item's region contradict if that item's stretch changes their distance by more
///   than 1% (for a stroke, S is the mean of its values at the two pins).
/// * `border`: `fixed` keeps every image-border vertex exactly in place (hard pins)
///   and the border faces' shape, so the output has the source's frame; `identity`
///   keeps the border faces' shape (S = I) but lets them move; `free` uses only the
///   items (the paper's setting). Items win over the border where they overlap it.
/// * Overlapping items: where regions overlap, the later item wins.
/// * Limits (what the solve can represent, and sizes that keep every check
///   near-linear): the singular values of every stretch and frame (for a stroke
///   with `scale_end`, along the whole stroke) in [kMinStretch, kMaxStretch] and
///   their ratio at most kMaxStretchCondition; scale factors in that range too;
///   |shear| <= kMaxStretch, |angle_deg| <= kMaxAngleDeg; at most kMaxItems items,
///   kMaxItemPoints points per polygon or stroke, kMaxPins distinct pins, and
///   outlines (constraint_outlines()) of at most kMaxOutlinePoints points in all
///   with at most kMaxOutlineCrossings crossings (within a stroke's curve, and
///   between the outlines of different items), at most kMaxOutlinePairs pairs of
///   nearby outline edges. A radius or width larger
///   than the image needs is accepted (the region is clipped to the image).
/// * Unknown keys are errors everywhere.

#include <cstddef>
#include <string>
#include <vector>

#include "framefield/core/tri_mesh.h"

namespace framefield {

/// Bounds of the constraints file (see the file format above).
constexpr double kMinStretch = 1e-6;              ///< smallest singular value of a stretch
constexpr double kMaxStretch = 1e6;               ///< largest singular value of a stretch
constexpr double kMaxStretchCondition = 1e6;      ///< largest ratio of a stretch's singular values
constexpr double kMaxAngleDeg = 1e6;              ///< largest |angle_deg|
constexpr std::size_t kMaxItems = 1024;           ///< items in "constraints"
constexpr std::size_t kMaxItemPoints = 4096;      ///< points of one polygon or stroke
constexpr std::size_t kMaxOutlinePoints = 16384;  ///< outline points of all items
/// A stroke's outline is made from its polyline simplified to this many pixels
/// (Douglas-Peucker), so dense strokes stay cheap; the stretch follows the
/// original polyline.
constexpr double kStrokeSimplification = 0.25;
constexpr std::size_t kMaxOutlineCrossings = 16384;  ///< crossings of outline edges
constexpr std::size_t kMaxOutlinePairs = 1u << 22;   ///< nearby outline edge pairs
constexpr std::size_t kMaxPins = 1024;               ///< distinct pins in all

/// Where a constraint applies.
struct ConstraintRegion {
  enum class Kind { disk, polygon, stroke };
  Kind kind = Kind::disk;
  std::vector<Vec2> points;  ///< disk: one centre; polygon: vertices; stroke: polyline
  double radius = 0.0;       ///< disk radius (pixels)
  double width = 0.0;        ///< stroke width (pixels); the region is within width / 2
};

/// What a constraint asks for, in the form the file gave it. The fields of that
/// form are authoritative (constraints_to_json writes them); `stretch` is also
/// filled by parse_constraints for the other forms (S at the stroke's start).
struct ConstraintItem {
  enum class Form { stretch, scale, frame };
  ConstraintRegion where;
  Form form = Form::stretch;
  Mat2 stretch = Mat2::Identity();  ///< S (form stretch; the derived S for the others)
  Mat2 frame = Mat2::Identity();    ///< form frame: columns are the frame vectors, S = frame^-1
  Vec2 scale = Vec2(1.0, 1.0);      ///< form scale: [sx, sy]
  double angle_deg = 0.0;           ///< form scale: rotation of the scale axes
  double shear = 0.0;               ///< form scale: the upper off-diagonal entry
  bool has_scale_end = false;       ///< form scale on a stroke: scale at the stroke's end
  Vec2 scale_end = Vec2(1.0, 1.0);
  std::vector<Vec2> pins;  ///< source points that stay in place (this item's "pins")
};

/// A parsed and validated constraints file.
struct ConstraintSet {
  enum class Border { fixed, identity, free };
  std::vector<ConstraintItem> items;
  Border border = Border::fixed;  ///< the default of the file format
  std::vector<Vec2> pins;  ///< all pins: top-level "pins" first, then every item's, deduplicated
  std::string source;      ///< file name used in messages
};

/// S = R(angle) [[sx, shear], [0, sy]] R(angle)^T.
Mat2 stretch_from_scale(const Vec2& scale, double angle_deg, double shear);

/// The stretch of an item at arc-length fraction `t` in [0, 1] along a stroke
/// (in the stroke's tangent frame); for other regions and forms `t` is ignored.
Mat2 item_stretch(const ConstraintItem& item, double t = 0.0);

/// Parses and validates a constraints document for an image of the given size.
/// \throw InvalidInput with a message `<source>: <field path>: <problem>`, e.g.
///   `constraints.json: constraints[2].scale[1]: must be > 0 (got -1)`: malformed
///   JSON (with line and column), missing or wrong "version", unknown key,
///   non-number, NaN or infinite value, scale <= 0, det(stretch) or det(frame) <= 0,
///   a value beyond the limits above, polygon with < 3 vertices or self-
///   intersecting, stroke with < 2 points, radius or width <= 0, none or several of
///   stretch/scale/frame, a point outside the image, contradicting pins; also a
///   non-positive image size. Near-linear in the size of the file (the pin check is
///   quadratic in the pins that share one region, at most kMaxPins).
ConstraintSet parse_constraints(const std::string& json_text, const std::string& source,
                                double image_width, double image_height);

/// Reads a file and parses it; `path` is the source named in messages.
/// \throw IoError if the file cannot be read; InvalidInput as parse_constraints.
ConstraintSet read_constraints(const std::string& path, double image_width, double image_height);

/// Serialises a constraint set in the file format (version 1, the "what" in the
/// item's form, numbers with full precision). Parsing the result gives the same
/// set, `pins` in the same order, provided `set.pins` holds every item's pins (as
/// parse_constraints makes it); top-level "pins" lists only the pins needed for that.
std::string constraints_to_json(const ConstraintSet& set);

/// Outlines to insert as constrained edges into the image triangulation, for every
/// item in order: closed polygons clipped to the image rectangle. A disk becomes a
/// regular polygon inscribed in its circle with enough vertices for a deviation of
/// at most 0.5 px (8 to 512 vertices); a polygon is itself; a stroke (its polyline
/// simplified to kStrokeSimplification) is the outline
/// of the union of its width/2 capsules (round caps and joins, the arcs polygonised
/// like disks): one or more loops (more if the stroke encloses holes).
/// \throw InvalidInput for a stroke whose outline exceeds the limits or cannot be
///   traced (parse_constraints refuses such files).
std::vector<std::vector<Vec2>> constraint_outlines(const ConstraintSet& set, double image_width,
                                                   double image_height);

/// The outlines of one item (the part of constraint_outlines() it contributes).
std::vector<std::vector<Vec2>> item_outlines(const ConstraintItem& item, double image_width,
                                             double image_height);

/// Per-face constraints on an image mesh (z = 0, pixel coordinates).
struct FaceStretch {
  std::vector<int> faces;       ///< constrained faces, ascending
  std::vector<Mat2> stretch;    ///< requested S per constrained face, image coordinates
  std::vector<int> item;        ///< item index per constrained face, -1 for the kept border
  std::vector<int> pin_vertex;  ///< vertex of every pin of `set.pins`, same order
  /// Border::fixed: every vertex on the image border, ascending (empty otherwise).
  std::vector<int> border_vertices;
};

/// A face belongs to an item if its centroid lies inside the item's outlines
/// (item_outlines(), so a mesh built on those outlines has no face straddling a
/// region border); later items win. A stroke face gets the
/// item's S (at the arc-length fraction of the centroid's projection on the nearest
/// stroke segment) rotated by that segment's tangent angle a: R(a) S R(a)^T.
/// With Border::identity and Border::fixed the faces that have a vertex on the
/// image border get S = I (item -1) unless an item covers them; Border::fixed also
/// lists the border vertices. Each pin is matched to the nearest mesh vertex.
/// Membership tests use a WindingIndex (region_geometry.h): near-linear.
/// \throw InvalidInput for a non-positive image size, a mesh without vertices, or a
///   pin with no vertex within 0.5 px.
FaceStretch assign_constraints(const TriMesh& mesh, const ConstraintSet& set, double image_width,
                               double image_height);

}  // namespace framefield
