// frameview: place frame constraints on a photo by mouse and watch the frame field and
// the warp follow live. Parses flags, opens the window (GLFW, OpenGL 3.3 core, Dear
// ImGui), runs the session (app.h) and writes --stats.
// Exit codes: 0 ok, 1 usage, 2 bad input or I/O (a window that cannot be opened, an
// unreadable script; with --script also any error shown during the run).

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "app.h"
#include "app_main.h"
#include "framefield/core/error.h"
#include "framefield/core/file_io.h"

namespace ff = framefield;
namespace fv = framefield::view;

namespace {

struct Args {
  std::string image, constraints, script, screenshot, stats;
  int width = 1280, height = 800;
  bool print_view = false;
  ff::LiveWarpOptions live;
};

fv::App* g_app = nullptr;
bool g_input = false;  // the window had events since the last frame

// Installed before Dear ImGui's, which chain to them.
void on_cursor(GLFWwindow*, double, double) { g_input = true; }
void on_button(GLFWwindow*, int, int, int) { g_input = true; }
void on_scroll(GLFWwindow*, double, double) { g_input = true; }
void on_key(GLFWwindow*, int, int, int, int) { g_input = true; }
void on_char(GLFWwindow*, unsigned) { g_input = true; }
void on_focus(GLFWwindow*, int) { g_input = true; }
void on_enter(GLFWwindow*, int) { g_input = true; }
void on_size(GLFWwindow*, int, int) { g_input = true; }
void on_refresh(GLFWwindow*) { g_input = true; }

void on_drop(GLFWwindow*, int count, const char** paths) {
  g_input = true;
  if (!g_app) return;
  std::vector<std::string> list(paths, paths + count);
  g_app->drop(list);
}

void write_stats(const std::string& path, const fv::SessionStats& s) {
  nlohmann::json j;
  j["frames"] = s.frames;
  j["results_shown"] = s.results_shown;
  j["latency_seconds"] = s.latency_seconds;
  j["first_edit"] = s.first_edit;
  j["last_shown"] = s.last_shown;
  j["errors"] = s.errors;
  ff::write_file_atomically(path, j.dump(2) + "\n");
}

int run(const Args& a) {
  std::vector<fv::ScriptCommand> script;
  if (!a.script.empty()) script = fv::parse_script(ff::read_file(a.script, "--script"), a.script);

  if (!glfwInit())
    throw ff::IoError("cannot open a window: no display server (is DISPLAY set?)");
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  GLFWwindow* window = glfwCreateWindow(a.width, a.height, "frameview", nullptr, nullptr);
  if (!window) {
    glfwTerminate();
    throw ff::IoError("cannot open a window with OpenGL 3.3 core");
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(0);  // frames are paced by the event wait (a blocking swap stalls under Xvfb)
  glfwSetCursorPosCallback(window, on_cursor);
  glfwSetMouseButtonCallback(window, on_button);
  glfwSetScrollCallback(window, on_scroll);
  glfwSetKeyCallback(window, on_key);
  glfwSetCharCallback(window, on_char);
  glfwSetWindowFocusCallback(window, on_focus);
  glfwSetCursorEnterCallback(window, on_enter);
  glfwSetFramebufferSizeCallback(window, on_size);
  glfwSetWindowRefreshCallback(window, on_refresh);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini beside the user's files
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");

  int errors = 0;
  {
    auto app = std::make_unique<fv::App>(window, a.live);
    g_app = app.get();
    glfwSetDropCallback(window, on_drop);
    app->set_print_view(a.print_view);
    if (!a.constraints.empty()) app->set_constraints_path(a.constraints);
    if (!a.image.empty()) app->open(a.image);
    else app->show_open_dialog();
    if (!a.image.empty() && !a.constraints.empty()) app->open(a.constraints);
    app->set_script(std::move(script));
    if (!a.screenshot.empty()) app->set_final_screenshot(a.screenshot);
    for (;;) {
      // Frames that would show the same picture are not drawn, so the solve has the CPU.
      const double wait = app->wait_seconds();
      if (wait <= 0.0)
        glfwPollEvents();
      else
        glfwWaitEventsTimeout(wait);
      const bool input = g_input;
      g_input = false;
      if (!app->frame(input)) break;
    }
    errors = app->stats().errors;
    if (!a.stats.empty()) write_stats(a.stats, app->stats());
    g_app = nullptr;
  }
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  glfwTerminate();
  return (!a.script.empty() && errors > 0) ? ff::app::kExitInput : ff::app::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app;
  ff::app::init_app(app, "frameview",
                    "place frame constraints on an image by mouse and watch the frame field and "
                    "the warp follow live.");
  app.footer(
      "Examples:\n"
      "  frameview images/astronaut.png -c images/astronaut_magnify.json\n"
      "  frameview photo.jpg --script events.txt --screenshot window.png\n\n"
      "Exit codes: 0 ok, 1 usage error, 2 bad input or I/O error (with --script: any error "
      "shown during the run).");
  Args a;
  app.add_option("image", a.image, "Source image (PNG, JPEG, TIFF, EXR, PPM, ...)");
  app.add_option("-c,--constraints", a.constraints,
                 "Constraints file (JSON) to open and save to; a missing one is created on save");
  app.add_option("--script", a.script, "Replay the events of this file (see the README)");
  app.add_option("--screenshot", a.screenshot,
                 "Write the window to this PNG at the end of the script (without one: once "
                 "the first solve is shown) and quit");
  app.add_option("--stats", a.stats, "Write frames, results shown and latencies as JSON");
  app.add_option("--width", a.width, "Window width, pixels")->check(CLI::Range(400, 8192));
  app.add_option("--height", a.height, "Window height, pixels")->check(CLI::Range(300, 8192));
  app.add_option("--triangles", a.live.warp.triangulate.target_triangles,
                 "Target number of triangles (0: from the image size)")
      ->check(CLI::Range(0, 5000000));
  app.add_option("--preview-iterations", a.live.preview_iterations,
                 "Iterations a solve runs before a newer edit may stop it")
      ->check(CLI::Range(1, 100000));
  app.add_option("--drag-iterations", a.live.drag_iterations,
                 "Iterations of a drag's preview before it is shown (then refined; 0: no cap)")
      ->check(CLI::Range(0, 100000));
  app.add_flag("--print-view", a.print_view,
               "Print the view (scale, offset: window = offset + scale * image pixel) and "
               "every screenshot, mouse press and release on stdout (for tests)");
  return ff::app::main_guarded(app, argc, argv, "frameview", [] {}, [&] { return run(a); });
}
