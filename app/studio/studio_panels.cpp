// scr-studio's window: where each panel goes (the browse view's scene browser, images and 3D view, the tools'
// window, the status bar), what the tools' window and the status bar are handed, and what their actions do.
// The panels themselves are in ui/.
#include <imgui.h>

#include "panels/folder_picker.h"
#include "panels/status_bar.h"
#include "studio_app.h"

namespace scr::studio {

void StudioApp::draw_panels() {
  draw_menu_and_picker();  // first: the menu bar takes its height off the work area
  const ui::PanelRect work = ui::work_area();
  const float status_h = ImGui::GetFrameHeight() + 4;
  const ui::StudioLayout layout = ui::default_layout(work.x, work.y, work.w, work.h - status_h - 2);
  using Kind = ui::PanelChoice::Kind;
  const ui::PanelChoice& panel = ctx_.options.panel;
  const bool single = panel.kind != Kind::kAll;
  const ui::PanelRect full{work.x, work.y, work.w, work.h - status_h - 2};
  const bool fixed = ctx_.options.screenshot || single;
  const ImGuiWindowFlags flags =
      fixed ? ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse : 0;
  // --panel ransac|inspector|live: the tool with the image panels and the 3D view beside it.
  const bool tool_view = panel.tool_view();
  const ui::ToolLayout tools = ui::tool_layout(full.x, full.y, full.w, full.h);
  auto show = [&](Kind kind) {
    return !single || panel.kind == kind || (tool_view && (kind == Kind::kImages || kind == Kind::k3d));
  };
  if (show(Kind::kScene)) {
    const ui::SceneBrowserAction a =
        browse_->draw_scene_panel(single ? full : layout.scene, fixed, flags, recent_.scenes, open_error_);
    if (a.open) open_scene(*a.open);
    if (a.browse) open_picker(ui::FolderKind::kScene, picker_start(ui::FolderKind::kScene));
  }
  if (show(Kind::kImages))
    browse_->draw_images_panel(single ? (tool_view ? tools.images : full) : layout.images, fixed, flags);
  if (show(Kind::k3d)) browse_->draw_view3d(single ? (tool_view ? tools.view3d : full) : layout.view3d, fixed, flags);
  if (!single || panel.kind == Kind::kTool)
    draw_tools(!single ? layout.training : tool_view ? tools.tool : full, fixed, flags);
  draw_status();
  // The picker (a modal over everything), the keys, the plots' saves (every plot has drawn).
  std::vector<ui::PickerAction> scripted;
  scripted.swap(desktop_.scripted_picker);
  ui::FolderPickerState& picker = desktop_.picker;
  if (auto chosen = ui::draw_folder_picker(
          picker, picker.purpose == ui::FolderKind::kScene ? recent_.scenes : recent_.models, scripted)) {
    if (picker.purpose == ui::FolderKind::kScene)
      open_scene(chosen->string());
    else
      load_model(*chosen);
  }
  handle_shortcuts();
  take_plot_saves();
  desktop_.plots = ui::plot_records();
}

// The tools: tabs of one window in the full layout, or one tool filling its place with --panel TOOL.
void StudioApp::draw_tools(const ui::PanelRect& rect, bool fixed, int flags) {
  const ui::PanelChoice& panel = ctx_.options.panel;
  ui::place_next_window(rect, fixed);
  if (panel.kind == ui::PanelChoice::Kind::kTool) {
    if (ImGui::Begin(ui::tool_info(panel.tool).title, nullptr, flags))
      for (auto& t : tools_)
        if (t->id() == panel.tool) t->draw();
    ImGui::End();
    return;
  }
  if (ImGui::Begin("Tools", nullptr, flags)) {
    if (ImGui::BeginTabBar("##tools")) {
      for (auto& t : tools_) {
        const ui::ToolInfo& info = ui::tool_info(t->id());
        const ImGuiTabItemFlags tf = frames_ <= 1 && ctx_.options.tool == t->id() ? ImGuiTabItemFlags_SetSelected : 0;
        if (ImGui::BeginTabItem(info.tab, nullptr, tf)) {
          if (ctx_.active_tool != t->id()) {
            ctx_.active_tool = t->id();
            refresh_lines();
          }
          t->draw();
          ImGui::EndTabItem();
        }
      }
      ImGui::EndTabBar();
    }
  }
  ImGui::End();
}

void StudioApp::draw_status() {
  ui::StatusInfo status;
  status.scene = ctx_.scene ? ctx_.summary.name : "(no scene)";
  const ui::TrainingHistory& history = training_->history();
  if (ctx_.model)
    status.model = ctx_.model_dir.filename().string();
  else if (training_->has_session())
    status.model = "training run, step " + std::to_string(history.last_step);
  if (ctx_.model)
    status.device = ctx_.model->device();
  else if (training_->has_session())
    status.device = training_->device();
  else
    status.device = cuda_ ? "cuda available" : "cpu";
  status.frame_ms = frame_ms_avg_;
  if (!open_error_.empty())
    status.message = open_error_;
  else if (ctx_.frame && !ctx_.frame->error.empty())
    status.message = ctx_.frame->error;
  else if (history.outcome.rfind("failed", 0) == 0)
    status.message = "training " + history.outcome;
  else {
    status.message = ctx_.notice;
    status.message_is_error = ctx_.notice_error;
  }
  ui::draw_status_bar(status);
}

}  // namespace scr::studio
