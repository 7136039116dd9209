// The Studio's default window layout for a given work area (it fits 1280x800 and 1920x1080): scene browser
// on the left, image panels across the top, 3D view and training panel below. ImGui's ini file keeps the
// user's own arrangement; the default applies to windows it does not know (and always in screenshot runs).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace scr::ui {

struct PanelRect {
  float x = 0, y = 0, w = 100, h = 100;
};

struct StudioLayout {
  PanelRect scene, images, view3d, training;
};

// `x, y, w, h`: the work area in pixels (the main viewport minus the status bar).
StudioLayout default_layout(float x, float y, float w, float h);

// The layout of `--panel ransac|inspector|live`: the tool on the left, the image panels top right and the
// 3D view bottom right (the tool's frame and cameras are shown there).
struct ToolLayout {
  PanelRect tool, images, view3d;
};
ToolLayout tool_layout(float x, float y, float w, float h);

// The Studio's tools, in the order of the Tools window's tabs. tool_list() is the one list of them: their
// names (--tool, --panel, --state-json), tab labels and window titles.
enum class Tool { kTraining, kAugment, kRansac, kInspector, kLive };
struct ToolInfo {
  Tool tool;
  const char* name;   // "training", "augment", "ransac", "inspector", "live"
  const char* tab;    // the Tools window's tab label
  const char* title;  // the window's title with --panel TOOL
  bool with_views;    // --panel TOOL shows the image panels and the 3D view beside it
};
const std::vector<ToolInfo>& tool_list();
const ToolInfo& tool_info(Tool tool);
std::optional<Tool> parse_tool(const std::string& name);
std::string tool_names(const char* separator);  // "training, augment, ransac, inspector, live"

// What the window shows (--panel): everything (all), one panel (scene, images, 3d) or one tool.
struct PanelChoice {
  enum class Kind { kAll, kScene, kImages, k3d, kTool } kind = Kind::kAll;
  Tool tool = Tool::kTraining;  // with kTool
  std::string name() const;     // as --panel takes it
  bool is(Tool t) const { return kind == Kind::kTool && tool == t; }
  // A tool shown with the image panels and the 3D view beside it (--panel ransac | inspector | live).
  bool tool_view() const { return kind == Kind::kTool && tool_info(tool).with_views; }
};
// "all" | "scene" | "images" | "3d" | a tool's name; nullopt for others.
std::optional<PanelChoice> parse_panel(const std::string& name);

// A rectangle on screen, in framebuffer pixels from the top left (what a panel drew where; for --state-json).
struct ScreenRect {
  float x = 0, y = 0, w = 0, h = 0;
};

// The main viewport's work area as built so far this frame: without the main menu bar once it is drawn (the
// viewport's WorkPos catches up only in the next frame).
PanelRect work_area();

// Places the next ImGui window at `r` (`always`: every frame, else only when the ini has no entry).
void place_next_window(const PanelRect& r, bool always);

}  // namespace scr::ui
