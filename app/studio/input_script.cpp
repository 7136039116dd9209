#include "input_script.h"

#include <GLFW/glfw3.h>

#include <cstdio>
#include <cstdlib>

#include "core/error.h"
#include "panels/app_shell.h"
#include "panels/plot.h"
#include "studio_app.h"

namespace scr::studio {

const char* input_step_help() {
  return "drop=PATH (a path dropped on the window) | key=space|left|right|ctrl+o|ctrl+s | "
         "picker=scene:DIR or model:DIR (open the folder picker at DIR) | picker:go=DIR, picker:enter=NAME, "
         "picker:up, picker:select=NAME, picker:choose, picker:recent=DIR, picker:cancel | "
         "plot-save=TITLE (its menu's \"Save PNG and CSV\") | hover=TITLE@FX,FY (the pointer onto the plot's "
         "data area, FX, FY in [0, 1]) | wheel=N (mouse wheel notches) | double-click";
}

InputStep parse_input_step(const std::string& text) {
  InputStep s;
  s.text = text;
  const size_t eq = text.find('=');
  const std::string key = text.substr(0, eq), arg = eq == std::string::npos ? "" : text.substr(eq + 1);
  auto bad = [&](const std::string& what) { return Error("--input '" + text + "': " + what); };
  using K = InputStep::Kind;
  if (key == "drop") {
    if (arg.empty()) throw bad("drop needs a path");
    s.kind = K::kDrop;
    s.path = arg;
  } else if (key == "key") {
    const auto k = ui::parse_shortcut(arg);
    if (!k) throw bad("not one of space, left, right, ctrl+o, ctrl+s");
    s.kind = K::kKey;
    s.key = *k;
  } else if (key == "picker") {
    const size_t colon = arg.find(':');
    const std::string what = arg.substr(0, colon);
    if (colon == std::string::npos || (what != "scene" && what != "model") || colon + 1 >= arg.size())
      throw bad("expected picker=scene:DIR or picker=model:DIR");
    s.kind = K::kOpenPicker;
    s.purpose = what == "scene" ? ui::FolderKind::kScene : ui::FolderKind::kModel;
    s.path = arg.substr(colon + 1);
  } else if (text.rfind("picker:", 0) == 0) {
    const auto a = ui::parse_picker_action(text.substr(7));
    if (!a) throw bad("not a picker action (go=DIR, enter=NAME, up, select=NAME, choose, recent=DIR, cancel)");
    s.kind = K::kPicker;
    s.picker = *a;
  } else if (key == "plot-save") {
    if (arg.empty()) throw bad("plot-save needs a plot's title");
    s.kind = K::kPlotSave;
    s.path = arg;
  } else if (key == "hover") {
    const size_t at = arg.rfind('@');
    char extra = 0;
    if (at == std::string::npos || at == 0 ||
        std::sscanf(arg.c_str() + at + 1, "%lf,%lf%c", &s.fx, &s.fy, &extra) != 2 || !(s.fx >= 0 && s.fx <= 1) ||
        !(s.fy >= 0 && s.fy <= 1))
      throw bad("expected hover=TITLE@FX,FY with FX, FY in [0, 1]");
    s.kind = K::kHover;
    s.path = arg.substr(0, at);
  } else if (key == "wheel") {
    char* end = nullptr;
    s.wheel = std::strtod(arg.c_str(), &end);
    if (arg.empty() || *end || !(std::abs(s.wheel) <= 100)) throw bad("expected wheel=N, N in [-100, 100]");
    s.kind = K::kWheel;
  } else if (text == "double-click") {
    s.kind = K::kDoubleClick;
  } else {
    throw bad(std::string("unknown step (") + input_step_help() + ")");
  }
  return s;
}

bool InputScript::uses_mouse() const {
  for (const InputStep& s : steps_)
    if (s.kind == InputStep::Kind::kHover || s.kind == InputStep::Kind::kWheel ||
        s.kind == InputStep::Kind::kDoubleClick)
      return true;
  return false;
}

void InputScript::before_frame(ui::AppShell& shell, StudioApp& app) {
  ++since_;
  // A key's release in the next frame (down for one frame: no key repeat), a double-click's second press two
  // frames after its first (a frame with the button up between them).
  if (!releases_.empty() && since_ >= (releases_.front().second ? 1 : 2)) {
    for (auto [code, is_key] : releases_) {
      if (is_key)
        shell.post_key(code, false);
      else
        shell.post_mouse_button(code, true);
    }
    releases_.clear();
    since_ = 0;
    return;
  }
  if (next_ >= steps_.size() || !releases_.empty() || since_ < 3 || !app.ready()) return;
  const InputStep& step = steps_[next_++];
  since_ = 0;
  run(step, shell, app);
}

void InputScript::run(const InputStep& s, ui::AppShell& shell, StudioApp& app) {
  using K = InputStep::Kind;
  auto fail = [&](const std::string& what) {
    errors_.push_back("--input '" + s.text + "': " + what);
    std::fprintf(stderr, "scr-studio: %s\n", errors_.back().c_str());
  };
  switch (s.kind) {
    case K::kDrop:
      shell.post_drop({s.path});
      break;
    case K::kKey: {
      const ui::ShortcutInfo& k = ui::shortcut_info(s.key);
      if (k.ctrl) {
        shell.post_key(GLFW_KEY_LEFT_CONTROL, true);
        releases_.push_back({GLFW_KEY_LEFT_CONTROL, true});
      }
      shell.post_key(k.key, true);
      releases_.insert(releases_.begin(), {k.key, true});
      break;
    }
    case K::kOpenPicker:
      app.open_picker(s.purpose, s.path);
      break;
    case K::kPicker:
      if (!app.picker_open()) return fail("the folder picker is not open");
      app.post_picker_action(s.picker);
      break;
    case K::kPlotSave:
      if (!ui::request_plot_save(s.path, true, true)) fail("no plot of that title is on screen");
      break;
    case K::kHover: {
      for (const ui::PlotRecord& p : ui::plot_records())
        if (p.title == s.path) {
          shell.move_cursor(p.area.x + s.fx * p.area.w, p.area.y + s.fy * p.area.h);
          return;
        }
      fail("no plot of that title is on screen");
      break;
    }
    case K::kWheel:
      shell.post_scroll(s.wheel);
      break;
    case K::kDoubleClick:
      shell.post_mouse_button(GLFW_MOUSE_BUTTON_LEFT, true);
      releases_.push_back({GLFW_MOUSE_BUTTON_LEFT, false});  // the second press, two frames on
      break;
  }
}

}  // namespace scr::studio
