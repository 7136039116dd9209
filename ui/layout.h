// The Studio's default window layout for a given work area (it fits 1280x800 and 1920x1080): scene browser
// on the left, image panels across the top, 3D view and training panel below. ImGui's ini file keeps the
// user's own arrangement; the default applies to windows it does not know (and always in screenshot runs).
#pragma once

#include <string>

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

// Panel names of `--panel`: "all" | "scene" | "images" | "3d" | "training" | "augment" | "ransac" | "inspector" |
// "live". Returns false for others.
bool is_panel_name(const std::string& name);
// The tools (tabs of the Tools window in the full layout): "training", "augment", "ransac", "inspector", "live".
bool is_tool_name(const std::string& name);

// A rectangle on screen, in framebuffer pixels from the top left (what a panel drew where; for --state-json).
struct ScreenRect {
  float x = 0, y = 0, w = 0, h = 0;
};

// Places the next ImGui window at `r` (`always`: every frame, else only when the ini has no entry).
void place_next_window(const PanelRect& r, bool always);

}  // namespace scr::ui
