#pragma once
/// \file app.h
/// One frameview session: the source image, the constraints being edited (Editor), the
/// live solve (warp2d/live_warp.h), the view (pan, zoom, panes), the mouse and key
/// bindings, the scripted events, and the files it opens and writes. Drawing goes
/// through GlView and Dear ImGui; every error is shown in the window and printed on
/// stderr as one line "frameview: error: ...", never thrown out of a frame.

#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "editor.h"
#include "framefield/warp2d/live_warp.h"
#include "gl_view.h"
#include "open_dialog.h"
#include "script.h"

struct GLFWwindow;

namespace framefield::view {

enum class ViewMode { source, warped, both };

/// The stretch a new point or polygon asks for, and a new stroke (along, across it).
inline const Vec2 kNewScale{1.5, 1.5};
inline const Vec2 kNewStrokeScale{1.5, 1.0};

/// What a left click on empty ground does.
enum class Tool { point, pin, polygon, stroke };

/// What a session measured (written by --stats).
struct SessionStats {
  int frames = 0;
  int results_shown = 0;                ///< live results drawn (previews included)
  std::vector<double> latency_seconds;  ///< edit submitted -> first frame showing a result for it
  double first_edit = -1.0, last_shown = -1.0;  ///< seconds since start, -1: none
  int errors = 0;                               ///< error messages shown
};

class App {
 public:
  App(GLFWwindow* window, LiveWarpOptions options);
  ~App();

  /// Opens an image or (.json) a constraints file; a missing constraints file starts
  /// a new one of that name. Errors are shown, not thrown; false on one.
  bool open(const std::string& path);
  /// Shows the Open dialog in the directory of the image (the current one if none).
  void show_open_dialog();
  void set_constraints_path(const std::string& path) { constraints_path_ = path; }
  void set_script(std::vector<ScriptCommand> script) { script_ = std::move(script); }
  /// With a script: written at its end; without: once the first solve is shown. Then quit.
  void set_final_screenshot(const std::string& path) { final_screenshot_ = path; }
  void set_print_view(bool on) { print_view_ = on; }

  /// One frame: input, script, live results, drawing. `input`: the window had events
  /// since the last call. A frame that would draw the same picture (no input, no new
  /// result, a script waiting for the solve) is not drawn. False once the session
  /// should end.
  bool frame(bool input);

  /// True while something will change the picture without input (a solve, a script).
  bool busy() const;
  /// How long the main loop may wait for events before the next frame (seconds, 0:
  /// not at all): 0 while a script step, a screenshot or the last input's frames are
  /// due; a few milliseconds while a solve runs; longer when idle.
  double wait_seconds() const;

  const SessionStats& stats() const { return stats_; }
  /// Files dropped on the window.
  void drop(const std::vector<std::string>& paths);

 private:
  // app.cpp: files, edits, input; app_script.cpp: the script
  void message(const std::string& text, bool error);
  void save(const std::string& path);
  void export_warp(const std::string& path);
  void edited(LiveEdit edit);
  void fit();
  Viewport source_pane() const;
  Viewport warped_pane() const;
  Vec2 to_image(double wx, double wy) const;
  Vec2 to_window(const Vec2& p) const;
  /// A left press; `double_click` ends a polygon or stroke being drawn.
  void mouse_press(double wx, double wy, bool double_click = false);
  void finish_draft();
  double default_stroke_width() const;
  void set_tool(Tool tool);
  void mouse_move(double wx, double wy);
  void mouse_release();
  void key(const std::string& name);
  void handle_input();
  bool step_script();
  bool caught_up() const;
  bool frame_due(bool input) const;
  void take_results();
  void upload_meshes();
  void print_listing();
  /// With --print-view: "dialog-row NAME X Y" (window pixels) for every entry of the Open
  /// dialog whenever its rows are drawn somewhere new (for tests that click them).
  void print_rows();
  // panel.cpp: drawing
  void draw_scene();
  void draw_overlays();
  void draw_panel();
  void draw_item_editor();

  GLFWwindow* window_;
  LiveWarpOptions options_;
  std::unique_ptr<GlView> gl_;
  std::optional<Image> source_;
  std::unique_ptr<LiveWarp> live_;
  Editor editor_;
  OpenDialog dialog_;
  std::shared_ptr<const LiveResult> shown_;
  std::shared_ptr<const LiveResult> uploaded_;  // the result the GL meshes show
  bool hatched_ = false;                        // they carry hatch coordinates
  double hatch_spacing_ = 16.0;                 // image pixels between lines of a unit frame

  std::string image_path_, constraints_path_ = "constraints.json",
                           export_path_ = "warped.png";
  ViewMode mode_ = ViewMode::both;
  bool show_mesh_ = false, show_field_ = true, show_error_ = false;
  Tool tool_ = Tool::point;
  int window_w_ = 1, window_h_ = 1;
  double scale_ = 1.0, ox_ = 0.0, oy_ = 0.0;  // source pane: window = o + scale * image
  bool fitted_ = false;
  bool panning_ = false;
  double pan_x_ = 0.0, pan_y_ = 0.0;

  std::string message_;
  bool message_error_ = false;

  std::vector<ScriptCommand> script_;
  size_t script_pos_ = 0;
  int drag_step_ = -1;
  double wait_until_ = -1.0, wait_started_ = -1.0;
  std::string final_screenshot_, pending_screenshot_;
  bool final_shot_taken_ = false;
  bool quit_ = false;
  int quiet_frames_ = 0;  // frames drawn since the last input or change
  bool print_view_ = false;

  std::chrono::steady_clock::time_point start_;
  std::map<std::uint64_t, double> submitted_at_;  // revision -> seconds since start
  SessionStats stats_;
};

}  // namespace framefield::view
