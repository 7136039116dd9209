// The Studio's window: GLFW + OpenGL 3.3 core + Dear ImGui, a frame loop, and the screenshot mode that
// tests use (`--screenshot F.png --frames N`). Panels are drawn by a callback; the shell owns no app state.
#pragma once

#include <functional>
#include <string>

namespace scr::ui {

struct ShellOptions {
  int width = 1280;           // initial window size (fits 1280x800 and larger screens)
  int height = 800;
  std::string title = "scr-studio";
  std::string screenshot;     // if set: render `frames` frames, save the framebuffer as PNG, exit
  int frames = 0;             // frames to run before the screenshot (0 = run until the window closes)
  std::string ini_file = "";  // ImGui layout file; empty = ImGui's default imgui.ini in the working dir
  bool vsync = true;          // off in screenshot mode
};

struct FrameTiming {
  double frame_ms = 0;  // wall time of the previous frame
  long frame_index = 0;
};

class AppShell {
 public:
  // Opens the window; throws scr::Error with GLFW's message if it cannot (e.g. no display).
  explicit AppShell(const ShellOptions& options);
  ~AppShell();
  AppShell(const AppShell&) = delete;
  AppShell& operator=(const AppShell&) = delete;

  // Runs the loop; `draw` is called once per frame between ImGui::NewFrame and Render. Returns the exit code
  // (0; non-zero if the screenshot could not be written).
  int run(const std::function<void(const FrameTiming&)>& draw);

 private:
  ShellOptions options_;
  void* window_ = nullptr;  // GLFWwindow*
};

}  // namespace scr::ui
