#include "panels/augment_panel.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "core/rng.h"
#include "vis/augment_lab.h"

namespace scr::ui {
namespace {

const ImU32 kPaperTick = IM_COL32(255, 170, 40, 255);

ImVec4 mode_color(AugmentMode m) {
  switch (m) {
    case AugmentMode::k2d:
      return ImVec4(0.45f, 0.75f, 1.0f, 1.0f);
    case AugmentMode::k3d:
      return ImVec4(1.0f, 0.65f, 0.3f, 1.0f);
    case AugmentMode::kOriginal:
      break;
  }
  return ImVec4(0.75f, 0.75f, 0.75f, 1.0f);
}

// One slider with the paper's value marked by a tick under the frame; right-click resets it.
bool paper_slider(const AugmentSlider& s, AugmentOptions& o, float width) {
  double& value = s.field->get<double>(o);
  float v = static_cast<float>(value);
  ImGui::SetNextItemWidth(width);
  bool changed = ImGui::SliderFloat(s.label, &v, static_cast<float>(s.lo), static_cast<float>(s.hi), s.format);
  const ImVec2 a = ImGui::GetItemRectMin();
  const float h = ImGui::GetFrameHeight();
  // The grab's centre travels from pad + grab / 2 to width - pad - grab / 2 (ImGui's SliderBehavior).
  const float pad = 2.0f, grab = ImGui::GetStyle().GrabMinSize;
  const float t = static_cast<float>((s.paper - s.lo) / (s.hi - s.lo));
  const float x = a.x + pad + grab * 0.5f + t * (width - 2 * pad - grab);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddTriangleFilled(ImVec2(x, a.y + h - 5), ImVec2(x - 4, a.y + h + 1), ImVec2(x + 4, a.y + h + 1), kPaperTick);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("paper: %g (right-click resets)", s.paper);
  if (ImGui::IsItemClicked(ImGuiMouseButton_Right)) {
    v = static_cast<float>(s.paper);
    changed = true;
  }
  if (changed) value = v;
  return changed;
}

// Keeps min <= max after one of a pair moved.
void order_pair(AugmentOptions& o, const std::string& key) {
  auto fix = [&](double& lo, double& hi, bool lo_moved) {
    if (lo > hi) (lo_moved ? hi : lo) = lo_moved ? lo : hi;
  };
  if (key == "scale_min" || key == "scale_max") fix(o.scale_min, o.scale_max, key == "scale_min");
  if (key == "angle_min_deg" || key == "angle_max_deg") fix(o.angle_min_deg, o.angle_max_deg, key == "angle_min_deg");
  if (key == "translation_min_m" || key == "translation_max_m")
    fix(o.translation_min_m, o.translation_max_m, key == "translation_min_m");
}

bool controls(AugmentLabState& st, AugmentLabAction& a, const AugmentLabView& view) {
  bool changed = false;
  if (ImGui::Button("Shuffle")) {
    st.seed = Rng::derive(st.seed, 0x5f1e);
    changed = true;
  }
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("new seeds for every sample");
  ImGui::SameLine();
  if (ImGui::Button("Paper defaults")) {
    st.options = AugmentOptions{};
    changed = true;
  }
  ImGui::SameLine();
  if (ImGui::Checkbox("mask overlay", &st.mask_overlay)) a.overlay_changed = true;
  ImGui::SetNextItemWidth(150);
  changed |= ImGui::Combo("preview", &st.mode, "mix (as training)\0all 2D\0all 3D\0");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(90);
  changed |= ImGui::SliderInt("samples", &st.count, 1, 16);
  ImGui::TextDisabled("seed %llu", static_cast<unsigned long long>(st.seed));

  const float width = std::max(100.0f, ImGui::GetContentRegionAvail().x - 150.0f);
  const char* group = "";
  for (const AugmentSlider& s : augment_sliders()) {
    if (std::strcmp(group, s.group) != 0) {
      group = s.group;
      ImGui::Spacing();
      ImGui::TextColored(ImVec4(0.7f, 0.8f, 1.0f, 1.0f), "%s",
                         std::strcmp(group, "2D") == 0   ? "2D affine"
                         : std::strcmp(group, "3D") == 0 ? "3D re-projection"
                                                         : "mix per sample");
    }
    if (paper_slider(s, st.options, width)) {
      if (std::strcmp(s.group, "mix") == 0) rebalance_mix(st.options, s.key);
      order_pair(st.options, s.key);
      changed = true;
    }
  }
  ImGui::TextDisabled("orange ticks: the paper's values (section 3.3)");
  ImGui::Spacing();
  ImGui::Separator();
  if (ImGui::Button("Use for training")) a.use_for_training = true;
  ImGui::SameLine();
  ImGui::TextDisabled("%s", view.training_matches ? "(training uses these)" : "(training uses other ranges)");
  ImGui::SetNextItemWidth(std::max(80.0f, ImGui::GetContentRegionAvail().x - 60.0f));
  ImGui::InputText("##augsave", st.save_path, sizeof st.save_path);
  ImGui::SameLine();
  if (ImGui::Button("Save")) a.save = std::string(st.save_path);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("a config for `scr train --config FILE`");
  if (!view.notice.empty()) ImGui::TextWrapped("%s", view.notice.c_str());
  return changed;
}

void grid(const AugmentLabView& view, std::vector<AugmentTileRects>* drawn) {
  if (view.frame_name.empty()) {
    ImGui::TextDisabled("Open a scene and pick a frame: its augmented samples appear here.");
    return;
  }
  ImGui::Text("%s: %zu samples at %dx%d%s", view.frame_name.c_str(), view.tiles.size(), view.image_width,
              view.image_height, view.busy ? "  (drawing ...)" : "");
  if (!view.error.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.5f, 0.4f, 1.0f));
    ImGui::TextWrapped("%s", view.error.c_str());
    ImGui::PopStyleColor();
  }
  if (view.tiles.empty() || view.image_width <= 0) return;
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float gap = 6.0f, label_h = ImGui::GetTextLineHeightWithSpacing();
  const int n = static_cast<int>(view.tiles.size());
  const float iw = static_cast<float>(view.image_width), ih = static_cast<float>(view.image_height);
  // The column count that gives the largest tiles (never magnified: 1 screen pixel per image pixel at most).
  float best_scale = 0;
  int best_cols = 1;
  for (int cols = 1; cols <= n; ++cols) {
    const int rows = (n + cols - 1) / cols;
    const float sw = ((avail.x - (cols - 1) * 2 * gap) / cols - gap) / (2 * iw);
    const float sh = ((avail.y - rows * (label_h + gap)) / rows) / ih;
    const float s = std::min({1.0f, sw, sh});
    if (s > best_scale + 1e-4f) {
      best_scale = s;
      best_cols = cols;
    }
  }
  const float s = std::max(0.05f, best_scale);
  const float tw = std::floor(iw * s), th = std::floor(ih * s);
  ImVec2 origin = ImGui::GetCursorScreenPos();
  origin = ImVec2(std::floor(origin.x), std::floor(origin.y));  // whole pixels: a 1:1 tile is the image itself
  ImDrawList* dl = ImGui::GetWindowDrawList();
  for (int k = 0; k < n; ++k) {
    const int c = k % best_cols, r = k / best_cols;
    const float x = origin.x + c * (2 * tw + gap + 2 * gap), y = origin.y + r * (th + label_h + gap);
    const AugmentTileView& t = view.tiles[k];
    const ImVec4 col = mode_color(t.mode);
    dl->AddText(ImVec2(x, y), ImGui::ColorConvertFloat4ToU32(col), t.label.c_str());
    const ImVec2 c0(x, y + label_h), c1(x + tw + gap, y + label_h);
    if (t.color && !t.color->empty()) dl->AddImage(t.color->imgui_id(), c0, ImVec2(c0.x + tw, c0.y + th));
    if (t.coords && !t.coords->empty()) dl->AddImage(t.coords->imgui_id(), c1, ImVec2(c1.x + tw, c1.y + th));
    if (drawn) drawn->push_back({{c0.x, c0.y, tw, th}, {c1.x, c1.y, tw, th}, s});
  }
  const int rows = (n + best_cols - 1) / best_cols;
  ImGui::Dummy(ImVec2(best_cols * (2 * tw + 3 * gap), rows * (th + label_h + gap)));
}

}  // namespace

AugmentLabAction draw_augment_lab(const AugmentLabView& view, AugmentLabState& st,
                                  std::vector<AugmentTileRects>* drawn) {
  AugmentLabAction a;
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  if (avail.x >= 700) {  // controls left, preview right
    const float controls_w = std::clamp(avail.x * 0.34f, 300.0f, 420.0f);
    ImGui::BeginChild("##aug_controls", ImVec2(controls_w, 0), false);
    a.changed = controls(st, a, view);
    ImGui::EndChild();
    ImGui::SameLine();
  } else {  // a narrow window: controls above, preview below
    ImGui::BeginChild("##aug_controls", ImVec2(0, std::max(120.0f, avail.y * 0.55f)), false);
    a.changed = controls(st, a, view);
    ImGui::EndChild();
  }
  ImGui::BeginChild("##aug_grid", ImVec2(0, 0), false, ImGuiWindowFlags_NoScrollbar);
  grid(view, drawn);
  ImGui::EndChild();
  return a;
}

}  // namespace scr::ui
