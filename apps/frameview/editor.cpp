#include "editor.h"

#include <algorithm>
#include <cmath>

#include "framefield/core/error.h"

namespace framefield::view {
namespace {

constexpr double kPi = 3.14159265358979323846;

Mat2 rotation(double angle_deg) {
  const double a = angle_deg * kPi / 180.0;
  Mat2 R;
  R << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  return R;
}

bool is_disk(const ConstraintItem& item) {
  return item.where.kind == ConstraintRegion::Kind::disk && !item.where.points.empty();
}

}  // namespace

void Editor::reset(const ConstraintSet& set, double width, double height) {
  set_ = set;
  width_ = width;
  height_ = height;
  selected_ = -1;
  selected_pin_ = -1;
  drag_ = {};
  history_.assign(1, set_);
  position_ = 0;
}

void Editor::select(int item) {
  selected_ = (item >= 0 && item < static_cast<int>(set_.items.size())) ? item : -1;
  selected_pin_ = -1;
}

Vec2 Editor::centre(const ConstraintItem& item) {
  Vec2 c = Vec2::Zero();
  for (const Vec2& p : item.where.points) c += p;
  return item.where.points.empty() ? c : Vec2(c / static_cast<double>(item.where.points.size()));
}

Vec2 Editor::arrow_tip(const ConstraintItem& item, int axis) {
  const Vec2 c = centre(item);
  const double r = item.where.radius;
  if (item.form == ConstraintItem::Form::scale) {
    const Vec2 local = axis == 0 ? Vec2(item.scale.x(), 0.0) : Vec2(item.shear, item.scale.y());
    return c + r * (rotation(item.angle_deg) * local);
  }
  const Mat2 S = item.form == ConstraintItem::Form::frame ? Mat2(item.frame.inverse()) : item.stretch;
  return c + r * S.col(axis);
}

Handle Editor::hit(const Vec2& p, double tolerance) const {
  Handle best;
  double best_d = tolerance;
  int best_rank = 99;
  // Lower rank wins at equal distance class: arrows and pins, then centres, then rings.
  const auto consider = [&](Handle::Kind kind, int index, double d, int rank, int vertex = -1) {
    if (d > tolerance) return;
    if (rank < best_rank || (rank == best_rank && d < best_d)) {
      best = {kind, index, vertex};
      best_d = d;
      best_rank = rank;
    }
  };
  for (int k = static_cast<int>(set_.pins.size()) - 1; k >= 0; --k)
    consider(Handle::Kind::pin, k, (set_.pins[k] - p).norm(), 0);
  for (int i = static_cast<int>(set_.items.size()) - 1; i >= 0; --i) {
    const ConstraintItem& item = set_.items[i];
    if (is_disk(item)) {
      consider(Handle::Kind::arrow_u, i, (arrow_tip(item, 0) - p).norm(), 0);
      consider(Handle::Kind::arrow_v, i, (arrow_tip(item, 1) - p).norm(), 0);
      consider(Handle::Kind::ring, i,
               std::abs((item.where.points[0] - p).norm() - item.where.radius), 2);
    }
    if (!item.where.points.empty())
      consider(Handle::Kind::centre, i, (centre(item) - p).norm(), 1);
    if (i == selected_ && !is_disk(item))
      for (int k = 0; k < static_cast<int>(item.where.points.size()); ++k)
        consider(Handle::Kind::vertex, i, (item.where.points[k] - p).norm(), 0, k);
  }
  return best;
}

Vec2 Editor::clamp(const Vec2& p) const {
  return Vec2(std::clamp(p.x(), 0.0, width_), std::clamp(p.y(), 0.0, height_));
}

void Editor::begin_drag(const Handle& handle, const Vec2& p) {
  drag_ = handle;
  drag_start_ = p;
  before_drag_ = set_;
  drag_changed_ = false;
  if (handle.kind == Handle::Kind::pin) {
    selected_ = -1;
    selected_pin_ = handle.index;
  } else if (handle.kind != Handle::Kind::none) {
    select(handle.index);
  }
}

bool Editor::drag_to(const Vec2& p) {
  if (!dragging()) return false;
  const ConstraintSet old = set_;
  if (drag_.kind == Handle::Kind::pin) {
    const Vec2 from = before_drag_.pins[drag_.index];
    const Vec2 to = clamp(from + (p - drag_start_));
    set_.pins[drag_.index] = to;
    // A pin listed by an item moves there too.
    for (size_t i = 0; i < set_.items.size(); ++i)
      for (size_t k = 0; k < set_.items[i].pins.size(); ++k)
        if (before_drag_.items[i].pins[k] == from) set_.items[i].pins[k] = to;
  } else {
    ConstraintItem& item = set_.items[drag_.index];
    const ConstraintItem& start = before_drag_.items[drag_.index];
    const Vec2 c = centre(start);
    switch (drag_.kind) {
      case Handle::Kind::centre: {
        // Move every defining point by the same offset, kept inside the image.
        Vec2 offset = p - drag_start_;
        for (const Vec2& q : start.where.points) offset = clamp(q + offset) - q;
        for (size_t k = 0; k < item.where.points.size(); ++k)
          item.where.points[k] = clamp(start.where.points[k] + offset);
        for (size_t k = 0; k < item.pins.size(); ++k) item.pins[k] = clamp(start.pins[k] + offset);
        break;
      }
      case Handle::Kind::vertex: {
        // Only to a place where the item stays valid (else the vertex stays put).
        ConstraintItem trial = item;
        trial.where.points[drag_.vertex] = clamp(start.where.points[drag_.vertex] + (p - drag_start_));
        if (check_item(trial).empty()) item = trial;
        break;
      }
      case Handle::Kind::ring:
        item.where.radius = std::max(2.0, (p - c).norm());
        break;
      case Handle::Kind::arrow_u:
      case Handle::Kind::arrow_v: {
        const int axis = drag_.kind == Handle::Kind::arrow_u ? 0 : 1;
        const Vec2 d = (p - c) / std::max(start.where.radius, 1e-9);
        if (start.form == ConstraintItem::Form::scale) {
          if (axis == 0) {
            item.angle_deg = std::atan2(d.y(), d.x()) * 180.0 / kPi;
            item.scale.x() = std::max(kMinEditScale, d.norm());
          } else {
            const Vec2 local = rotation(-start.angle_deg) * d;
            item.shear = local.x();
            item.scale.y() = std::max(kMinEditScale, local.y());
          }
          item.stretch = stretch_from_scale(item.scale, item.angle_deg, item.shear);
        } else {
          Mat2 S = start.form == ConstraintItem::Form::frame ? Mat2(start.frame.inverse())
                                                             : start.stretch;
          S.col(axis) = d;
          if (!(S.determinant() > 1e-6 * std::max(1.0, S.squaredNorm()))) break;  // keep det > 0
          item.form = ConstraintItem::Form::stretch;
          item.stretch = S;
        }
        break;
      }
      default:
        break;
    }
  }
  const bool changed = constraints_to_json(old) != constraints_to_json(set_);
  drag_changed_ = drag_changed_ || changed;
  return changed;
}

bool Editor::end_drag() {
  const bool changed = dragging() && drag_changed_;
  drag_ = {};
  if (changed) checkpoint();
  return changed;
}

int Editor::add_point(const Vec2& c, double radius, const Vec2& scale) {
  ConstraintItem item;
  item.where.kind = ConstraintRegion::Kind::disk;
  item.where.points = {clamp(c)};
  item.where.radius = std::max(2.0, radius);
  item.form = ConstraintItem::Form::scale;
  item.scale = scale;
  item.stretch = stretch_from_scale(scale, 0.0, 0.0);
  set_.items.push_back(item);
  select(static_cast<int>(set_.items.size()) - 1);
  checkpoint();
  return selected_;
}

int Editor::add_pin(const Vec2& p) {
  set_.pins.push_back(clamp(p));
  selected_ = -1;
  selected_pin_ = static_cast<int>(set_.pins.size()) - 1;
  checkpoint();
  return selected_pin_;
}

std::string Editor::check_item(const ConstraintItem& item) const {
  ConstraintSet alone;
  alone.items = {item};
  alone.pins = item.pins;
  try {
    parse_constraints(constraints_to_json(alone), "new item", width_, height_);
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return {};
}

int Editor::add_region(ConstraintRegion::Kind kind, const std::vector<Vec2>& points, double width,
                       const Vec2& scale) {
  ConstraintItem item;
  item.where.kind = kind;
  for (const Vec2& p : points) item.where.points.push_back(clamp(p));
  if (kind == ConstraintRegion::Kind::stroke) item.where.width = width;
  item.form = ConstraintItem::Form::scale;
  item.scale = scale;
  item.stretch = stretch_from_scale(scale, 0.0, 0.0);
  const std::string problem = check_item(item);
  if (!problem.empty()) throw InvalidInput(problem);
  set_.items.push_back(item);
  select(static_cast<int>(set_.items.size()) - 1);
  checkpoint();
  return selected_;
}

void Editor::begin_draft(ConstraintRegion::Kind kind) {
  drafting_ = true;
  draft_kind_ = kind;
  draft_.clear();
}

void Editor::add_draft_point(const Vec2& p) {
  if (!drafting_) return;
  const Vec2 q = clamp(p);
  if (draft_.empty() || draft_.back() != q) draft_.push_back(q);
}

bool Editor::remove_draft_point() {
  if (!drafting_ || draft_.empty()) return false;
  draft_.pop_back();
  return true;
}

int Editor::finish_draft(double width, const Vec2& scale) {
  const std::vector<Vec2> points = draft_;
  const ConstraintRegion::Kind kind = draft_kind_;
  cancel_draft();
  return add_region(kind, points, width, scale);
}

void Editor::replace_item(int index, const ConstraintItem& item, bool commit_now) {
  set_.items.at(static_cast<size_t>(index)) = item;
  if (commit_now) checkpoint();
}

bool Editor::commit() {
  if (constraints_to_json(history_[position_]) == constraints_to_json(set_)) return false;
  checkpoint();
  return true;
}

bool Editor::set_scale(int index, const Vec2& scale) {
  if (index < 0 || index >= static_cast<int>(set_.items.size())) return false;
  ConstraintItem& item = set_.items[index];
  if (item.form != ConstraintItem::Form::scale) {
    item.form = ConstraintItem::Form::scale;
    item.angle_deg = 0.0;
    item.shear = 0.0;
  }
  item.scale = scale;
  item.stretch = stretch_from_scale(item.scale, item.angle_deg, item.shear);
  checkpoint();
  return true;
}

void Editor::set_border(ConstraintSet::Border border) {
  if (set_.border == border) return;
  set_.border = border;
  checkpoint();
}

bool Editor::remove_selected() {
  if (selected_pin_ >= 0 && selected_pin_ < static_cast<int>(set_.pins.size())) {
    const Vec2 pin = set_.pins[selected_pin_];
    set_.pins.erase(set_.pins.begin() + selected_pin_);
    for (ConstraintItem& item : set_.items)
      item.pins.erase(std::remove(item.pins.begin(), item.pins.end(), pin), item.pins.end());
    selected_pin_ = -1;
    checkpoint();
    return true;
  }
  if (selected_ < 0 || selected_ >= static_cast<int>(set_.items.size())) return false;
  for (const Vec2& pin : set_.items[selected_].pins)
    set_.pins.erase(std::remove(set_.pins.begin(), set_.pins.end(), pin), set_.pins.end());
  set_.items.erase(set_.items.begin() + selected_);
  selected_ = -1;
  checkpoint();
  return true;
}

bool Editor::duplicate_selected() {
  if (selected_ < 0 || selected_ >= static_cast<int>(set_.items.size())) return false;
  ConstraintItem copy = set_.items[selected_];
  const Vec2 shift(0.05 * width_, 0.05 * height_);
  for (Vec2& p : copy.where.points) p = clamp(p + shift);
  copy.pins.clear();  // two items holding the same pins would contradict
  set_.items.push_back(copy);
  select(static_cast<int>(set_.items.size()) - 1);
  checkpoint();
  return true;
}

void Editor::checkpoint() {
  history_.resize(position_ + 1);
  history_.push_back(set_);
  position_ = history_.size() - 1;
}

bool Editor::undo() {
  if (dragging() || position_ == 0) return false;
  set_ = history_[--position_];
  select(-1);
  return true;
}

bool Editor::redo() {
  if (dragging() || position_ + 1 >= history_.size()) return false;
  set_ = history_[++position_];
  select(-1);
  return true;
}

}  // namespace framefield::view
