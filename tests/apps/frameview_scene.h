#pragma once
// The scene that frameview's live tests (frameview_live_test.cpp) and its benchmark
// (bench/viewer/bench_viewer.cpp) set up: one point constraint of form scale.

#include <string>

#include "framefield/warp2d/constraints.h"

namespace framefield::test {

/// A constraint set with one disk of centre (x, y) and radius r (image pixels) asking
/// for the scale (sx, sy) at angle 0, no shear; `source` names the set in messages.
inline ConstraintSet point_scene(double x, double y, double r, double sx, double sy,
                                 const std::string& source = "live") {
  ConstraintSet set;
  set.source = source;
  ConstraintItem item;
  item.where.points = {Vec2(x, y)};
  item.where.radius = r;
  item.form = ConstraintItem::Form::scale;
  item.scale = Vec2(sx, sy);
  item.stretch = stretch_from_scale(item.scale, 0.0, 0.0);
  set.items.push_back(item);
  return set;
}

}  // namespace framefield::test
