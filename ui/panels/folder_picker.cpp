#include "panels/folder_picker.h"

#include <imgui.h>

#include <algorithm>

namespace scr::ui {
namespace {

constexpr const char* kPopup = "Open folder##folder_picker";

ImVec4 mark_color(FolderKind k) {
  const unsigned char* c = k == FolderKind::kScene ? kSceneMarkRgb : kModelMarkRgb;
  return ImVec4(c[0] / 255.0f, c[1] / 255.0f, c[2] / 255.0f, 1.0f);
}

}  // namespace

std::optional<fs::path> draw_folder_picker(FolderPickerState& st, const std::vector<std::string>& recent,
                                           const std::vector<PickerAction>& scripted) {
  if (!st.open) return std::nullopt;
  if (st.popup_pending) {
    ImGui::OpenPopup(kPopup);
    st.popup_pending = false;
  }
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(ImVec2(vp->WorkPos.x + vp->WorkSize.x * 0.5f, vp->WorkPos.y + vp->WorkSize.y * 0.5f),
                          ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowSize(ImVec2(std::min(vp->WorkSize.x * 0.9f, 60 * ImGui::GetFontSize()),
                                  std::min(vp->WorkSize.y * 0.85f, 40 * ImGui::GetFontSize())),
                           ImGuiCond_Appearing);
  std::vector<PickerAction> actions;
  using K = PickerAction::Kind;
  if (!ImGui::BeginPopupModal(kPopup, nullptr, ImGuiWindowFlags_NoSavedSettings)) {
    st.open = false;  // closed by ImGui (e.g. another modal took over)
    return std::nullopt;
  }
  const bool scene = st.purpose == FolderKind::kScene;
  ImGui::TextUnformatted(scene ? "Open a scene folder (7-Scenes layout, or one made by `scr synth`)"
                               : "Open a model folder (model.json + weights.pt)");
  if (ImGui::ArrowButton("##up", ImGuiDir_Up)) actions.push_back({K::kUp, ""});
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("the folder above");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(-4 * ImGui::GetFontSize());
  if (ImGui::InputText("##picker_path", st.path, sizeof st.path, ImGuiInputTextFlags_EnterReturnsTrue))
    actions.push_back({K::kGo, st.path});
  ImGui::SameLine();
  if (ImGui::Button("Go")) actions.push_back({K::kGo, st.path});

  // The subfolders; marks on the right.
  const float footer = ImGui::GetFrameHeightWithSpacing() * 2 +
                       ImGui::GetTextLineHeightWithSpacing() * (2 + std::min<size_t>(recent.size(), 5));
  ImGui::BeginChild("##picker_list", ImVec2(0, -footer), true);
  const float right = ImGui::GetContentRegionAvail().x;
  for (size_t i = 0; i < st.listing.folders.size(); ++i) {
    const FolderEntry& e = st.listing.folders[i];
    ImGui::PushID(static_cast<int>(i));
    if (ImGui::Selectable(e.name.c_str(), st.selected == static_cast<int>(i), ImGuiSelectableFlags_AllowDoubleClick)) {
      actions.push_back({K::kSelect, e.name});
      if (ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left))
        actions.push_back(e.kind == FolderKind::kPlain ? PickerAction{K::kEnter, e.name}
                                                       : PickerAction{K::kChoose, ""});
    }
    if (e.kind != FolderKind::kPlain) {
      const char* mark = folder_kind_name(e.kind);
      ImGui::SameLine(std::max(0.0f, right - ImGui::CalcTextSize(mark).x - 4));
      ImGui::TextColored(mark_color(e.kind), "%s", mark);
    }
    ImGui::PopID();
  }
  if (st.listing.folders.empty()) ImGui::TextDisabled("(no subfolders)");
  ImGui::EndChild();
  ImGui::TextDisabled("%d files not listed, %d hidden entries", st.listing.files, st.listing.hidden);
  ImGui::SameLine();
  if (ImGui::Checkbox("show hidden", &st.show_hidden)) actions.push_back({K::kGo, st.listing.dir.string()});

  // Recent items of the picker's kind: a click opens one.
  ImGui::TextUnformatted(scene ? "Recent scenes" : "Recent models");
  if (recent.empty()) ImGui::TextDisabled("(none yet)");
  for (size_t i = 0; i < std::min<size_t>(recent.size(), 5); ++i) {
    ImGui::PushID(1000 + static_cast<int>(i));
    if (ImGui::Selectable(recent[i].c_str())) actions.push_back({K::kChooseRecent, recent[i]});
    ImGui::PopID();
  }
  if (!st.error.empty()) ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", st.error.c_str());
  const bool has_selection = st.selected >= 0 && st.selected < static_cast<int>(st.listing.folders.size());
  const std::string target = has_selection ? st.listing.folders[st.selected].name : st.listing.dir.filename().string();
  if (ImGui::Button(("Open " + target).c_str())) actions.push_back({K::kChoose, ""});
  ImGui::SameLine();
  if (ImGui::Button("Cancel") || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape)))
    actions.push_back({K::kCancel, ""});

  actions.insert(actions.end(), scripted.begin(), scripted.end());
  std::optional<fs::path> chosen;
  for (const PickerAction& a : actions) {
    if (!st.open) break;
    if (auto c = apply_picker_action(st, a)) chosen = c;
  }
  if (!st.open) ImGui::CloseCurrentPopup();
  ImGui::EndPopup();
  return chosen;
}

}  // namespace scr::ui
