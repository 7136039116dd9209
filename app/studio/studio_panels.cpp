// scr-studio's shared panels (scene browser, images, 3D view, the tools' window, status bar): what each is
// handed from the context and the app's shown state, and what its actions do. The panels themselves are in ui/.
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
  if (show(Kind::kScene)) draw_scene_panel(single ? full : layout.scene, fixed, flags);
  if (show(Kind::kImages)) draw_images_panel(single ? (tool_view ? tools.images : full) : layout.images, fixed, flags);
  if (show(Kind::k3d)) draw_view3d(single ? (tool_view ? tools.view3d : full) : layout.view3d, fixed, flags);
  if (!single || panel.kind == Kind::kTool)
    draw_tools(!single ? layout.training : tool_view ? tools.tool : full, fixed, flags);
  draw_status();
  // The picker (a modal over everything), the keys, the plots' saves (every plot has drawn).
  std::vector<ui::PickerAction> scripted;
  scripted.swap(scripted_picker_);
  if (auto chosen = ui::draw_folder_picker(
          picker_, picker_.purpose == ui::FolderKind::kScene ? recent_.scenes : recent_.models, scripted)) {
    if (picker_.purpose == ui::FolderKind::kScene)
      open_scene(chosen->string());
    else
      load_model(*chosen);
  }
  handle_shortcuts();
  take_plot_saves();
  plots_ = ui::plot_records();
}

void StudioApp::draw_scene_panel(const ui::PanelRect& rect, bool fixed, int flags) {
  ui::place_next_window(rect, fixed);
  if (ImGui::Begin("Scene", nullptr, flags)) {
    ui::SceneBrowserView view;
    view.summary = &ctx_.summary;
    view.recent = &recent_.scenes;
    view.open_error = open_error_;
    const auto& frame = ctx_.frame;
    if (ctx_.requested_frame && (!frame || !(frame->id == *ctx_.requested_frame)))
      view.frame_status = "loading " + ctx_.requested_frame->name() + " ...";
    else if (frame && !frame->error.empty())
      view.frame_status = "cannot show this frame: " + frame->error;
    if (geometry_) {
      char buf[200];
      std::snprintf(buf, sizeof buf, "point cloud: %zu points from %d/%d training frames%s%s", geometry_->point_count(),
                    geometry_->frames_used, geometry_->frames_total, geometry_->complete ? "" : " (loading)",
                    geometry_->frames_skipped ? ", some frames unreadable" : "");
      view.geometry_status = buf;
    } else if (ctx_.scene) {
      view.geometry_status = "point cloud: loading ...";
    }
    for (const FrameId& id : filmstrip_ids_) {
      auto it = thumbnails_.find(id.name());
      view.filmstrip.push_back({id, it == thumbnails_.end() ? nullptr : it->second.get()});
    }
    ui::SceneBrowserAction a = ui::draw_scene_browser(view, ctx_.browser);
    if (a.open) open_scene(*a.open);
    if (a.browse) open_picker(ui::FolderKind::kScene, picker_start(ui::FolderKind::kScene));
    if (a.frame_changed) {
      ctx_.browsed_since_training = true;
      on_frame_selected();
    }
  }
  ImGui::End();
}

void StudioApp::draw_images_panel(const ui::PanelRect& rect, bool fixed, int flags) {
  ui::place_next_window(rect, fixed);
  if (ImGui::Begin("Images", nullptr, flags)) {
    ui::ImagesView view;
    const auto& frame = ctx_.frame;
    view.frame_name = ctx_.requested_frame ? ctx_.requested_frame->name() : "";
    if (frame && frame->frame) {
      view.frame_name = frame->id.name();
      view.color = frame->frame->color;
      view.depth_m = frame->depth_m;
      view.ground_truth = frame->frame->coords;
    } else if (frame && !frame->error.empty()) {
      ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.5f, 0.4f, 1.0f));
      ImGui::TextWrapped("%s: %s", frame->id.name().c_str(), frame->error.c_str());
      ImGui::PopStyleColor();
    }
    view.color_tex = &tex_.color;
    view.depth_tex = &tex_.depth;
    view.ground_truth_tex = &tex_.ground_truth;
    view.depth_lo_m = tex_.depth_lo;
    view.depth_hi_m = tex_.depth_hi;
    view.coords_note =
        geometry_ && geometry_->complete ? "over the scene's box" : "over this frame's box (cloud loading)";
    const ShownPrediction& p = prediction_;
    if (p.frame && !p.frame->coords.empty()) {
      view.prediction_label = p.label;
      view.predicted = p.frame->coords;
      view.prediction_truth = p.truth;  // computed with the error image, not every frame
      view.error_m = p.error_m;
      view.predicted_tex = &tex_.predicted;
      view.error_tex = p.error_m.empty() ? nullptr : &tex_.error;
      view.median_error_m = p.median_error_m;
    }
    view.prediction_hint =
        ctx_.model_loading
            ? "loading model ..."
            : "Load a model (Training > Model folders, or --model) or start training to see predictions.";
    ui::draw_images_panel(view, images_state_);
    if (images_state_.error_range_changed) refresh_coordinate_images();
  }
  ImGui::End();
}

void StudioApp::draw_view3d(const ui::PanelRect& rect, bool fixed, int flags) {
  ui::place_next_window(rect, fixed);
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(4, 4));
  if (ImGui::Begin("3D view", nullptr, flags)) {
    ui::View3DInfo info;
    info.bounds = coordinate_bounds();
    if (geometry_) info.up = geometry_->up;
    info.cloud_points = renderer_.point_count(ui::PointSlot::kCloud);
    info.frame_points = renderer_.point_count(ui::PointSlot::kFrameGroundTruth);
    info.predicted_points = renderer_.point_count(ui::PointSlot::kFramePredicted);
    if (ctx_.scene && (!geometry_ || !geometry_->complete)) info.status = "loading point cloud ...";
    info.export_note = export_ply_note();
    const ui::View3DAction a = ui::draw_view3d_panel(renderer_, view3d_, info);
    if (a.export_dir) export_ply_to(*a.export_dir);
  }
  ImGui::End();
  ImGui::PopStyleVar();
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
