#include "panels/scene_browser.h"

#include <imgui.h>

#include <algorithm>
#include <cstring>

namespace scr::ui {
namespace {

const std::vector<SequenceFrames>& split_of(const SceneSummary& s, int split) { return split == 0 ? s.train : s.test; }

void clamp_selection(const SceneSummary& s, SceneBrowserState& st) {
  const auto& seqs = split_of(s, st.split);
  if (seqs.empty()) {
    st.sequence = st.frame = 0;
    return;
  }
  st.sequence = std::clamp(st.sequence, 0, static_cast<int>(seqs.size()) - 1);
  st.frame = std::clamp(st.frame, 0, std::max(0, static_cast<int>(seqs[st.sequence].frames.size()) - 1));
}

}  // namespace

std::optional<FrameId> selected_frame(const SceneSummary& s, const SceneBrowserState& st) {
  const auto& seqs = split_of(s, st.split);
  if (st.sequence < 0 || st.sequence >= static_cast<int>(seqs.size())) return std::nullopt;
  const auto& frames = seqs[st.sequence].frames;
  if (st.frame < 0 || st.frame >= static_cast<int>(frames.size())) return std::nullopt;
  return frames[st.frame];
}

bool select_frame(const SceneSummary& s, SceneBrowserState& st, const FrameId& id) {
  for (int split = 0; split < 2; ++split) {
    const auto& seqs = split_of(s, split);
    for (size_t q = 0; q < seqs.size(); ++q)
      for (size_t k = 0; k < seqs[q].frames.size(); ++k)
        if (seqs[q].frames[k] == id) {
          st.split = split;
          st.sequence = static_cast<int>(q);
          st.frame = static_cast<int>(k);
          return true;
        }
  }
  return false;
}

SceneBrowserAction draw_scene_browser(const SceneBrowserView& view, SceneBrowserState& st) {
  SceneBrowserAction action;
  const SceneSummary& s = *view.summary;

  ImGui::TextUnformatted("Scene folder");
  const ImGuiStyle& style = ImGui::GetStyle();
  ImGui::SetNextItemWidth(-(ImGui::CalcTextSize("Open...").x + 4 * style.FramePadding.x + 2 * style.ItemSpacing.x));
  bool enter = ImGui::InputTextWithHint("##path", "/path/to/scene (7-Scenes, 12-Scenes, TUM RGB-D)", st.path,
                                        sizeof st.path, ImGuiInputTextFlags_EnterReturnsTrue);
  ImGui::SameLine();
  if (ImGui::Button("Open") || enter) action.open = std::string(st.path);
  ImGui::SameLine();
  if (ImGui::Button("...")) action.browse = true;
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("choose a folder (Ctrl+O)");
  if (view.recent && !view.recent->empty()) {
    ImGui::SetNextItemWidth(-1);
    if (ImGui::BeginCombo("##recent", "recent scenes...")) {
      for (const std::string& r : *view.recent)
        if (ImGui::Selectable(r.c_str())) {
          std::snprintf(st.path, sizeof st.path, "%s", r.c_str());
          action.open = r;
        }
      ImGui::EndCombo();
    }
  }
  if (!view.open_error.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.45f, 0.4f, 1.0f));
    ImGui::TextWrapped("%s", view.open_error.c_str());
    ImGui::PopStyleColor();
  }
  ImGui::Separator();
  if (s.path.empty()) {
    ImGui::TextWrapped(
        "No scene open. Type a folder above, or start with scr-studio --scene DIR "
        "(a 7-Scenes, 12-Scenes or TUM RGB-D scene, or one made by `scr synth`).");
    return action;
  }
  ImGui::Text("%s", s.name.c_str());
  ImGui::TextDisabled("%s", s.path.c_str());
  ImGui::Text("%s, registration %s", s.layout.c_str(), s.registration.c_str());
  if (!s.pose_files.empty()) ImGui::TextWrapped("ground truth: %s", s.pose_files.c_str());
  ImGui::TextWrapped("camera %s", s.camera.c_str());
  ImGui::Text("train %d frames, test %d frames", s.train_frames, s.test_frames);
  if (!view.geometry_status.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
    ImGui::TextWrapped("%s", view.geometry_status.c_str());
    ImGui::PopStyleColor();
  }
  ImGui::Separator();

  clamp_selection(s, st);
  const int old_split = st.split, old_seq = st.sequence, old_frame = st.frame;
  ImGui::TextUnformatted("Split");
  ImGui::SameLine();
  ImGui::RadioButton("train", &st.split, 0);
  ImGui::SameLine();
  ImGui::RadioButton("test", &st.split, 1);
  if (st.split != old_split) st.sequence = st.frame = 0;
  const auto& seqs = split_of(s, st.split);
  ImGui::TextUnformatted("Sequences");
  const float list_h =
      std::min(6, std::max(1, static_cast<int>(seqs.size()))) * ImGui::GetTextLineHeightWithSpacing() + 6;
  if (ImGui::BeginListBox("##sequences", ImVec2(-1, list_h))) {
    for (size_t q = 0; q < seqs.size(); ++q) {
      char label[128];
      std::snprintf(label, sizeof label, "%s  (%zu frames)", seqs[q].sequence.c_str(), seqs[q].frames.size());
      if (ImGui::Selectable(label, st.sequence == static_cast<int>(q))) {
        if (st.sequence != static_cast<int>(q)) st.frame = 0;
        st.sequence = static_cast<int>(q);
      }
    }
    ImGui::EndListBox();
  }
  clamp_selection(s, st);
  const int count = seqs.empty() ? 0 : static_cast<int>(seqs[st.sequence].frames.size());
  if (count > 0) {
    ImGui::TextUnformatted("Frame");
    if (ImGui::ArrowButton("##prev", ImGuiDir_Left)) st.frame = std::max(0, st.frame - 1);
    ImGui::SameLine();
    ImGui::SetNextItemWidth(-ImGui::GetFrameHeight() - ImGui::GetStyle().ItemSpacing.x);
    ImGui::SliderInt("##frame", &st.frame, 0, count - 1, "%d");
    ImGui::SameLine();
    if (ImGui::ArrowButton("##next", ImGuiDir_Right)) st.frame = std::min(count - 1, st.frame + 1);
    ImGui::Checkbox("play", &st.playing);
    ImGui::SameLine();
    if (auto id = selected_frame(s, st)) ImGui::Text("%s  (%d / %d)", id->name().c_str(), st.frame + 1, count);
    if (!view.frame_status.empty()) {
      ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.6f, 0.4f, 1.0f));
      ImGui::TextWrapped("%s", view.frame_status.c_str());
      ImGui::PopStyleColor();
    }
    // Filmstrip: the neighbouring frames as thumbnails; a click selects one.
    if (!view.filmstrip.empty()) {
      ImGui::Separator();
      const float avail = ImGui::GetContentRegionAvail().x;
      const int n = static_cast<int>(view.filmstrip.size());
      const float spacing = ImGui::GetStyle().ItemSpacing.x;
      const float tw = std::max(24.0f, (avail - spacing * (n - 1)) / n - 2);
      for (int i = 0; i < n; ++i) {
        const FilmstripItem& item = view.filmstrip[i];
        if (i) ImGui::SameLine();
        ImGui::PushID(i);
        const bool current = selected_frame(s, st) && *selected_frame(s, st) == item.id;
        const float th = item.thumbnail && item.thumbnail->width() > 0
                             ? tw * item.thumbnail->height() / item.thumbnail->width()
                             : tw * 0.75f;
        ImGui::PushStyleColor(ImGuiCol_Button, current ? ImVec4(0.9f, 0.7f, 0.2f, 1) : ImVec4(0.2f, 0.2f, 0.24f, 1));
        bool clicked = item.thumbnail ? ImGui::ImageButton(item.thumbnail->imgui_id(), ImVec2(tw, th), ImVec2(0, 0),
                                                           ImVec2(1, 1), 1)
                                      : ImGui::Button("...", ImVec2(tw + 2, th + 2));
        ImGui::PopStyleColor();
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", item.id.name().c_str());
        if (clicked) {
          const auto& frames = seqs[st.sequence].frames;
          for (int k = 0; k < count; ++k)
            if (frames[k] == item.id) st.frame = k;
        }
        ImGui::PopID();
      }
    }
  }
  action.frame_changed = st.split != old_split || st.sequence != old_seq || st.frame != old_frame;
  return action;
}

}  // namespace scr::ui
