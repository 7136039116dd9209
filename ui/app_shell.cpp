#include "app_shell.h"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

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
  if (!glfwInit()) throw Error("scr-studio: cannot initialise GLFW (no display? run under Xvfb: xvfb-run -a scr-studio ...)");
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
  // Screenshot runs must not depend on (or overwrite) the user's saved layout.
  static std::string ini;
  ini = options_.ini_file;
  io.IniFilename = !options_.screenshot.empty() ? nullptr : (ini.empty() ? "imgui.ini" : ini.c_str());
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

int AppShell::run(const std::function<void(const FrameTiming&)>& draw) {
  GLFWwindow* window = static_cast<GLFWwindow*>(window_);
  FrameTiming timing;
  auto last = std::chrono::steady_clock::now();
  const bool screenshot_mode = !options_.screenshot.empty();
  const long frames = options_.frames > 0 ? options_.frames : (screenshot_mode ? 3 : -1);
  while (!glfwWindowShouldClose(window)) {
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
      try {
        save_framebuffer_png(options_.screenshot, fb_w, fb_h);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "scr-studio: %s\n", e.what());
        return 1;
      }
      return 0;
    }
    glfwSwapBuffers(window);
    auto now = std::chrono::steady_clock::now();
    timing.frame_ms = std::chrono::duration<double, std::milli>(now - last).count();
    last = now;
    if (frames > 0 && timing.frame_index >= frames) break;
  }
  return 0;
}

}  // namespace scr::ui
