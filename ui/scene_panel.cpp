#include "scene_panel.h"

#include <imgui.h>

#include <algorithm>

namespace scr::ui {

void draw_scene_panel(const SceneSummary& s, const GlTexture& color) {
  ImGui::SetNextWindowPos(ImVec2(10, 30), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(700, 560), ImGuiCond_FirstUseEver);
  ImGui::Begin("Scene");
  if (s.path.empty()) {
    ImGui::TextWrapped("No scene open. Start with: scr-studio --scene DIR (a 7-Scenes or scr synth scene).");
  } else {
    ImGui::Text("scene        %s", s.path.c_str());
    ImGui::Text("registration %s", s.registration.c_str());
    ImGui::Text("camera       %s", s.camera.c_str());
    auto join = [](const std::vector<std::string>& v) {
      std::string out;
      for (const auto& x : v) out += (out.empty() ? "" : " ") + x;
      return out;
    };
    ImGui::Text("train        %d frames (%s)", s.train_frames, join(s.train_sequences).c_str());
    ImGui::Text("test         %d frames (%s)", s.test_frames, join(s.test_sequences).c_str());
    if (!color.empty()) {
      ImGui::Text("frame        %s", s.current_frame.c_str());
      float avail = ImGui::GetContentRegionAvail().x;
      float w = std::min<float>(avail, static_cast<float>(color.width()));
      float h = w * color.height() / std::max(1, color.width());
      ImGui::Image(color.imgui_id(), ImVec2(w, h));
    }
  }
  ImGui::End();
}

}  // namespace scr::ui
