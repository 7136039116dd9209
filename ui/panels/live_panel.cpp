#include "panels/live_panel.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "panels/plot.h"
#include "panels/ransac_panel.h"

namespace scr::ui {

LiveAction draw_live_panel(const LiveView& view, LivePanelState& st, CoordinateSource& source, bool has_model) {
  LiveAction a;
  const bool active = view.running;
  ImGui::BeginDisabled(active);
  draw_source_editor(source, has_model);
  if (view.sequences && !view.sequences->empty()) {
    ImGui::SetNextItemWidth(140);
    st.sequence = std::clamp(st.sequence, 0, static_cast<int>(view.sequences->size()) - 1);
    if (ImGui::BeginCombo("test sequence", (*view.sequences)[st.sequence].c_str())) {
      for (int i = 0; i < static_cast<int>(view.sequences->size()); ++i)
        if (ImGui::Selectable((*view.sequences)[i].c_str(), i == st.sequence)) {
          st.sequence = i;
          a.sequence_changed = true;
        }
      ImGui::EndCombo();
    }
    ImGui::SameLine();
  }
  int pace = st.realtime ? 1 : 0;
  ImGui::RadioButton("as fast as possible", &pace, 0);
  ImGui::SameLine();
  ImGui::RadioButton("real time (30 Hz)", &pace, 1);
  st.realtime = pace == 1;
  ImGui::EndDisabled();

  ImGui::BeginDisabled(!view.can_start && !active);
  if (!active) {
    if (ImGui::Button("Play")) a.play = true;
  } else if (view.paused) {
    if (ImGui::Button("Resume")) a.resume = true;
  } else if (ImGui::Button("Pause")) {
    a.pause = true;
  }
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!active);
  if (ImGui::Button("Stop")) a.stop = true;
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::TextUnformatted(active ? (view.paused ? "paused" : "playing") : view.finished ? "finished" : "idle");
  if (!view.can_start && !active && !view.hint.empty()) {
    ImGui::SameLine();
    ImGui::TextDisabled("%s", view.hint.c_str());
  }
  if (!view.error.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.5f, 0.4f, 1.0f));
    ImGui::TextWrapped("%s", view.error.c_str());
    ImGui::PopStyleColor();
  }
  if (view.frame_count > 0) {
    ImGui::SetNextItemWidth(-1);
    int pos = std::clamp(st.position, 0, view.frame_count - 1);
    if (ImGui::SliderInt("##scrub", &pos, 0, view.frame_count - 1, "frame %d")) {
      st.position = pos;
      a.scrub = pos;
    }
    if (ImGui::IsItemDeactivatedAfterEdit()) {
      a.scrub = st.position;
      a.scrub_released = true;
    }
  }
  const LiveStats& s = view.stats;
  ImGui::Text("%d / %d frames localised: %.1f fps (last 2 s: %.1f, pipeline %.1f), %d dropped", s.frames,
              view.frame_count, s.fps, s.recent_fps, s.pipeline_fps, view.dropped);
  ImGui::Text("per frame: load %.1f ms, network %.1f ms, solver %.1f ms", s.mean_load_ms, s.mean_network_ms,
              s.mean_solver_ms);
  ImGui::Text("running accuracy: %.1f%% within 5 cm / 5 deg (%d of %d), median %.2f deg / %.1f cm",
              s.frames ? 100.0 * s.within / s.frames : 0.0, s.within, s.frames, s.median_rotation_deg,
              s.median_translation_m * 100);

  // The shown frame and the error curves.
  const LiveFrame* cur = nullptr;
  if (view.results && st.position >= 0 && st.position < static_cast<int>(view.results->size()) &&
      (*view.results)[st.position])
    cur = &*(*view.results)[st.position];
  ImGui::BeginGroup();
  if (view.current && !view.current->empty()) {
    const float w = 200.0f * ImGui::GetFontSize() / 13.0f;  // at the UI scale
    const float h = w * view.current->height() / std::max(1, view.current->width());
    ImGui::Image(view.current->imgui_id(), ImVec2(w, h));
  }
  if (cur) {
    const FrameEvaluation& e = cur->evaluation;
    if (!cur->error.empty())
      ImGui::TextWrapped("%s: %s", cur->id.name().c_str(), cur->error.c_str());
    else if (e.success)
      ImGui::Text("%s: %.2f deg, %.1f cm, %d inliers", cur->id.name().c_str(), e.rotation_deg, e.translation_m * 100,
                  e.inliers);
    else
      ImGui::Text("%s: no pose", cur->id.name().c_str());
  }
  ImGui::EndGroup();
  // The curves beside the frame where they have room (else below it, e.g. at a large UI scale).
  const float beside = ImGui::GetContentRegionAvail().x - ImGui::GetItemRectSize().x - ImGui::GetStyle().ItemSpacing.x;
  if (beside > 20 * ImGui::GetFontSize()) ImGui::SameLine();
  ImGui::BeginGroup();
  std::vector<double> x, rot, trans;
  if (view.results)
    for (const auto& r : *view.results)
      if (r) {
        x.push_back(r->position);
        rot.push_back(r->evaluation.success ? r->evaluation.rotation_deg : NAN);
        trans.push_back(r->evaluation.success ? r->evaluation.translation_m : NAN);
      }
  PlotOptions po;
  po.height_px = 90;
  po.y_from_zero = true;
  po.y_format = "%.3g cm";
  po.y_scale = 100;
  po.x_label = "frame";
  draw_plot("translation error along the sequence", {{"translation", x, trans, IM_COL32(255, 220, 0, 255)}}, po);
  po.y_format = "%.3g deg";
  po.y_scale = 1;
  draw_plot("rotation error along the sequence", {{"rotation", x, rot, IM_COL32(120, 200, 255, 255)}}, po);
  ImGui::EndGroup();
  return a;
}

}  // namespace scr::ui
