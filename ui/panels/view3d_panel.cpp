#include "panels/view3d_panel.h"

#include <imgui.h>

#include <algorithm>
#include <string>

namespace scr::ui {
namespace {

bool color_edit(const char* label, std::array<float, 3>& c) {
  return ImGui::ColorEdit3(label, c.data(), ImGuiColorEditFlags_NoInputs | ImGuiColorEditFlags_NoLabel);
}

}  // namespace

View3DAction draw_view3d_panel(View3DRenderer& renderer, View3DState& st, const View3DInfo& info) {
  View3DAction action;
  RenderSettings& s = st.settings;
  bool changed = false;
  changed |= ImGui::Checkbox("cloud", &s.show_cloud);
  ImGui::SameLine();
  changed |= ImGui::Checkbox("GT points", &s.show_ground_truth);
  ImGui::SameLine();
  changed |= color_edit("##gtc", s.ground_truth_color);
  ImGui::SameLine();
  changed |= ImGui::Checkbox("predicted", &s.show_predicted);
  ImGui::SameLine();
  changed |= color_edit("##prc", s.predicted_color);
  ImGui::SameLine();
  changed |= ImGui::Checkbox("cameras", &s.show_lines);
  ImGui::SameLine();
  if (ImGui::Button("reset view")) st.reset_requested = true;
  ImGui::SetNextItemWidth(110);
  changed |= ImGui::SliderFloat("cloud pt", &s.cloud_point_size_px, 1.0f, 6.0f, "%.0f px");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(110);
  changed |= ImGui::SliderFloat("frame pt", &s.frame_point_size_px, 1.0f, 8.0f, "%.0f px");
  ImGui::SameLine();
  changed |= ImGui::Checkbox("tint frame points", &s.tint_ground_truth);
  s.tint_predicted = s.tint_ground_truth;
  ImGui::SameLine();
  if (ImGui::Button("export PLY")) ImGui::OpenPopup("export_ply");
  if (ImGui::BeginPopup("export_ply")) {
    ImGui::TextUnformatted(
        "Binary PLY files (x y z float, red green blue uchar; world frame, metres) for MeshLab, Open3D, ...:\n"
        "the scene's cloud as shown, and the frame's ground-truth and predicted points (every valid pixel).");
    ImGui::SetNextItemWidth(420);
    ImGui::InputText("folder", st.export_dir, sizeof st.export_dir);
    if (!info.export_note.empty()) ImGui::TextWrapped("%s", info.export_note.c_str());
    if (ImGui::Button("write")) {
      action.export_dir = std::string(st.export_dir);
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
  const size_t drawn = renderer.complete() ? info.cloud_points : renderer.cloud_drawn();
  ImGui::TextDisabled(
      "%zu%s cloud points, %zu GT / %zu predicted frame points   %s   (drag orbit, right-drag pan, wheel zoom)", drawn,
      drawn < info.cloud_points ? (" of " + std::to_string(info.cloud_points)).c_str() : "", info.frame_points,
      info.predicted_points, info.status.c_str());

  ImVec2 avail = ImGui::GetContentRegionAvail();
  const int w = std::max(16, static_cast<int>(avail.x)), h = std::max(16, static_cast<int>(avail.y));
  if (st.reset_requested) {
    st.camera.reset(info.bounds, info.up);
    st.reset_requested = false;
    changed = true;
  }
  // Mouse: only over the image (an invisible button, so dragging it never moves the window).
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton(
      "##view3d", ImVec2(static_cast<float>(w), static_cast<float>(h)),
      ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight | ImGuiButtonFlags_MouseButtonMiddle);
  const ImGuiIO& io = ImGui::GetIO();
  if (ImGui::IsItemActive()) {
    if (ImGui::IsMouseDown(ImGuiMouseButton_Left) && !io.KeyShift) {
      if (io.MouseDelta.x != 0 || io.MouseDelta.y != 0) {
        st.camera.orbit(io.MouseDelta.x, io.MouseDelta.y);
        changed = true;
      }
    } else if (io.MouseDelta.x != 0 || io.MouseDelta.y != 0) {
      st.camera.pan(io.MouseDelta.x, io.MouseDelta.y, static_cast<float>(h));
      changed = true;
    }
  }
  if (ImGui::IsItemHovered() && io.MouseWheel != 0) {
    st.camera.zoom(io.MouseWheel);
    changed = true;
  }
  if (ImGui::IsItemHovered() && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) st.reset_requested = true;
  if (changed || st.dirty || st.always_render || renderer.width() != w || renderer.height() != h) {
    Eigen::Matrix4f vp = st.camera.projection(static_cast<float>(w) / h) * st.camera.view();
    renderer.render(w, h, vp, s);
    st.dirty = false;
    ++st.renders;
  } else if (renderer.refine()) {
    ++st.refinements;
  }
  if (renderer.has_image())  // OpenGL's rows run bottom-up: flip v.
    ImGui::GetWindowDrawList()->AddImage(renderer.imgui_texture(), p0, ImVec2(p0.x + w, p0.y + h), ImVec2(0, 1),
                                         ImVec2(1, 0));
  return action;
}

}  // namespace scr::ui
