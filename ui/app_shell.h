// The Studio's window: GLFW + OpenGL 3.3 core + Dear ImGui, a frame loop, and the screenshot mode that
// tests use (`--screenshot F.png --frames N`). Panels are drawn by a callback; the shell owns no app state.
#pragma once

#include <functional>
#include <string>

namespace scr::ui {

struct ShellOptions {
  int width = 1280;  // initial window size (fits 1280x800 and larger screens)
  int height = 800;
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

 private:
  ShellOptions options_;
  void* window_ = nullptr;  // GLFWwindow*
  std::string ini_;
  bool exit_requested_ = false;
  int exit_code_ = 0;
};

}  // namespace scr::ui
