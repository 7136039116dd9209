#include "panels/app_shell.h"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "core/log.h"
#include "panels/screenshot.h"

namespace scr::ui {
namespace {

void glfw_error(int code, const char* message) { log_warn("GLFW error ", code, ": ", message); }

float sane_scale(float s) { return std::isfinite(s) && s > 0 ? std::clamp(s, 0.5f, 4.0f) : 1.0f; }

}  // namespace

void AppShell::drop_callback(GLFWwindow* window, int count, const char** paths) {
  auto* self = static_cast<AppShell*>(glfwGetWindowUserPointer(window));
  if (!self || !self->on_drop_) return;
  std::vector<std::string> v(paths, paths + count);
  self->on_drop_(v);
}

void AppShell::scale_callback(GLFWwindow* window, float x, float y) {
  auto* self = static_cast<AppShell*>(glfwGetWindowUserPointer(window));
  if (self && self->options_.ui_scale <= 0) self->pending_scale_ = sane_scale(std::max(x, y));
}

// The style from scratch (ScaleAllSizes multiplies), then ImGui's default font rasterised at 13 px x scale
// (sharp at any scale, unlike io.FontGlobalScale).
void AppShell::apply_scale(float scale) {
  scale_ = scale;
  ImGuiStyle& style = ImGui::GetStyle();
  style = ImGuiStyle();
  ImGui::StyleColorsDark(&style);
  style.ScaleAllSizes(scale);
  ImGuiIO& io = ImGui::GetIO();
  io.Fonts->Clear();
  ImFontConfig font;
  font.SizePixels = std::round(13.0f * scale);
  io.Fonts->AddFontDefault(&font);
  io.Fonts->Build();
}

AppShell::AppShell(const ShellOptions& options) : options_(options) {
  glfwSetErrorCallback(glfw_error);
  if (!glfwInit())
    throw Error("scr-studio: cannot initialise GLFW (no display? run under Xvfb: xvfb-run -a scr-studio ...)");
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  if (!options_.screenshot.empty()) glfwWindowHint(GLFW_RESIZABLE, GLFW_FALSE);
  // No size given: the primary monitor's work area, in screen coordinates already (so not scaled again).
  int width = options_.width, height = options_.height, x = -1, y = -1;
  const bool work_area = width <= 0 || height <= 0;
  if (work_area) {
    width = 1280, height = 800;  // where GLFW knows no monitor
    if (GLFWmonitor* monitor = glfwGetPrimaryMonitor()) {
      int wx = 0, wy = 0, ww = 0, wh = 0;
      glfwGetMonitorWorkarea(monitor, &wx, &wy, &ww, &wh);
      if (ww >= 320 && wh >= 240) x = wx, y = wy, width = ww, height = wh;
    }
  }
  // An interactive window of a given size at the monitor's scale grows with it (screenshot runs keep --size).
  glfwWindowHint(GLFW_SCALE_TO_MONITOR,
                 !work_area && options_.screenshot.empty() && options_.ui_scale <= 0 ? GLFW_TRUE : GLFW_FALSE);
  if (work_area && options_.screenshot.empty()) glfwWindowHint(GLFW_MAXIMIZED, GLFW_TRUE);
  GLFWwindow* window = glfwCreateWindow(width, height, options_.title.c_str(), nullptr, nullptr);
  if (!window) {
    glfwTerminate();
    throw Error("scr-studio: cannot create an OpenGL 3.3 core window");
  }
  window_ = window;
  if (x >= 0 && y >= 0) glfwSetWindowPos(window, x, y);
  glfwSetWindowUserPointer(window, this);
  glfwMakeContextCurrent(window);
  glfwSwapInterval(options_.vsync && options_.screenshot.empty() ? 1 : 0);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  // Screenshot and bench runs must not depend on (or overwrite) the user's saved layout.
  ini_ = options_.ini_file.empty() ? "imgui.ini" : options_.ini_file;
  io.IniFilename = !options_.screenshot.empty() || !options_.remember_layout ? nullptr : ini_.c_str();
  if (!options_.screenshot.empty() || options_.ignore_mouse) io.ConfigFlags |= ImGuiConfigFlags_NoMouse;
  float sx = 1, sy = 1;
  glfwGetWindowContentScale(window, &sx, &sy);
  apply_scale(options_.ui_scale > 0 ? sane_scale(options_.ui_scale) : sane_scale(std::max(sx, sy)));
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");
  glfwSetDropCallback(window, drop_callback);  // ImGui's backend installs no drop callback
  glfwSetWindowContentScaleCallback(window, scale_callback);
}

void AppShell::capture(const std::string& path, std::optional<ScreenRect> rect,
                       std::function<void(const std::string&)> done) {
  captures_.push_back({path, rect, std::move(done)});
}

void AppShell::take_captures(int fb_w, int fb_h) {
  const ImVec2 fb_scale = ImGui::GetIO().DisplayFramebufferScale;
  std::vector<Capture> captures;
  captures.swap(captures_);
  for (Capture& c : captures) {
    std::string error;
    try {
      FramebufferRegion region{0, 0, fb_w, fb_h};
      if (c.rect) {
        const int x0 = std::clamp(static_cast<int>(std::floor(c.rect->x * fb_scale.x)), 0, fb_w);
        const int y0 = std::clamp(static_cast<int>(std::floor(c.rect->y * fb_scale.y)), 0, fb_h);
        const int x1 = std::clamp(static_cast<int>(std::ceil((c.rect->x + c.rect->w) * fb_scale.x)), 0, fb_w);
        const int y1 = std::clamp(static_cast<int>(std::ceil((c.rect->y + c.rect->h) * fb_scale.y)), 0, fb_h);
        region = {x0, y0, x1 - x0, y1 - y0};
      }
      if (region.width <= 0 || region.height <= 0) throw Error(c.path + ": the region to save is outside the window");
      save_framebuffer_png(c.path, fb_h, region);
    } catch (const std::exception& e) {
      error = e.what();
    }
    if (c.done) c.done(error);
  }
}

// The test hooks: the callbacks GLFW holds, called as GLFW calls them (after the next glfwPollEvents).
void AppShell::post_drop(const std::vector<std::string>& paths) {
  posted_.push_back([this, paths] {
    std::vector<const char*> p;
    for (const std::string& s : paths) p.push_back(s.c_str());
    drop_callback(static_cast<GLFWwindow*>(window_), static_cast<int>(p.size()), p.data());
  });
}

void AppShell::post_key(int glfw_key, bool press) {
  posted_.push_back([this, glfw_key, press] {
    GLFWwindow* w = static_cast<GLFWwindow*>(window_);
    GLFWkeyfun f = glfwSetKeyCallback(w, nullptr);
    glfwSetKeyCallback(w, f);
    if (f) f(w, glfw_key, glfwGetKeyScancode(glfw_key), press ? GLFW_PRESS : GLFW_RELEASE, 0);
  });
}

void AppShell::post_scroll(double dy) {
  posted_.push_back([this, dy] {
    GLFWwindow* w = static_cast<GLFWwindow*>(window_);
    GLFWscrollfun f = glfwSetScrollCallback(w, nullptr);
    glfwSetScrollCallback(w, f);
    if (f) f(w, 0.0, dy);
  });
}

void AppShell::post_mouse_button(int glfw_button, bool press) {
  posted_.push_back([this, glfw_button, press] {
    GLFWwindow* w = static_cast<GLFWwindow*>(window_);
    GLFWmousebuttonfun f = glfwSetMouseButtonCallback(w, nullptr);
    glfwSetMouseButtonCallback(w, f);
    if (f) f(w, glfw_button, press ? GLFW_PRESS : GLFW_RELEASE, 0);
  });
}

void AppShell::move_cursor(double x, double y) {
  posted_.push_back([this, x, y] { glfwSetCursorPos(static_cast<GLFWwindow*>(window_), x, y); });
}

void AppShell::allow_mouse() { ImGui::GetIO().ConfigFlags &= ~ImGuiConfigFlags_NoMouse; }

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
    if (!posted_.empty()) {
      std::vector<std::function<void()>> posted;
      posted.swap(posted_);
      for (auto& event : posted) event();
    }
    if (pending_scale_ > 0) {  // the window moved to a monitor of another scale: a new font atlas
      if (pending_scale_ != scale_) {
        apply_scale(pending_scale_);
        ImGui_ImplOpenGL3_DestroyFontsTexture();
        ImGui_ImplOpenGL3_CreateFontsTexture();
      }
      pending_scale_ = 0;
    }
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
    if (!captures_.empty()) take_captures(fb_w, fb_h);
    ++timing.frame_index;
    if (screenshot_mode && timing.frame_index >= frames) {
      const bool is_ready = !ready || ready();
      const double waited_s = std::chrono::duration<double>(Clock::now() - start).count();
      if (is_ready || waited_s > options_.screenshot_timeout_s) {
        try {
          save_framebuffer_png(options_.screenshot, fb_h, {0, 0, fb_w, fb_h});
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
