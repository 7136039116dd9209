#include "panels/status_bar.h"

#include <imgui.h>

namespace scr::ui {

void draw_status_bar(const StatusInfo& info) {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  const float h = ImGui::GetFrameHeight() + 4;
  ImGui::SetNextWindowPos(ImVec2(vp->WorkPos.x, vp->WorkPos.y + vp->WorkSize.y - h));
  ImGui::SetNextWindowSize(ImVec2(vp->WorkSize.x, h));
  ImGuiWindowFlags flags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings |
                           ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav;
  ImGui::Begin("##status", nullptr, flags);
  ImGui::Text("scene: %s   |   model: %s   |   device: %s   |   frame %.1f ms", info.scene.c_str(), info.model.c_str(),
              info.device.c_str(), info.frame_ms);
  if (!info.message.empty()) {
    ImGui::SameLine();
    ImGui::TextColored(info.message_is_error ? ImVec4(1.0f, 0.55f, 0.4f, 1.0f) : ImVec4(0.65f, 0.65f, 0.7f, 1.0f),
                       "   %s", info.message.c_str());
  }
  ImGui::End();
}

}  // namespace scr::ui
