// frameview's scripted events (--script, script.h): each command goes through the same
// code as the mouse and the keys, one command per frame (a drag over several, `wait`
// until the live solve has caught up).

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "app.h"
#include "framefield/core/error.h"

namespace framefield::view {
namespace {

constexpr double kWaitTimeout = 300.0;  // seconds a script's `wait` may take

}  // namespace

bool App::step_script() {
  if (script_pos_ >= script_.size()) return true;
  const ScriptCommand& c = script_[script_pos_];
  const std::string at = "script line " + std::to_string(c.line) + ": ";
  const double now = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const auto& n = c.numbers;
  if (c.name == "drag") {
    const int steps = n.size() > 4 ? std::max(1, static_cast<int>(n[4])) : 10;
    const Vec2 a = to_window(Vec2(n[0], n[1])), b = to_window(Vec2(n[2], n[3]));
    ++drag_step_;
    if (drag_step_ == 0) {
      mouse_press(a.x(), a.y());
      if (!editor_.dragging()) message(at + "drag: no handle at the start point", true);
    } else if (drag_step_ <= steps) {
      const Vec2 p = a + (b - a) * (static_cast<double>(drag_step_) / steps);
      mouse_move(p.x(), p.y());
    } else {
      mouse_release();
      drag_step_ = -1;
      ++script_pos_;
    }
    return false;
  }
  if (c.name == "wait") {
    if (wait_started_ < 0.0) wait_started_ = now;
    if (!caught_up() && now - wait_started_ < kWaitTimeout) return false;
    if (!caught_up()) message(at + "wait: the solve did not finish in time", true);
    wait_started_ = -1.0;
  } else if (c.name == "sleep") {
    if (wait_until_ < 0.0) wait_until_ = now + n[0];
    if (now < wait_until_) return false;
    wait_until_ = -1.0;
  } else if (c.name == "open") {
    open(c.text);
  } else if (c.name == "add-point") {
    if (!source_) {
      message(at + "add-point: no image is open", true);
    } else {
      editor_.add_point(Vec2(n[0], n[1]), n[2], kNewScale);
      edited(LiveEdit::commit);
    }
  } else if (c.name == "add-polygon" || c.name == "add-stroke") {
    const bool stroke = c.name == "add-stroke";
    std::vector<Vec2> points;
    for (size_t k = stroke ? 1 : 0; k + 1 < n.size(); k += 2) points.emplace_back(n[k], n[k + 1]);
    try {
      if (!source_) throw InvalidInput("no image is open");
      editor_.add_region(stroke ? ConstraintRegion::Kind::stroke : ConstraintRegion::Kind::polygon,
                         points, stroke ? n[0] : 0.0, stroke ? kNewStrokeScale : kNewScale);
      edited(LiveEdit::commit);
    } catch (const InvalidInput& e) {
      message(at + c.name + ": " + e.what(), true);
    }
  } else if (c.name == "add-pin") {
    if (source_) {
      editor_.add_pin(Vec2(n[0], n[1]));
      edited(LiveEdit::commit);
    }
  } else if (c.name == "click" || c.name == "double-click") {
    const Vec2 p = to_window(Vec2(n[0], n[1]));
    mouse_press(p.x(), p.y(), c.name == "double-click");
    mouse_release();
  } else if (c.name == "key") {
    key(c.text);
  } else if (c.name == "set-scale") {
    if (!(n[1] > 0.0 && n[2] > 0.0) || !editor_.set_scale(static_cast<int>(n[0]), Vec2(n[1], n[2])))
      message(at + "set-scale: no constraint " + std::to_string(static_cast<int>(n[0])) +
                  " or a scale <= 0",
              true);
    else
      edited(LiveEdit::commit);
  } else if (c.name == "view") {
    if (c.text == "source") mode_ = ViewMode::source;
    else if (c.text == "warped") mode_ = ViewMode::warped;
    else if (c.text == "both") mode_ = ViewMode::both;
    else message(at + "view: '" + c.text + "' is not source, warped or both", true);
    fit();
  } else if (c.name == "save") {
    save(c.text);
  } else if (c.name == "export") {
    export_warp(c.text);
  } else if (c.name == "screenshot") {
    pending_screenshot_ = c.text;
  } else if (c.name == "pick") {
    try {
      if (!dialog_.shown()) throw InvalidInput("the Open dialog is not shown (key ctrl+o)");
      const std::string path = dialog_.pick(c.text);
      if (!path.empty() && open(path)) dialog_.hide();
    } catch (const InvalidInput& e) {
      message(at + "pick: " + e.what(), true);
    }
  } else if (c.name == "dialog-filter") {
    const std::string names[] = {"openable", "images", "json", "all"};
    const auto it = std::find(std::begin(names), std::end(names), c.text);
    if (it == std::end(names))
      message(at + "dialog-filter: '" + c.text + "' is not openable, images, json or all", true);
    else
      dialog_.set_filter(static_cast<OpenDialog::Filter>(it - std::begin(names)));
  } else if (c.name == "quit") {
    quit_ = true;
  }
  ++script_pos_;
  return script_pos_ >= script_.size();
}

}  // namespace framefield::view
