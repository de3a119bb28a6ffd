#include "app.h"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "framefield/core/error.h"
#include "framefield/core/file_io.h"
#include "framefield/imageio/image_io.h"
#include "framefield/render/hatch.h"
#include "framefield/render/hatch_uv.h"

namespace framefield::view {
namespace {

constexpr double kPanelWidth = 340.0;   // window pixels, on the right
constexpr double kGrabTolerance = 9.0;  // window pixels
constexpr int kFramesAfterChange = 3;   // frames drawn after input or a change (ImGui's hover)

bool is_json(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".json";
}

}  // namespace

App::App(GLFWwindow* window, LiveWarpOptions options)
    : window_(window),
      options_(std::move(options)),
      gl_(std::make_unique<GlView>()),
      start_(std::chrono::steady_clock::now()) {}

App::~App() = default;

void App::message(const std::string& text, bool error) {
  message_ = text;
  message_error_ = error;
  if (error) ++stats_.errors;
  std::fprintf(stderr, "frameview: %s%s\n", error ? "error: " : "", text.c_str());
}

bool App::open(const std::string& path) {
  try {
    if (is_json(path)) {
      constraints_path_ = path;
      if (!source_) throw InvalidInput("'" + path + "': open an image before its constraints");
      if (!std::filesystem::exists(path)) {
        ConstraintSet empty;
        empty.source = path;
        editor_.reset(empty, editor_.width(), editor_.height());
        edited(LiveEdit::commit);
        message("new constraints file '" + path + "'", false);
        return true;
      }
      ConstraintSet set = read_constraints(path, editor_.width(), editor_.height());
      editor_.reset(set, editor_.width(), editor_.height());
      edited(LiveEdit::commit);
      message("opened '" + path + "': " + std::to_string(set.items.size()) + " constraints", false);
      return true;
    }
    Image image = read_image(path);
    const double w = static_cast<double>(image.width), h = static_cast<double>(image.height);
    auto live = std::make_unique<LiveWarp>(w, h, options_);
    gl_->set_image(image);
    live_ = std::move(live);
    source_ = std::move(image);
    image_path_ = path;
    shown_.reset();
    uploaded_.reset();
    // A little coarser than the pictures of framewarp --hatch: the window shows the image shrunk.
    hatch_spacing_ = 1.5 * picture_hatch_options(source_->width, source_->height).spacing;
    if (print_view_) std::printf("hatch %.17g\n", hatch_spacing_), std::fflush(stdout);
    ConstraintSet empty;
    empty.source = constraints_path_;
    editor_.reset(empty, w, h);
    fitted_ = false;
    edited(LiveEdit::commit);
    message("opened '" + path + "': " + std::to_string(source_->width) + " x " +
                std::to_string(source_->height),
            false);
    return true;
  } catch (const std::exception& e) {
    message(e.what(), true);
    return false;
  }
}

void App::show_open_dialog() {
  const std::filesystem::path p(image_path_);
  dialog_.show(source_ && p.has_parent_path() ? p.parent_path().string() : dialog_.directory());
}

void App::drop(const std::vector<std::string>& paths) {
  // Images first, so that a dropped pair (image + constraints) opens in order.
  for (const std::string& p : paths)
    if (!is_json(p)) open(p);
  for (const std::string& p : paths)
    if (is_json(p)) open(p);
}

void App::save(const std::string& path) {
  try {
    write_file_atomically(path, constraints_to_json(editor_.set()));
    constraints_path_ = path;
    message("saved '" + path + "'", false);
  } catch (const std::exception& e) {
    message(e.what(), true);
  }
}

void App::export_warp(const std::string& path) {
  try {
    if (!source_) throw InvalidInput("'" + path + "': there is no image to export");
    check_image_format(path);
    // Exactly what framewarp does with the saved file.
    const ConstraintSet set =
        parse_constraints(constraints_to_json(editor_.set()), constraints_path_,
                          static_cast<double>(source_->width), static_cast<double>(source_->height));
    const Image out = render_constraints_warp(*source_, set, options_.warp);
    write_image(path, out);
    export_path_ = path;
    message("exported '" + path + "': " + std::to_string(out.width) + " x " +
                std::to_string(out.height),
            false);
  } catch (const std::exception& e) {
    message(e.what(), true);
  }
}

void App::edited(LiveEdit edit) {
  if (!live_) return;
  const double now = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const std::uint64_t rev = live_->submit(editor_.set(), edit);
  submitted_at_[rev] = now;
  if (stats_.first_edit < 0.0 && edit == LiveEdit::drag) stats_.first_edit = now;
}

Viewport App::source_pane() const {
  const double cw = std::max(1.0, window_w_ - kPanelWidth);
  Viewport v;
  v.w = mode_ == ViewMode::both ? cw / 2.0 : cw;
  v.h = window_h_;
  v.scale = scale_;
  v.ox = ox_;
  v.oy = oy_;
  return v;
}

Viewport App::warped_pane() const {
  Viewport v = source_pane();
  if (mode_ == ViewMode::both) {
    v.x0 = v.w;
    v.ox += v.w;
  }
  return v;
}

void App::fit() {
  if (!source_) return;
  const Viewport v = source_pane();
  const double w = static_cast<double>(source_->width), h = static_cast<double>(source_->height);
  scale_ = 0.95 * std::min(v.w / w, v.h / h);
  ox_ = 0.5 * (v.w - scale_ * w);
  oy_ = 0.5 * (v.h - scale_ * h);
  fitted_ = true;
  if (print_view_) std::printf("view %.17g %.17g %.17g\n", scale_, ox_, oy_), std::fflush(stdout);
}

Vec2 App::to_image(double wx, double wy) const { return Vec2((wx - ox_) / scale_, (wy - oy_) / scale_); }
Vec2 App::to_window(const Vec2& p) const { return Vec2(ox_ + scale_ * p.x(), oy_ + scale_ * p.y()); }

void App::mouse_press(double wx, double wy, bool double_click) {
  const Viewport v = source_pane();
  if (!source_ || mode_ == ViewMode::warped || wx < v.x0 || wx >= v.x0 + v.w) return;
  const Vec2 p = to_image(wx, wy);
  if (editor_.drafting()) {
    // Every click adds a point; a double click, or a click on a polygon's first
    // vertex, ends the draft.
    const std::vector<Vec2>& d = editor_.draft();
    const bool closes = double_click ||
                        (editor_.draft_kind() == ConstraintRegion::Kind::polygon && d.size() >= 3 &&
                         (d.front() - p).norm() <= kGrabTolerance / scale_);
    if (print_view_) std::printf("press %.17g %.17g %s\n", p.x(), p.y(), closes ? "close" : "vertex"), std::fflush(stdout);
    if (closes)
      finish_draft();
    else
      editor_.add_draft_point(p);
    return;
  }
  const Handle h = editor_.hit(p, kGrabTolerance / scale_);
  if (print_view_) std::printf("press %.17g %.17g %s\n", p.x(), p.y(), h.kind == Handle::Kind::none ? "add" : "grab"), std::fflush(stdout);
  if (h.kind != Handle::Kind::none) {
    editor_.begin_drag(h, p);
    return;
  }
  if (p.x() < 0 || p.y() < 0 || p.x() > editor_.width() || p.y() > editor_.height()) {
    editor_.select(-1);
    return;
  }
  switch (tool_) {
    case Tool::pin:
      editor_.add_pin(p);
      break;
    case Tool::polygon:
    case Tool::stroke:
      editor_.begin_draft(tool_ == Tool::polygon ? ConstraintRegion::Kind::polygon
                                                 : ConstraintRegion::Kind::stroke);
      editor_.add_draft_point(p);
      return;
    case Tool::point:
      editor_.add_point(p, std::min(editor_.width(), editor_.height()) / 8.0, kNewScale);
      break;
  }
  edited(LiveEdit::commit);
}

void App::finish_draft() {
  if (!editor_.drafting()) return;
  const bool stroke = editor_.draft_kind() == ConstraintRegion::Kind::stroke;
  try {
    editor_.finish_draft(default_stroke_width(), stroke ? kNewStrokeScale : kNewScale);
    if (print_view_) std::printf("finished %s\n", stroke ? "stroke" : "polygon"), std::fflush(stdout);
    edited(LiveEdit::commit);
  } catch (const InvalidInput& e) {
    message(e.what(), true);
  }
}

void App::set_tool(Tool tool) {
  editor_.cancel_draft();
  tool_ = tool_ == tool ? Tool::point : tool;
  static const char* const names[] = {"point", "pin", "polygon", "stroke"};
  if (print_view_) std::printf("tool %s\n", names[static_cast<int>(tool_)]), std::fflush(stdout);
}

double App::default_stroke_width() const { return std::min(editor_.width(), editor_.height()) / 16.0; }

void App::mouse_move(double wx, double wy) {
  if (editor_.dragging() && editor_.drag_to(to_image(wx, wy))) edited(LiveEdit::drag);
}

void App::mouse_release() {
  if (print_view_ && editor_.dragging()) std::printf("release\n"), std::fflush(stdout);
  if (editor_.end_drag()) edited(LiveEdit::commit);
}

void App::key(const std::string& name) {
  if (name == "f") {
    fit();
  } else if (name == "v") {
    mode_ = mode_ == ViewMode::source ? ViewMode::warped
            : mode_ == ViewMode::warped ? ViewMode::both
                                         : ViewMode::source;
    fit();
  } else if (name == "t") {
    show_mesh_ = !show_mesh_;
  } else if (name == "h") {
    show_field_ = !show_field_;
    uploaded_.reset();  // the hatch coordinates are made on the next frame
  } else if (name == "e") {
    show_error_ = !show_error_;
  } else if (name == "p") {
    set_tool(Tool::pin);
  } else if (name == "g") {
    set_tool(Tool::polygon);
  } else if (name == "s") {
    set_tool(Tool::stroke);
  } else if (name == "enter") {
    finish_draft();
  } else if (name == "escape") {
    if (editor_.drafting())
      editor_.cancel_draft();
    else
      editor_.select(-1);
  } else if (name == "backspace" && editor_.drafting()) {
    editor_.remove_draft_point();
  } else if (name == "delete" || name == "backspace") {
    if (editor_.remove_selected()) edited(LiveEdit::commit);
  } else if (name == "ctrl+d") {
    if (editor_.duplicate_selected()) edited(LiveEdit::commit);
  } else if (name == "ctrl+z") {
    editor_.cancel_draft();
    if (editor_.undo()) edited(LiveEdit::commit);
  } else if (name == "ctrl+shift+z" || name == "ctrl+y") {
    if (editor_.redo()) edited(LiveEdit::commit);
  } else if (name == "ctrl+s") {
    save(constraints_path_);
  } else if (name == "ctrl+e") {
    export_warp(export_path_);
  } else if (name == "ctrl+o") {
    show_open_dialog();
  } else if (name == "ctrl+q") {
    quit_ = true;
  } else {
    message("unknown key '" + name + "'", true);
  }
}

void App::handle_input() {
  ImGuiIO& io = ImGui::GetIO();
  const double mx = io.MousePos.x, my = io.MousePos.y;
  if (dialog_.shown()) {
    // The dialog has the mouse and the keys; Esc closes it.
    if (!io.WantCaptureKeyboard && ImGui::IsKeyPressed(GLFW_KEY_ESCAPE, false)) dialog_.hide();
    return;
  }
  if (!io.WantCaptureMouse) {
    if (ImGui::IsMouseClicked(ImGuiMouseButton_Left))
      mouse_press(mx, my, ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left));
    if (ImGui::IsMouseClicked(ImGuiMouseButton_Right) || ImGui::IsMouseClicked(ImGuiMouseButton_Middle)) {
      panning_ = true;
      pan_x_ = mx;
      pan_y_ = my;
    }
    if (io.MouseWheel != 0.0f && source_) {
      const double factor = std::pow(1.15, io.MouseWheel);
      // Zoom about the cursor: the image point under it stays.
      const Vec2 p = to_image(mx, my);
      scale_ *= factor;
      ox_ = mx - scale_ * p.x();
      oy_ = my - scale_ * p.y();
    }
  }
  if (editor_.dragging()) {
    mouse_move(mx, my);
    if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) mouse_release();
  }
  if (panning_) {
    ox_ += mx - pan_x_;
    oy_ += my - pan_y_;
    pan_x_ = mx;
    pan_y_ = my;
    if (!ImGui::IsMouseDown(ImGuiMouseButton_Right) && !ImGui::IsMouseDown(ImGuiMouseButton_Middle))
      panning_ = false;
  }
  if (io.WantCaptureKeyboard) return;
  const bool ctrl = io.KeyCtrl, shift = io.KeyShift;
  const auto pressed = [](int k) { return ImGui::IsKeyPressed(k, false); };
  if (ctrl) {
    if (pressed(GLFW_KEY_Z)) key(shift ? "ctrl+shift+z" : "ctrl+z");
    if (pressed(GLFW_KEY_Y)) key("ctrl+y");
    if (pressed(GLFW_KEY_D)) key("ctrl+d");
    if (pressed(GLFW_KEY_S)) key("ctrl+s");
    if (pressed(GLFW_KEY_E)) key("ctrl+e");
    if (pressed(GLFW_KEY_O)) key("ctrl+o");
    if (pressed(GLFW_KEY_Q)) key("ctrl+q");
    return;
  }
  const std::pair<int, const char*> plain[] = {{GLFW_KEY_F, "f"}, {GLFW_KEY_V, "v"},
                                               {GLFW_KEY_T, "t"}, {GLFW_KEY_H, "h"},
                                               {GLFW_KEY_E, "e"}, {GLFW_KEY_P, "p"},
                                               {GLFW_KEY_G, "g"}, {GLFW_KEY_S, "s"},
                                               {GLFW_KEY_ENTER, "enter"},
                                               {GLFW_KEY_KP_ENTER, "enter"},
                                               {GLFW_KEY_ESCAPE, "escape"},
                                               {GLFW_KEY_DELETE, "delete"},
                                               {GLFW_KEY_BACKSPACE, "backspace"}};
  for (const auto& [k, name] : plain)
    if (pressed(k)) key(name);
}

bool App::caught_up() const {
  if (!live_) return true;
  return live_->idle() && shown_ && shown_->revision == live_->revision();
}

bool App::busy() const {
  return (live_ && !caught_up()) || script_pos_ < script_.size() || !pending_screenshot_.empty() ||
         (!final_screenshot_.empty() && !final_shot_taken_);
}

void App::take_results() {
  if (!live_) return;
  std::shared_ptr<const LiveResult> r = live_->latest();
  if (r && r != shown_) {
    const bool new_error = !r->error.empty() && (!shown_ || shown_->error != r->error);
    shown_ = r;
    ++stats_.results_shown;
    if (new_error) message(r->error, true);
  }
  if (shown_ && shown_ != uploaded_) upload_meshes();
}

void App::upload_meshes() {
  const LiveResult& r = *shown_;
  uploaded_ = shown_;
  hatched_ = false;
  if (!r.mesh) return;
  const TriMesh& m = *r.mesh;
  const double w = editor_.width(), h = editor_.height();
  MatXd rgb(m.num_faces(), 3);
  for (int f = 0; f < m.num_faces(); ++f) {
    // 0 (no error) blue -> 0.25 yellow -> 0.5 and above red.
    const double t = std::clamp(r.face_error.size() > f ? r.face_error[f] / 0.5 : 0.0, 0.0, 1.0);
    rgb.row(f) << std::min(1.0, 2.0 * t), t < 0.5 ? 2.0 * t : 2.0 - 2.0 * t, std::max(0.0, 1.0 - 2.0 * t);
  }
  // The hatching of the field: per corner the coordinate whose iso-lines run along the
  // first combed frame vector (layer 0) and the one along the second (layer 1); the
  // same coordinates on the deformed mesh draw the field the warp carried.
  MatXd hatch;
  if (show_field_ && r.field.size() == m.num_faces()) {
    try {
      const HatchUV uv = hatch_uv(m, r.field, hatch_spacing_);
      hatch.resize(m.num_faces(), 6);
      for (int k = 0; k < 3; ++k) {
        hatch.col(2 * k) = uv.layer[0].UV.col(2 * k + 1);
        hatch.col(2 * k + 1) = uv.layer[1].UV.col(2 * k);
      }
      hatched_ = true;
    } catch (const InvalidInput&) {
      hatch.resize(0, 0);  // a field the hatching refuses is drawn without it
    }
  }
  const MatXd* hp = hatched_ ? &hatch : nullptr;
  gl_->set_mesh(0, m.V, m.V, m.F, w, h, nullptr, hp);
  if (r.deformed.rows() == m.num_vertices()) gl_->set_mesh(1, r.deformed, m.V, m.F, w, h, &rgb, hp);
}

void App::print_listing() {
  if (!dialog_.take_listing_changed() || !print_view_) return;
  std::printf("dialog %s :", dialog_.directory().c_str());
  for (const OpenDialog::Entry& e : dialog_.entries())
    std::printf(" %s%s", e.name.c_str(), e.directory ? "/" : "");
  std::printf("\n");
  std::fflush(stdout);
}

void App::print_rows() {
  if (!dialog_.take_rows_changed() || !print_view_) return;
  const auto& rows = dialog_.row_centres();
  for (size_t i = 0; i < rows.size() && i < dialog_.entries().size(); ++i)
    std::printf("dialog-row %s %.1f %.1f\n", dialog_.entries()[i].name.c_str(), rows[i].first, rows[i].second);
  std::fflush(stdout);
}

bool App::frame_due(bool input) const {
  if (input || quiet_frames_ < kFramesAfterChange || !pending_screenshot_.empty()) return true;
  if (live_ && live_->latest() != shown_) return true;
  const bool script_done = script_pos_ >= script_.size();
  if (!script_done) return !(script_[script_pos_].name == "wait" && !caught_up());
  return !final_screenshot_.empty() && !final_shot_taken_ && (!script_.empty() || caught_up());
}

double App::wait_seconds() const {
  if (frame_due(false)) return 0.0;
  return busy() ? 0.004 : 0.1;
}

bool App::frame(bool input) {
  if (input) quiet_frames_ = 0;
  if (!frame_due(input)) return !quit_ && !glfwWindowShouldClose(window_);
  ++quiet_frames_;
  glfwGetFramebufferSize(window_, &window_w_, &window_h_);
  const int shown_before = stats_.results_shown;
  take_results();
  if (source_ && !fitted_) fit();

  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
  print_listing();
  if (script_pos_ < script_.size()) {
    step_script();
  } else {
    handle_input();
  }
  draw_scene();
  draw_overlays();
  draw_panel();
  const std::string chosen = dialog_.draw(float(window_w_), float(window_h_));
  print_rows();
  if (!chosen.empty() && open(chosen)) dialog_.hide();
  print_listing();
  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  ++stats_.frames;

  const double now = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (stats_.results_shown != shown_before && shown_) {
    const auto it = submitted_at_.find(shown_->revision);
    if (it != submitted_at_.end()) stats_.latency_seconds.push_back(now - it->second);
    submitted_at_.erase(submitted_at_.begin(), submitted_at_.upper_bound(shown_->revision));
    stats_.last_shown = now;
  }
  const bool script_done = script_pos_ >= script_.size();
  if (!final_screenshot_.empty() && !final_shot_taken_ && script_done &&
      (!script_.empty() || caught_up())) {
    pending_screenshot_ = final_screenshot_;
    final_shot_taken_ = true;
    quit_ = true;
  }
  if (!pending_screenshot_.empty()) {
    try {
      write_image(pending_screenshot_, GlView::read_window(window_w_, window_h_));
      if (print_view_) std::printf("screenshot %s\n", pending_screenshot_.c_str()), std::fflush(stdout);
    } catch (const std::exception& e) {
      message(e.what(), true);
    }
    pending_screenshot_.clear();
  }
  glfwSwapBuffers(window_);
  return !quit_ && !glfwWindowShouldClose(window_);
}

}  // namespace framefield::view
