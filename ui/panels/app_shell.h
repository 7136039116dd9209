// The Studio's window: GLFW + OpenGL 3.3 core + Dear ImGui, a frame loop, and the screenshot mode that
// tests use (`--screenshot F.png --frames N`). Panels are drawn by a callback; the shell owns no app state.
// It also scales the UI to the monitor (content scale -> font size and ImGui's sizes), hands folders dropped
// on the window to a handler, writes the window or a part of it as PNG after a frame (Ctrl+S, a plot's
// "save PNG"), and has test hooks that post input through the very callbacks GLFW calls.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "panels/layout.h"

struct GLFWwindow;

namespace scr::ui {

struct ShellOptions {
  int width = 0;   // initial window size; 0 x 0: the primary monitor's work area (the screen less its panels;
  int height = 0;  // the whole screen under Xvfb), the window placed on it
  std::string title = "scr-studio";
  std::string screenshot;             // if set: render `frames` frames, save the framebuffer as PNG, exit
  int frames = 0;                     // frames to run before the screenshot (0 = run until the window closes)
  std::string ini_file = "";          // ImGui layout file; empty = ImGui's default imgui.ini in the working dir
  bool vsync = true;                  // off in screenshot mode
  int max_fps = 60;                   // frames per second at most (0 = no cap); the loop sleeps, waking on input
  int idle_fps = 10;                  // frames per second without input for a second and nothing animating
                                      // (leaves the CPU to training); any input wakes the loop at once
  bool remember_layout = true;        // false: no ini file at all (screenshot and bench runs: same layout every time)
  bool ignore_mouse = false;          // screenshot and bench runs: wherever the X pointer is, nothing hovers
  double screenshot_timeout_s = 300;  // a screenshot whose `ready` never comes is taken anyway after this, exit 3
  float ui_scale = 0;                 // 0: the window's content scale (the monitor's DPI / 96; Xft.dpi on X11,
                                      // followed when the window moves to another monitor); else this, in [0.5, 4]
};

struct FrameTiming {
  double frame_ms = 0;     // the previous frame's work: events, panels, drawing, swap (not the fps-cap sleep)
  double interval_ms = 0;  // wall time from the previous frame's start to this one's
  long frame_index = 0;
};

class AppShell {
 public:
  // Opens the window; throws scr::Error with GLFW's message if it cannot (e.g. no display).
  explicit AppShell(const ShellOptions& options);
  ~AppShell();
  AppShell(const AppShell&) = delete;
  AppShell& operator=(const AppShell&) = delete;

  // Runs the loop; `draw` is called once per frame between ImGui::NewFrame and Render. In screenshot mode the
  // picture is taken after at least `frames` frames once `ready()` (if given) is true. Returns the exit code:
  // 0; 1 if the screenshot could not be written; 3 if `ready` timed out (the picture is still written); or
  // the code given to request_exit().
  // `animating()` (if given) keeps the full frame rate without input (e.g. the 3D view is still refining).
  int run(const std::function<void(const FrameTiming&)>& draw, const std::function<bool()>& ready = {},
          const std::function<bool()>& animating = {});
  // Ends the loop after the current frame with `code` (the bench uses it).
  void request_exit(int code) {
    exit_requested_ = true;
    exit_code_ = code;
  }
  // GL_RENDERER (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)").
  std::string renderer_name() const;
  // The main window's framebuffer size in pixels.
  void framebuffer_size(int& width, int& height) const;

  // The UI scale in force: ImGui's default font at 13 px x scale, its style's sizes x scale.
  float ui_scale() const { return scale_; }
  // Paths dropped on the window (GLFW's drop callback; during event polling, on the GUI thread) go to `handler`.
  void set_drop_handler(std::function<void(const std::vector<std::string>&)> handler) { on_drop_ = std::move(handler); }
  // After the current frame is rendered (before the swap), writes the window, or `rect` of it (ImGui
  // coordinates, clipped to the window), as PNG to `path`, then calls `done` with "" or the error.
  void capture(const std::string& path, std::optional<ScreenRect> rect, std::function<void(const std::string&)> done);

  // Test hooks (the Studio's --input): input posted through the callbacks GLFW calls for the real events
  // (the drop callback, and the key / scroll / mouse-button callbacks ImGui's GLFW backend installed), and
  // the pointer moved with glfwSetCursorPos (on X11 a pointer warp, which ImGui reads as it reads the mouse).
  // They are delivered where GLFW delivers real events: right after the next frame's event polling.
  void post_drop(const std::vector<std::string>& paths);
  void post_key(int glfw_key, bool press);
  void post_scroll(double dy);
  void post_mouse_button(int glfw_button, bool press);
  void move_cursor(double x, double y);
  // Lets the mouse through in a screenshot run (scripted mouse input).
  void allow_mouse();

 private:
  static void drop_callback(GLFWwindow* window, int count, const char** paths);
  static void scale_callback(GLFWwindow* window, float x, float y);
  void apply_scale(float scale);
  void take_captures(int fb_w, int fb_h);

  ShellOptions options_;
  void* window_ = nullptr;  // GLFWwindow*
  std::string ini_;
  bool exit_requested_ = false;
  int exit_code_ = 0;
  float scale_ = 1;
  float pending_scale_ = 0;  // a content-scale change, applied before the next frame
  std::function<void(const std::vector<std::string>&)> on_drop_;
  struct Capture {
    std::string path;
    std::optional<ScreenRect> rect;
    std::function<void(const std::string&)> done;
  };
  std::vector<Capture> captures_;
  std::vector<std::function<void()>> posted_;  // the test hooks' events, for the next frame
};

}  // namespace scr::ui
