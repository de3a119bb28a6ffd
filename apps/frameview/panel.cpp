// frameview's drawing: the panes (GL: the image, the warp, the hatching of the field),
// the handles over them (ImGui's background draw list), and the panel with the numbers,
// the files and the bindings.

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app.h"

namespace framefield::view {
namespace {

// Handle colours (the screenshot tests look for them).
const ImU32 kCentre = IM_COL32(255, 230, 0, 255);
const ImU32 kArrowU = IM_COL32(235, 50, 50, 255);
const ImU32 kArrowV = IM_COL32(50, 205, 50, 255);
const ImU32 kRing = IM_COL32(0, 200, 255, 255);
const ImU32 kPin = IM_COL32(255, 0, 255, 255);
const ImU32 kOutline = IM_COL32(0, 200, 255, 200);
const ImU32 kSelected = IM_COL32(255, 255, 255, 255);
const ImU32 kVertex = IM_COL32(255, 140, 0, 255);
const ImU32 kDraft = IM_COL32(255, 140, 0, 220);

ImVec2 im(const Vec2& p) { return ImVec2(static_cast<float>(p.x()), static_cast<float>(p.y())); }

const char* status_name(DeformStatus s) { return to_string(s); }

}  // namespace

void App::draw_scene() {
  gl_->clear(window_w_, window_h_);
  if (!source_) return;
  const double w = editor_.width(), h = editor_.height();
  const float edges[4] = {0.1f, 0.1f, 0.1f, 0.55f};
  // The picture and its hatching in one pass where the mesh has hatch coordinates.
  const float hatch = show_field_ ? 0.8f : 0.0f;
  if (mode_ != ViewMode::warped) {
    const Viewport v = source_pane();
    if (hatch > 0.0f && gl_->has_hatch(0))
      gl_->draw_warp(0, v, window_w_, window_h_, hatch);  // the rest mesh: the image itself
    else
      gl_->draw_image(v, window_w_, window_h_, w, h);
    if (show_mesh_) gl_->draw_edges(0, v, window_w_, window_h_, edges);
  }
  if (mode_ != ViewMode::source) {
    const Viewport v = warped_pane();
    gl_->draw_warp(1, v, window_w_, window_h_, hatch);
    if (show_error_) gl_->draw_colours(1, v, window_w_, window_h_, 0.55f);
    if (show_mesh_) gl_->draw_edges(1, v, window_w_, window_h_, edges);
  }
}

void App::draw_overlays() {
  ImDrawList* d = ImGui::GetBackgroundDrawList();
  const double cw = std::max(1.0, window_w_ - 340.0);
  if (mode_ == ViewMode::both)
    d->AddLine(ImVec2(float(cw / 2), 0), ImVec2(float(cw / 2), float(window_h_)),
               IM_COL32(0, 0, 0, 255), 2.0f);
  if (!source_) {
    d->AddText(ImVec2(20, 20), IM_COL32(230, 230, 230, 255),
               "No image: open one (Ctrl+O, or the panel) or drop a file on the window.");
  }
  if (!source_ || mode_ == ViewMode::warped) return;
  const Viewport v = source_pane();
  d->PushClipRect(ImVec2(float(v.x0), float(v.y0)), ImVec2(float(v.x0 + v.w), float(v.y0 + v.h)));
  const ConstraintSet& set = editor_.set();
  for (int i = 0; i < static_cast<int>(set.items.size()); ++i) {
    const ConstraintItem& item = set.items[i];
    const bool selected = i == editor_.selected();
    const float thick = selected ? 3.0f : 2.0f;
    const Vec2 c = Editor::centre(item);
    if (item.where.kind == ConstraintRegion::Kind::disk) {
      d->AddCircle(im(to_window(c)), float(item.where.radius * scale_), selected ? kSelected : kRing,
                   96, thick);
      for (int axis = 0; axis < 2; ++axis) {
        const Vec2 tip = to_window(Editor::arrow_tip(item, axis));
        const ImU32 col = axis == 0 ? kArrowU : kArrowV;
        d->AddLine(im(to_window(c)), im(tip), col, thick);
        d->AddCircleFilled(im(tip), 6.0f, col, 16);
      }
    } else {
      std::vector<ImVec2> pts;
      for (const Vec2& p : item.where.points) pts.push_back(im(to_window(p)));
      d->AddPolyline(pts.data(), static_cast<int>(pts.size()), selected ? kSelected : kOutline,
                     item.where.kind == ConstraintRegion::Kind::polygon ? ImDrawFlags_Closed : 0,
                     item.where.kind == ConstraintRegion::Kind::stroke
                         ? std::max(thick, float(item.where.width * scale_))
                         : thick);
    }
    d->AddCircleFilled(im(to_window(c)), 6.0f, kCentre, 16);
    if (selected) d->AddCircle(im(to_window(c)), 8.0f, kSelected, 16, 1.5f);
    if (selected && item.where.kind != ConstraintRegion::Kind::disk)
      for (const Vec2& q : item.where.points) {
        const Vec2 p = to_window(q);
        d->AddRectFilled(ImVec2(float(p.x() - 4), float(p.y() - 4)),
                         ImVec2(float(p.x() + 4), float(p.y() + 4)), kVertex);
      }
  }
  // The polygon or stroke being drawn, with a rubber band to the cursor.
  if (editor_.drafting() && !editor_.draft().empty()) {
    std::vector<ImVec2> pts;
    for (const Vec2& q : editor_.draft()) pts.push_back(im(to_window(q)));
    const ImVec2 mouse = ImGui::GetIO().MousePos;
    const bool stroke = editor_.draft_kind() == ConstraintRegion::Kind::stroke;
    d->AddPolyline(pts.data(), static_cast<int>(pts.size()), kDraft, 0,
                   stroke ? std::max(2.0f, float(default_stroke_width() * scale_)) : 2.0f);
    if (script_pos_ >= script_.size()) d->AddLine(pts.back(), mouse, kDraft, 1.0f);
    for (const ImVec2& p : pts) d->AddCircleFilled(p, 4.0f, kVertex, 12);
  }
  for (int k = 0; k < static_cast<int>(set.pins.size()); ++k) {
    const Vec2 p = to_window(set.pins[k]);
    d->AddRectFilled(ImVec2(float(p.x() - 5), float(p.y() - 5)), ImVec2(float(p.x() + 5), float(p.y() + 5)),
                     kPin);
    if (k == editor_.selected_pin())
      d->AddRect(ImVec2(float(p.x() - 7), float(p.y() - 7)), ImVec2(float(p.x() + 7), float(p.y() + 7)),
                 kSelected);
  }
  d->PopClipRect();
}

void App::draw_item_editor() {
  const int i = editor_.selected();
  if (i < 0) return;
  ConstraintItem item = editor_.set().items[i];
  bool changed = false, done = false;
  const auto track = [&](bool edited) {
    changed = changed || edited;
    done = done || ImGui::IsItemDeactivatedAfterEdit();
  };
  ImGui::Text("constraint %d (%s)", i,
              item.where.kind == ConstraintRegion::Kind::disk      ? "point"
              : item.where.kind == ConstraintRegion::Kind::polygon ? "polygon"
                                                                  : "stroke");
  if (item.where.kind == ConstraintRegion::Kind::disk) {
    float r = float(item.where.radius);
    track(ImGui::SliderFloat("radius", &r, 2.0f, float(std::max(editor_.width(), editor_.height())), "%.1f px"));
    if (changed) item.where.radius = r;
  }
  if (item.where.kind == ConstraintRegion::Kind::stroke) {
    float wd = float(item.where.width);
    track(ImGui::SliderFloat("width", &wd, 1.0f, float(std::min(editor_.width(), editor_.height())), "%.1f px"));
    if (changed) item.where.width = wd;
  }
  if (item.form == ConstraintItem::Form::scale) {
    float s[2] = {float(item.scale.x()), float(item.scale.y())};
    float a = float(item.angle_deg), sh = float(item.shear);
    track(ImGui::SliderFloat2("scale", s, float(kMinEditScale), 5.0f, "%.3f"));
    track(ImGui::SliderFloat("angle", &a, -180.0f, 180.0f, "%.1f deg"));
    track(ImGui::SliderFloat("shear", &sh, -2.0f, 2.0f, "%.3f"));
    if (changed) {
      item.scale = Vec2(std::max<double>(s[0], kMinEditScale), std::max<double>(s[1], kMinEditScale));
      item.angle_deg = a;
      item.shear = sh;
    }
    if (item.where.kind == ConstraintRegion::Kind::stroke) {
      bool end = item.has_scale_end;
      track(ImGui::Checkbox("scale_end", &end));
      item.has_scale_end = end;
      if (end) {
        float e[2] = {float(item.scale_end.x()), float(item.scale_end.y())};
        track(ImGui::SliderFloat2("end scale", e, float(kMinEditScale), 5.0f, "%.3f"));
        if (changed) item.scale_end = Vec2(std::max<double>(e[0], kMinEditScale), std::max<double>(e[1], kMinEditScale));
      }
    }
    item.stretch = stretch_from_scale(item.scale, item.angle_deg, item.shear);
  } else {
    const Mat2 S = item.form == ConstraintItem::Form::frame ? Mat2(item.frame.inverse()) : item.stretch;
    ImGui::Text("stretch [[%.3f, %.3f], [%.3f, %.3f]]", S(0, 0), S(0, 1), S(1, 0), S(1, 1));
    if (ImGui::Button("edit as scale")) {
      editor_.set_scale(i, Vec2(1.0, 1.0));
      edited(LiveEdit::commit);
      return;
    }
  }
  if (changed) {
    editor_.replace_item(i, item, false);
    edited(LiveEdit::drag);
  }
  if (done && editor_.commit()) edited(LiveEdit::commit);
  if (shown_ && i < static_cast<int>(shown_->item_error.size()))
    ImGui::Text("error %.1f%% in the worst direction (%d faces)", 100.0 * shown_->item_error[i],
                shown_->item_faces[i]);
  if (ImGui::Button("delete")) key("delete");
  ImGui::SameLine();
  if (ImGui::Button("duplicate")) key("ctrl+d");
}

void App::draw_panel() {
  const float pw = 340.0f;
  ImGui::SetNextWindowPos(ImVec2(float(window_w_) - pw, 0.0f));
  ImGui::SetNextWindowSize(ImVec2(pw, float(window_h_)));
  ImGui::Begin("frameview", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  if (!message_.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, message_error_ ? ImVec4(1.0f, 0.35f, 0.3f, 1.0f)
                                                        : ImVec4(0.6f, 0.9f, 0.6f, 1.0f));
    ImGui::TextWrapped("%s", message_.c_str());
    ImGui::PopStyleColor();
  }
  ImGui::Separator();
  if (ImGui::Button("Open... (Ctrl+O)")) show_open_dialog();
  ImGui::InputText("image", &image_path_);
  ImGui::SameLine();
  if (ImGui::Button("open##image")) open(image_path_);
  ImGui::InputText("constraints", &constraints_path_);
  if (ImGui::Button("open##constraints")) open(constraints_path_);
  ImGui::SameLine();
  if (ImGui::Button("save")) save(constraints_path_);
  ImGui::InputText("export", &export_path_);
  ImGui::SameLine();
  if (ImGui::Button("export")) export_warp(export_path_);
  ImGui::Separator();

  int mode = static_cast<int>(mode_);
  ImGui::RadioButton("source", &mode, 0);
  ImGui::SameLine();
  ImGui::RadioButton("warped", &mode, 1);
  ImGui::SameLine();
  ImGui::RadioButton("both", &mode, 2);
  if (mode != static_cast<int>(mode_)) {
    mode_ = static_cast<ViewMode>(mode);
    fit();
  }
  ImGui::Checkbox("triangles", &show_mesh_);
  ImGui::SameLine();
  if (ImGui::Checkbox("hatching", &show_field_)) uploaded_.reset();
  ImGui::SameLine();
  ImGui::Checkbox("E_d map", &show_error_);
  int tool = static_cast<int>(tool_);
  ImGui::Text("click adds:");
  ImGui::SameLine();
  ImGui::RadioButton("point", &tool, 0);
  ImGui::SameLine();
  ImGui::RadioButton("pin", &tool, 1);
  ImGui::RadioButton("polygon", &tool, 2);
  ImGui::SameLine();
  ImGui::RadioButton("stroke", &tool, 3);
  if (tool != static_cast<int>(tool_)) set_tool(static_cast<Tool>(tool));
  if (editor_.drafting())
    ImGui::TextWrapped("drawing a %s: %zu points (Enter or double click: done, Esc: cancel)",
                       editor_.draft_kind() == ConstraintRegion::Kind::stroke ? "stroke" : "polygon",
                       editor_.draft().size());
  int border = static_cast<int>(editor_.set().border);
  if (ImGui::Combo("border", &border, "fixed\0identity\0free\0") &&
      border != static_cast<int>(editor_.set().border)) {
    editor_.set_border(static_cast<ConstraintSet::Border>(border));
    edited(LiveEdit::commit);
  }
  ImGui::Separator();

  if (shown_) {
    const LiveResult& r = *shown_;
    ImGui::Text("solve %llu of %llu: %s%s", static_cast<unsigned long long>(r.revision),
                static_cast<unsigned long long>(live_ ? live_->revision() : 0),
                status_name(r.status), r.complete ? "" : " (preview)");
    ImGui::Text("%d iterations, %.0f ms, E_d %.4f, %d flipped", r.iterations, 1000.0 * r.seconds,
                r.E_d, r.flipped_triangles);
    if (r.mesh) ImGui::Text("%d triangles%s", r.mesh->num_faces(), r.retriangulated ? " (new)" : "");
    if (!r.error.empty()) {
      ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.35f, 0.3f, 1.0f));
      ImGui::TextWrapped("%s", r.error.c_str());
      ImGui::PopStyleColor();
    }
  } else if (live_) {
    ImGui::Text("solving...");
  }
  ImGui::Separator();
  const ConstraintSet& set = editor_.set();
  for (int i = 0; i < static_cast<int>(set.items.size()); ++i) {
    const Vec2 c = Editor::centre(set.items[i]);
    char label[128];
    const double err = shown_ && i < static_cast<int>(shown_->item_error.size()) ? shown_->item_error[i] : 0.0;
    std::snprintf(label, sizeof label, "#%d at (%.0f, %.0f)  error %.1f%%", i, c.x(), c.y(), 100.0 * err);
    if (ImGui::Selectable(label, i == editor_.selected())) editor_.select(i);
  }
  if (!set.pins.empty()) ImGui::Text("%zu pins", set.pins.size());
  ImGui::Separator();
  draw_item_editor();
  ImGui::Separator();
  ImGui::TextWrapped(
      "Left click: add a point, a pin (P), or a polygon (G) or stroke (S) vertex by vertex "
      "(Enter, a double click or, for a polygon, a click on its first vertex: done; "
      "Backspace: drop the last vertex; Esc: cancel). Drag a centre, the ring, an arrow "
      "tip, or a vertex of the selected polygon or stroke. Right or middle drag: pan; "
      "wheel: zoom. Keys: F fit, V view, T triangles, H hatching, E E_d map, Del delete, "
      "Ctrl+D duplicate, Ctrl+Z / Ctrl+Shift+Z undo / redo, Ctrl+S save, Ctrl+E export, "
      "Ctrl+O open, Ctrl+Q quit. Drop an image or a .json on the window to open it.");
  ImGui::End();
}

}  // namespace framefield::view
