#include "panels/inspector_panel.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "panels/ransac_panel.h"

namespace scr::ui {
namespace {

void value_or_dash(const char* format, double v) {
  if (std::isfinite(v))
    ImGui::Text(format, v);
  else
    ImGui::TextDisabled("-");
}

void figure(const char* title, const GlTexture* tex, float w) {
  ImGui::BeginGroup();
  ImGui::TextUnformatted(title);
  if (tex && !tex->empty()) {
    const float h = w * tex->height() / std::max(1, tex->width());
    ImGui::Image(tex->imgui_id(), ImVec2(w, h));
  } else {
    ImGui::Dummy(ImVec2(w, 20));
    ImGui::TextDisabled("no coordinate errors (no network)");
  }
  ImGui::EndGroup();
}

}  // namespace

InspectorAction draw_inspector(const InspectorView& view, InspectorState& st, CoordinateSource& source,
                               InspectorDrawn* drawn) {
  InspectorAction a;
  ImGui::BeginDisabled(view.busy);
  draw_source_editor(source, view.has_model);
  ImGui::SetNextItemWidth(90);
  ImGui::InputInt("test frames (0: all; model only)", &st.max_frames);
  st.max_frames = std::max(0, st.max_frames);
  ImGui::EndDisabled();
  ImGui::BeginDisabled(view.busy || !view.has_scene || (!source.oracle && !view.has_model));
  if (ImGui::Button("Evaluate")) a.evaluate = true;
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!view.busy);
  if (ImGui::Button("Cancel")) a.cancel = true;
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!view.rows || view.rows->empty());
  if (ImGui::Button("worst first")) a.worst_first = true;
  ImGui::EndDisabled();
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("failed frames first, then the largest of rotation / 5 deg and translation / 5 cm");
  ImGui::SameLine();
  if (view.busy) {
    char overlay[64];
    std::snprintf(overlay, sizeof overlay, "%d / %d frames", view.done, view.total);
    ImGui::ProgressBar(view.total > 0 ? static_cast<float>(view.done) / view.total : 0.0f, ImVec2(-1, 0), overlay);
  } else if (!source.oracle && !view.has_model) {
    ImGui::TextDisabled("load a model, or choose ground truth as the source");
  } else {
    ImGui::NewLine();
  }
  const InspectorRun* run = view.run;
  if (run && !run->error.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.5f, 0.4f, 1.0f));
    ImGui::TextWrapped("evaluation: %s", run->error.c_str());
    ImGui::PopStyleColor();
  }
  if (!run || !view.rows) {
    if (!view.notice.empty()) ImGui::TextWrapped("%s", view.notice.c_str());
    return a;
  }
  const PoseSummary& s = run->summary;
  ImGui::Text("%s, %s: %d frames%s, %.1f%% within 5 cm / 5 deg, median %.2f deg / %.1f cm, %.0f inliers, %.1f s",
              run->scene_name.c_str(), run->source_label.c_str(), s.frames, run->complete ? "" : " (cancelled)",
              s.within_share * 100, s.median_rotation_deg, s.median_translation_m * 100, s.mean_inliers,
              run->elapsed_s);
  ImGui::TextDisabled("sorted: %s; click a row to open the frame", st.sort_note.c_str());

  std::vector<InspectorRow>& rows = *view.rows;
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float fig_w = std::max(120.0f, (avail.x - 2 * ImGui::GetStyle().ItemSpacing.x) / 3);
  const float fig_h = fig_w * 400.0f / 640.0f + 2 * ImGui::GetTextLineHeightWithSpacing() + 30;
  const float table_h = std::max(120.0f, avail.y - fig_h);
  if (drawn) drawn->figure_width = fig_w;
  const ImGuiTableFlags flags = ImGuiTableFlags_Sortable | ImGuiTableFlags_SortTristate | ImGuiTableFlags_RowBg |
                                ImGuiTableFlags_Borders | ImGuiTableFlags_ScrollY | ImGuiTableFlags_SizingStretchProp;
  if (ImGui::BeginTable("##frames", 7, flags, ImVec2(0, table_h))) {
    ImGui::TableSetupScrollFreeze(0, 1);
    ImGui::TableSetupColumn("#", ImGuiTableColumnFlags_NoSort, 0.3f);
    ImGui::TableSetupColumn("frame", 0, 1.6f, static_cast<ImGuiID>(InspectorColumn::kFrame));
    ImGui::TableSetupColumn("rotation deg", 0, 1.0f, static_cast<ImGuiID>(InspectorColumn::kRotation));
    ImGui::TableSetupColumn("translation cm", 0, 1.0f, static_cast<ImGuiID>(InspectorColumn::kTranslation));
    ImGui::TableSetupColumn("inliers", 0, 0.8f, static_cast<ImGuiID>(InspectorColumn::kInliers));
    ImGui::TableSetupColumn("time ms", 0, 0.8f, static_cast<ImGuiID>(InspectorColumn::kTime));
    ImGui::TableSetupColumn("coord err cm", 0, 1.0f, static_cast<ImGuiID>(InspectorColumn::kCoordinates));
    ImGui::TableHeadersRow();
    if (ImGuiTableSortSpecs* specs = ImGui::TableGetSortSpecs()) {
      if (specs->SpecsDirty) {
        if (specs->SpecsCount > 0) {
          const ImGuiTableColumnSortSpecs& c = specs->Specs[0];
          const auto column = static_cast<InspectorColumn>(c.ColumnUserID);
          sort_rows(rows, column, c.SortDirection == ImGuiSortDirection_Descending);
          static const char* names[] = {"frame", "rotation", "translation", "inliers", "time", "coordinate error"};
          st.sort_note = std::string("by ") + names[static_cast<int>(column)] +
                         (c.SortDirection == ImGuiSortDirection_Descending ? ", descending" : ", ascending");
        }
        specs->SpecsDirty = false;
      }
    }
    ImGuiListClipper clipper;
    clipper.Begin(static_cast<int>(rows.size()));
    while (clipper.Step())
      for (int i = clipper.DisplayStart; i < clipper.DisplayEnd; ++i) {
        const InspectorRow& r = rows[i];
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        char label[32];
        std::snprintf(label, sizeof label, "%d##row%d", i + 1, i);
        const bool selected = st.selected == r.id.name();
        if (ImGui::Selectable(label, selected, ImGuiSelectableFlags_SpanAllColumns)) a.open_row = i;
        if (drawn && i == 0) {
          const ImVec2 p = ImGui::GetItemRectMin(), q = ImGui::GetItemRectMax();
          drawn->first_row = {p.x, p.y, q.x - p.x, q.y - p.y};
        }
        if (drawn) ++drawn->rows_drawn;
        ImGui::TableNextColumn();
        const ImVec4 color = !r.success ? ImVec4(1.0f, 0.45f, 0.4f, 1)
                             : r.within ? ImVec4(0.5f, 0.95f, 0.5f, 1)
                                        : ImVec4(0.95f, 0.95f, 0.95f, 1);
        ImGui::TextColored(color, "%s%s", r.id.name().c_str(), r.success ? "" : "  (failed)");
        ImGui::TableNextColumn();
        value_or_dash("%.2f", r.rotation_deg);
        ImGui::TableNextColumn();
        value_or_dash("%.1f", r.translation_m * 100);
        ImGui::TableNextColumn();
        ImGui::Text("%d", r.inliers);
        ImGui::TableNextColumn();
        ImGui::Text("%.1f", r.time_ms);
        ImGui::TableNextColumn();
        value_or_dash("%.1f", r.coord_median_m * 100);
      }
    ImGui::EndTable();
  }
  figure("Figure 3: rotation error", view.figure_rotation, fig_w);
  ImGui::SameLine();
  figure("Figure 3: translation error", view.figure_translation, fig_w);
  ImGui::SameLine();
  figure("Figure 4: coordinate error", view.figure_coordinates, fig_w);
  ImGui::SetNextItemWidth(std::max(80.0f, ImGui::GetContentRegionAvail().x - 110.0f));
  ImGui::InputText("##exportdir", st.export_dir, sizeof st.export_dir);
  ImGui::SameLine();
  if (ImGui::Button("Export PNG")) a.export_dir = std::string(st.export_dir);
  if (!view.notice.empty()) ImGui::TextWrapped("%s", view.notice.c_str());
  return a;
}

}  // namespace scr::ui
