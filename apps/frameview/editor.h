#pragma once
/// \file editor.h
/// The constraints a person edits in frameview, in image pixels (x right, y down): the
/// handles of every item (centre, radius ring, the two frame arrows), hit-testing them,
/// dragging them, adding and removing items and pins, and undo / redo of whole edits.
/// It knows the constraints file's data (warp2d/constraints.h) and no algorithm.
///
/// Frame arrows of a point item in form `scale` (S = R(a) [[sx, shear], [0, sy]] R(a)^T):
/// the first arrow is c + r R(a) (sx, 0), the second c + r R(a) (shear, sy), i.e. the
/// images under S of the radius along the scale axes. Dragging the first sets the angle
/// and sx, dragging the second sets shear and sy (each scale stays >= kMinEditScale).
/// For form `stretch` the arrows are c + r S e_i and dragging sets column i of S; an
/// item of form `frame` becomes form `stretch` when an arrow is dragged.
///
/// Polygons and strokes are drawn as a draft (begin_draft, add_draft_point,
/// finish_draft) and their vertices are handles while the item is selected; a vertex
/// is only moved where the item stays valid in the file format (a polygon that would
/// cross itself, a stroke that would repeat a point, keeps the last valid place).

#include <string>
#include <vector>

#include "framefield/warp2d/constraints.h"

namespace framefield::view {

/// Smallest scale factor an arrow drag can set.
constexpr double kMinEditScale = 0.05;

/// What a point of the picture grabs.
struct Handle {
  enum class Kind { none, centre, ring, arrow_u, arrow_v, pin, vertex };
  Kind kind = Kind::none;
  int index = -1;   ///< item index (pin index into set.pins for Kind::pin)
  int vertex = -1;  ///< Kind::vertex: the index into the item's where.points
  bool operator==(const Handle& o) const {
    return kind == o.kind && index == o.index && vertex == o.vertex;
  }
};

class Editor {
 public:
  /// A new document for an image of the given size (pixels).
  void reset(const ConstraintSet& set, double width, double height);

  const ConstraintSet& set() const { return set_; }
  double width() const { return width_; }
  double height() const { return height_; }

  /// The selected item (-1: none) or pin (selected_pin(), -1: none).
  int selected() const { return selected_; }
  int selected_pin() const { return selected_pin_; }
  void select(int item);

  /// Where an item's handles are (image pixels). The centre of a polygon or stroke is
  /// the mean of its points; only point items have a ring and arrows.
  static Vec2 centre(const ConstraintItem& item);
  static Vec2 arrow_tip(const ConstraintItem& item, int axis);

  /// The handle within `tolerance` pixels of `p`, the nearest first (arrows, pins and
  /// the selected item's vertices before centres, centres before rings); Kind::none if
  /// there is none.
  Handle hit(const Vec2& p, double tolerance) const;

  /// Starts moving `handle` grabbed at `p` (selects its item).
  void begin_drag(const Handle& handle, const Vec2& p);
  /// Moves the grabbed handle to `p`; true if the set changed.
  bool drag_to(const Vec2& p);
  /// Ends the drag; true if the drag changed the set (then it is one undo step).
  bool end_drag();
  bool dragging() const { return drag_.kind != Handle::Kind::none; }

  /// Adds a point item (form scale, angle 0) and selects it; returns its index.
  int add_point(const Vec2& centre, double radius, const Vec2& scale);
  /// Adds a pin (top-level "pins") and returns its index in set().pins.
  int add_pin(const Vec2& p);
  /// Adds a polygon (>= 3 vertices) or a stroke (>= 2 points, `width` pixels) of form
  /// scale `scale` (angle 0) and selects it; returns its index. Points are clamped to
  /// the image. \throw InvalidInput (the set unchanged) if the file format refuses the
  /// item (too few points, a polygon crossing itself, a repeated stroke point, ...).
  int add_region(ConstraintRegion::Kind kind, const std::vector<Vec2>& points, double width,
                 const Vec2& scale);
  /// The message the file format gives for `item` alone on this image; empty if valid.
  std::string check_item(const ConstraintItem& item) const;

  /// Drafting a polygon or a stroke: the points placed so far (image pixels).
  void begin_draft(ConstraintRegion::Kind kind);
  bool drafting() const { return drafting_; }
  ConstraintRegion::Kind draft_kind() const { return draft_kind_; }
  const std::vector<Vec2>& draft() const { return draft_; }
  /// Adds a point (clamped to the image); a repeat of the last one is ignored.
  void add_draft_point(const Vec2& p);
  /// Removes the last point; false if there is none.
  bool remove_draft_point();
  /// Ends the draft as an item (add_region); the draft ends either way.
  /// \throw InvalidInput as add_region.
  int finish_draft(double width, const Vec2& scale);
  void cancel_draft() { drafting_ = false, draft_.clear(); }
  /// Replaces an item (its index must exist); with `commit` this ends one undo step
  /// (a slider sets the item while it moves, then commits once on release).
  void replace_item(int index, const ConstraintItem& item, bool commit = true);
  /// Ends an undo step for changes made by replace_item(.., false); false if none.
  bool commit();
  /// Sets the scale of an item in form scale (other forms become form scale with angle
  /// and shear 0); false if there is no such item.
  bool set_scale(int index, const Vec2& scale);
  void set_border(ConstraintSet::Border border);
  /// Removes the selected item or pin; false if nothing is selected.
  bool remove_selected();
  /// Duplicates the selected item, shifted by 5% of the image; false if none.
  bool duplicate_selected();

  /// Undo and redo whole edits; false if there is nothing to undo or redo.
  bool undo();
  bool redo();

 private:
  void checkpoint();
  Vec2 clamp(const Vec2& p) const;

  ConstraintSet set_;
  double width_ = 1.0, height_ = 1.0;
  int selected_ = -1, selected_pin_ = -1;
  Handle drag_;
  Vec2 drag_start_ = Vec2::Zero();
  ConstraintSet before_drag_;
  bool drag_changed_ = false;
  bool drafting_ = false;
  ConstraintRegion::Kind draft_kind_ = ConstraintRegion::Kind::polygon;
  std::vector<Vec2> draft_;
  std::vector<ConstraintSet> history_;
  size_t position_ = 0;  ///< history_[position_] is the current set
};

}  // namespace framefield::view
