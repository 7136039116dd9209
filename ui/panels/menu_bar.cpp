#include "panels/menu_bar.h"

#include <GLFW/glfw3.h>
#include <imgui.h>

namespace scr::ui {

const std::vector<ShortcutInfo>& shortcut_list() {
  static const std::vector<ShortcutInfo> list = {
      {Shortcut::kPlayPause, "space", "Space", "play / pause the frames", GLFW_KEY_SPACE, false, false},
      {Shortcut::kPreviousFrame, "left", "Left", "previous frame", GLFW_KEY_LEFT, false, true},
      {Shortcut::kNextFrame, "right", "Right", "next frame", GLFW_KEY_RIGHT, false, true},
      {Shortcut::kOpen, "ctrl+o", "Ctrl+O", "open a scene (folder picker)", GLFW_KEY_O, true, false},
      {Shortcut::kScreenshot, "ctrl+s", "Ctrl+S", "save a screenshot of the window", GLFW_KEY_S, true, false},
  };
  return list;
}

const ShortcutInfo& shortcut_info(Shortcut shortcut) {
  for (const ShortcutInfo& s : shortcut_list())
    if (s.shortcut == shortcut) return s;
  return shortcut_list().front();  // every Shortcut is in the list
}

std::optional<Shortcut> parse_shortcut(const std::string& name) {
  for (const ShortcutInfo& s : shortcut_list())
    if (name == s.name) return s.shortcut;
  return std::nullopt;
}

std::vector<Shortcut> pressed_shortcuts() {
  std::vector<Shortcut> out;
  const ImGuiIO& io = ImGui::GetIO();
  if (io.WantTextInput) return out;
  // ImGui 1.86 indexes io.KeysDown by the backend's key codes: GLFW's.
  const bool plain = !io.KeyCtrl && !io.KeyAlt && !io.KeySuper;
  for (const ShortcutInfo& s : shortcut_list())
    if ((s.ctrl ? io.KeyCtrl : plain) && ImGui::IsKeyPressed(s.key, s.repeat)) out.push_back(s.shortcut);
  return out;
}

MenuBarAction draw_menu_bar(const MenuBarView& v) {
  MenuBarAction a;
  if (!ImGui::BeginMainMenuBar()) return a;
  if (ImGui::BeginMenu("File")) {
    if (ImGui::MenuItem("Open scene...", shortcut_info(Shortcut::kOpen).keys)) a.open_scene = true;
    if (ImGui::MenuItem("Open model...")) a.open_model = true;
    if (ImGui::BeginMenu("Recent scenes", v.recent && !v.recent->scenes.empty())) {
      for (const std::string& r : v.recent->scenes)
        if (ImGui::MenuItem(r.c_str())) a.recent_scene = r;
      ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("Recent models", v.recent && !v.recent->models.empty())) {
      for (const std::string& r : v.recent->models)
        if (ImGui::MenuItem(r.c_str())) a.recent_model = r;
      ImGui::EndMenu();
    }
    ImGui::Separator();
    if (ImGui::MenuItem("Save screenshot", shortcut_info(Shortcut::kScreenshot).keys)) a.screenshot = true;
    ImGui::TextDisabled("screenshots and plots go to %s", v.output_dir.c_str());
    ImGui::Separator();
    if (ImGui::MenuItem("Quit")) a.quit = true;
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Help")) {
    ImGui::TextDisabled("Keyboard (not while typing in a field)");
    for (const ShortcutInfo& s : shortcut_list()) ImGui::MenuItem(s.what, s.keys, false, false);
    ImGui::Separator();
    ImGui::TextDisabled("Mouse");
    ImGui::MenuItem("drop a scene or model folder on the window: opens it", nullptr, false, false);
    ImGui::MenuItem("  (another folder: the folder picker opens there)", nullptr, false, false);
    ImGui::MenuItem("plots: hover reads the nearest point", nullptr, false, false);
    ImGui::MenuItem("plots: wheel zooms x, drag pans, double-click resets", nullptr, false, false);
    ImGui::MenuItem("plots: right-click saves PNG / CSV", nullptr, false, false);
    ImGui::MenuItem("3D view: drag orbits, right-drag pans, wheel zooms", nullptr, false, false);
    ImGui::Separator();
    ImGui::TextDisabled("UI scale %.2f (--ui-scale overrides the monitor's)", v.ui_scale);
    ImGui::EndMenu();
  }
  ImGui::EndMainMenuBar();
  return a;
}

}  // namespace scr::ui
