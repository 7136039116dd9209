#include "panels/layout.h"

#include <imgui.h>
#include <imgui_internal.h>  // ImGuiViewportP::GetBuildWorkRect

#include <algorithm>

namespace scr::ui {

PanelRect work_area() {
  const ImRect r = static_cast<ImGuiViewportP*>(ImGui::GetMainViewport())->GetBuildWorkRect();
  return {r.Min.x, r.Min.y, r.GetWidth(), r.GetHeight()};
}

StudioLayout default_layout(float x, float y, float w, float h) {
  StudioLayout l;
  const float gap = 4.0f;
  const float left_w = std::clamp(w * 0.22f, 260.0f, 380.0f);
  const float right_x = x + left_w + gap, right_w = w - left_w - gap;
  const float top_h = std::clamp(h * 0.36f, 200.0f, 420.0f);
  const float bottom_y = y + top_h + gap, bottom_h = h - top_h - gap;
  const float train_w = std::clamp(right_w * 0.42f, 360.0f, 640.0f);
  l.scene = {x, y, left_w, h};
  l.images = {right_x, y, right_w, top_h};
  l.view3d = {right_x, bottom_y, right_w - train_w - gap, bottom_h};
  l.training = {right_x + right_w - train_w, bottom_y, train_w, bottom_h};
  return l;
}

ToolLayout tool_layout(float x, float y, float w, float h) {
  ToolLayout l;
  const float gap = 4.0f;
  const float tool_w = std::clamp(w * 0.55f, 420.0f, std::max(420.0f, w - 300.0f));
  const float right_x = x + tool_w + gap, right_w = w - tool_w - gap;
  const float top_h = std::clamp(h * 0.34f, 160.0f, 400.0f);
  l.tool = {x, y, tool_w, h};
  l.images = {right_x, y, right_w, top_h};
  l.view3d = {right_x, y + top_h + gap, right_w, h - top_h - gap};
  return l;
}

const std::vector<ToolInfo>& tool_list() {
  static const std::vector<ToolInfo> tools = {
      {Tool::kTraining, "training", "Training", "Training", false},
      {Tool::kAugment, "augment", "Augmentation", "Augmentation lab", false},
      {Tool::kRansac, "ransac", "RANSAC", "RANSAC player", true},
      {Tool::kInspector, "inspector", "Inspector", "Failure inspector", true},
      {Tool::kLive, "live", "Live", "Live localisation", true},
  };
  return tools;
}

const ToolInfo& tool_info(Tool tool) {
  for (const ToolInfo& t : tool_list())
    if (t.tool == tool) return t;
  return tool_list().front();  // not reached: every Tool has an entry
}

std::optional<Tool> parse_tool(const std::string& name) {
  for (const ToolInfo& t : tool_list())
    if (name == t.name) return t.tool;
  return std::nullopt;
}

std::string tool_names(const char* separator) {
  std::string s;
  for (const ToolInfo& t : tool_list()) s += (s.empty() ? "" : separator) + std::string(t.name);
  return s;
}

std::string PanelChoice::name() const {
  switch (kind) {
    case Kind::kAll:
      return "all";
    case Kind::kScene:
      return "scene";
    case Kind::kImages:
      return "images";
    case Kind::k3d:
      return "3d";
    case Kind::kTool:
      return tool_info(tool).name;
  }
  return "all";
}

std::optional<PanelChoice> parse_panel(const std::string& name) {
  PanelChoice c;
  if (name == "all") return c;
  for (auto [text, kind] : {std::pair{"scene", PanelChoice::Kind::kScene},
                            std::pair{"images", PanelChoice::Kind::kImages}, std::pair{"3d", PanelChoice::Kind::k3d}})
    if (name == text) {
      c.kind = kind;
      return c;
    }
  if (auto t = parse_tool(name)) {
    c.kind = PanelChoice::Kind::kTool;
    c.tool = *t;
    return c;
  }
  return std::nullopt;
}

void place_next_window(const PanelRect& r, bool always) {
  ImGuiCond cond = always ? ImGuiCond_Always : ImGuiCond_FirstUseEver;
  ImGui::SetNextWindowPos(ImVec2(r.x, r.y), cond);
  ImGui::SetNextWindowSize(ImVec2(r.w, r.h), cond);
}

}  // namespace scr::ui
