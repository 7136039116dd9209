#include "app_shell.h"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "core/error.h"
#include "core/log.h"
#include "screenshot.h"

namespace scr::ui {
namespace {

void glfw_error(int code, const char* message) { log_warn("GLFW error ", code, ": ", message); }

}  // namespace

AppShell::AppShell(const ShellOptions& options) : options_(options) {
  glfwSetErrorCallback(glfw_error);
  if (!glfwInit())
    throw Error("scr-studio: cannot initialise GLFW (no display? run under Xvfb: xvfb-run -a scr-studio ...)");
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  if (!options_.screenshot.empty()) glfwWindowHint(GLFW_RESIZABLE, GLFW_FALSE);
  GLFWwindow* window = glfwCreateWindow(options_.width, options_.height, options_.title.c_str(), nullptr, nullptr);
  if (!window) {
    glfwTerminate();
    throw Error("scr-studio: cannot create an OpenGL 3.3 core window");
  }
  window_ = window;
  glfwMakeContextCurrent(window);
  glfwSwapInterval(options_.vsync && options_.screenshot.empty() ? 1 : 0);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  // Screenshot and bench runs must not depend on (or overwrite) the user's saved layout.
  ini_ = options_.ini_file.empty() ? "imgui.ini" : options_.ini_file;
  io.IniFilename = !options_.screenshot.empty() || !options_.remember_layout ? nullptr : ini_.c_str();
  if (!options_.screenshot.empty() || options_.ignore_mouse) io.ConfigFlags |= ImGuiConfigFlags_NoMouse;
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");
}

AppShell::~AppShell() {
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  if (window_) glfwDestroyWindow(static_cast<GLFWwindow*>(window_));
  glfwTerminate();
}

std::string AppShell::renderer_name() const {
  const GLubyte* s = glGetString(GL_RENDERER);
  return s ? reinterpret_cast<const char*>(s) : "unknown";
}

void AppShell::framebuffer_size(int& width, int& height) const {
  glfwGetFramebufferSize(static_cast<GLFWwindow*>(window_), &width, &height);
}

int AppShell::run(const std::function<void(const FrameTiming&)>& draw, const std::function<bool()>& ready,
                  const std::function<bool()>& animating) {
  GLFWwindow* window = static_cast<GLFWwindow*>(window_);
  FrameTiming timing;
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto last_start = start;
  const bool screenshot_mode = !options_.screenshot.empty();
  const long frames = options_.frames > 0 ? options_.frames : (screenshot_mode ? 3 : -1);
  const double min_interval_s = options_.max_fps > 0 ? 1.0 / options_.max_fps : 0.0;
  const double idle_interval_s =
      options_.idle_fps > 0 ? std::max(min_interval_s, 1.0 / options_.idle_fps) : min_interval_s;
  auto last_input = start;
  while (!glfwWindowShouldClose(window)) {
    if (timing.frame_index > 0) {
      // The fps cap: sleep out the rest of the interval, but wake at once for input. Without input for a
      // second and nothing animating, the interval is the idle one.
      const bool active = std::chrono::duration<double>(Clock::now() - last_input).count() < 1.0 ||
                          (animating && animating()) || ImGui::IsAnyItemActive();
      const double interval = active ? min_interval_s : idle_interval_s;
      double left = interval - std::chrono::duration<double>(Clock::now() - last_start).count();
      if (left > 0) {
        const auto wait_start = Clock::now();
        glfwWaitEventsTimeout(left);
        if (std::chrono::duration<double>(Clock::now() - wait_start).count() < 0.9 * left) last_input = Clock::now();
      }
    }
    const auto frame_start = Clock::now();
    if (timing.frame_index > 0)
      timing.interval_ms = std::chrono::duration<double, std::milli>(frame_start - last_start).count();
    last_start = frame_start;
    glfwPollEvents();
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    draw(timing);
    ImGui::Render();
    int fb_w = 0, fb_h = 0;
    glfwGetFramebufferSize(window, &fb_w, &fb_h);
    glViewport(0, 0, fb_w, fb_h);
    glClearColor(0.10f, 0.11f, 0.13f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    ++timing.frame_index;
    if (screenshot_mode && timing.frame_index >= frames) {
      const bool is_ready = !ready || ready();
      const double waited_s = std::chrono::duration<double>(Clock::now() - start).count();
      if (is_ready || waited_s > options_.screenshot_timeout_s) {
        try {
          save_framebuffer_png(options_.screenshot, fb_w, fb_h);
        } catch (const std::exception& e) {
          std::fprintf(stderr, "scr-studio: %s\n", e.what());
          return 1;
        }
        if (!is_ready) {
          std::fprintf(stderr, "scr-studio: screenshot taken after %.0f s without everything loaded (timeout)\n",
                       waited_s);
          return 3;
        }
        return 0;
      }
    }
    glfwSwapBuffers(window);
    timing.frame_ms = std::chrono::duration<double, std::milli>(Clock::now() - frame_start).count();
    if (exit_requested_) return exit_code_;
    if (!screenshot_mode && frames > 0 && timing.frame_index >= frames) break;
  }
  return 0;
}

}  // namespace scr::ui
