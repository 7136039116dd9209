// The Studio's main menu bar (File: open a scene / model through the folder picker, recent items, screenshot,
// quit; Help: the keyboard shortcuts and the mouse's gestures) and its keyboard shortcuts: one table,
// shortcut_list(), which the Help menu lists and pressed_shortcuts() reads.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "vis/recent_scenes.h"

namespace scr::ui {

enum class Shortcut { kPlayPause, kPreviousFrame, kNextFrame, kOpen, kScreenshot };
struct ShortcutInfo {
  Shortcut shortcut;
  const char* name;  // for the input script: "space", "left", "right", "ctrl+o", "ctrl+s"
  const char* keys;  // as the Help menu shows them
  const char* what;
  int key;      // GLFW key code
  bool ctrl;    // with Ctrl (else without Ctrl, Alt, Super)
  bool repeat;  // repeats while held
};
const std::vector<ShortcutInfo>& shortcut_list();
const ShortcutInfo& shortcut_info(Shortcut shortcut);
std::optional<Shortcut> parse_shortcut(const std::string& name);  // by ShortcutInfo::name

// The shortcuts pressed this frame; none while a text field has the keyboard (io.WantTextInput).
std::vector<Shortcut> pressed_shortcuts();

struct MenuBarView {
  const RecentItems* recent = nullptr;
  std::string output_dir;  // where screenshots and saved plots go (shown in the File menu)
  float ui_scale = 1;
};
struct MenuBarAction {
  bool open_scene = false, open_model = false, screenshot = false, quit = false;
  std::optional<std::string> recent_scene, recent_model;
};
// Draws the bar (BeginMainMenuBar: it takes its height off the work area, see work_area()).
MenuBarAction draw_menu_bar(const MenuBarView& view);

}  // namespace scr::ui
