#include "panels/images_panel.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "vis/image_vis.h"
#include "vis/tile_grid.h"

namespace scr::ui {
namespace {

// Pixel (u, v) of an image of `size` under the mouse, given the tile drawn at `p0` with `tile` size.
bool hovered_pixel(const ImVec2& p0, const ImVec2& tile, const cv::Size& size, int& u, int& v) {
  if (!ImGui::IsItemHovered() || size.width <= 0) return false;
  ImVec2 m = ImGui::GetIO().MousePos;
  float fx = (m.x - p0.x) / tile.x, fy = (m.y - p0.y) / tile.y;
  if (fx < 0 || fy < 0 || fx >= 1 || fy >= 1) return false;
  u = std::min(size.width - 1, static_cast<int>(fx * size.width));
  v = std::min(size.height - 1, static_cast<int>(fy * size.height));
  return true;
}

void text_xyz(const char* label, const cv::Mat& coords, int u, int v) {
  if (coords.empty()) return;
  cv::Vec3f p = coords.at<cv::Vec3f>(v, u);
  if (std::isfinite(p[0]))
    ImGui::Text("%s  %.3f  %.3f  %.3f m", label, p[0], p[1], p[2]);
  else
    ImGui::Text("%s  invalid", label);
}

void frame_tooltip(const ImagesView& view, int u, int v) {
  ImGui::BeginTooltip();
  ImGui::Text("%s  pixel (%d, %d)", view.frame_name.c_str(), u, v);
  if (!view.color.empty()) {
    cv::Vec3b c = view.color.at<cv::Vec3b>(v, u);
    ImGui::Text("colour  %d %d %d", c[0], c[1], c[2]);
  }
  if (!view.depth_m.empty()) {
    float d = view.depth_m.at<float>(v, u);
    if (std::isfinite(d))
      ImGui::Text("depth  %.3f m", d);
    else
      ImGui::Text("depth  invalid");
  }
  text_xyz("ground truth", view.ground_truth, u, v);
  ImGui::EndTooltip();
}

void prediction_tooltip(const ImagesView& view, int u, int v) {
  ImGui::BeginTooltip();
  ImGui::Text("%s  pixel (%d, %d) at %dx%d", view.prediction_label.c_str(), u, v, view.predicted.cols,
              view.predicted.rows);
  text_xyz("predicted   ", view.predicted, u, v);
  text_xyz("ground truth", view.prediction_truth, u, v);
  if (!view.error_m.empty()) {
    float e = view.error_m.at<float>(v, u);
    if (std::isfinite(e))
      ImGui::Text("error  %.1f cm", e * 100.0f);
    else
      ImGui::Text("error  -");
  }
  ImGui::EndTooltip();
}

}  // namespace

void draw_color_bar(float width, float lo, float hi, const char* unit) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 p = ImGui::GetCursorScreenPos();
  const float h = 10.0f;
  const int steps = 32;
  for (int i = 0; i < steps; ++i) {
    cv::Vec3b c = heat_color((i + 0.5f) / steps);
    dl->AddRectFilled(ImVec2(p.x + width * i / steps, p.y), ImVec2(p.x + width * (i + 1) / steps, p.y + h),
                      IM_COL32(c[0], c[1], c[2], 255));
  }
  ImGui::Dummy(ImVec2(width, h));
  char a[32], b[32];
  std::snprintf(a, sizeof a, "%.3g %s", lo, unit);
  std::snprintf(b, sizeof b, "%.3g %s", hi, unit);
  // Inside a group SameLine's offset counts from the group's left edge, which is the bar's.
  const ImVec2 start = ImGui::GetCursorScreenPos();
  ImGui::TextUnformatted(a);
  const ImVec2 after = ImGui::GetCursorScreenPos();
  ImGui::SetCursorScreenPos(ImVec2(start.x + std::max(0.0f, width - ImGui::CalcTextSize(b).x), start.y));
  ImGui::TextUnformatted(b);
  ImGui::SetCursorScreenPos(after);
}

void draw_images_panel(const ImagesView& view, ImagesPanelState& state) {
  state.error_range_changed = false;
  state.columns = 0;
  state.tile_width = 0;
  state.tiles_whole = 0;
  if (view.color.empty()) {
    ImGui::TextDisabled("%s", view.frame_name.empty() ? "No frame (open a scene)." : "Loading frame ...");
    return;
  }
  const bool have_prediction = !view.prediction_label.empty() && view.predicted_tex && !view.predicted_tex->empty();
  // Every tile whole in the panel, as large as that allows (ui/vis/tile_grid.h); never larger than the image.
  const ImGuiStyle& style = ImGui::GetStyle();
  const float spaced_line_h = ImGui::GetTextLineHeightWithSpacing();
  TileGridSpace space;
  space.width = ImGui::GetContentRegionAvail().x;
  space.height = ImGui::GetContentRegionAvail().y;
  space.aspect = static_cast<float>(view.color.rows) / std::max(1, view.color.cols);
  // Title, colour bar and its labels, the median line and the error slider (the tallest tile: error).
  space.extra_height = 3 * spaced_line_h + 10 + style.ItemSpacing.y * 2 + ImGui::GetFrameHeightWithSpacing();
  space.spacing_x = style.ItemSpacing.x;
  space.spacing_y = style.ItemSpacing.y;
  space.max_tile_width = static_cast<float>(view.color.cols);
  const TileGrid grid = fit_tile_grid(space);
  const int cols = grid.columns;
  const ImVec2 tile(grid.tile_width, grid.tile_height);
  state.columns = cols;
  state.tile_width = tile.x;
  const ImVec2 clip_min = ImGui::GetWindowDrawList()->GetClipRectMin(),
               clip_max = ImGui::GetWindowDrawList()->GetClipRectMax();

  int col = 0;
  // Every tile is a group exactly `tile.x` wide: its texts wrap there, and a title that would not fit is cut.
  auto begin_tile = [&](const char* title) {
    if (col > 0 && col % cols != 0) ImGui::SameLine();
    ImGui::BeginGroup();
    ImGui::PushTextWrapPos(ImGui::GetCursorPosX() + tile.x);
    const ImVec2 p = ImGui::GetCursorScreenPos();
    const float line_h = ImGui::GetTextLineHeight();
    const ImVec4 clip(p.x, p.y, p.x + tile.x, p.y + line_h);
    ImGui::GetWindowDrawList()->AddText(ImGui::GetFont(), ImGui::GetFontSize(), p, ImGui::GetColorU32(ImGuiCol_Text),
                                        title, nullptr, 0.0f, &clip);
    ImGui::Dummy(ImVec2(tile.x, line_h));
    ++col;
  };
  auto end_tile = [&] {
    ImGui::PopTextWrapPos();
    ImGui::EndGroup();
    const ImVec2 p = ImGui::GetItemRectMin(), q = ImGui::GetItemRectMax();
    state.tiles_whole +=
        p.x >= clip_min.x - 0.5f && p.y >= clip_min.y - 0.5f && q.x <= clip_max.x + 0.5f && q.y <= clip_max.y + 0.5f;
  };
  auto image = [&](const GlTexture* tex) {
    ImVec2 p0 = ImGui::GetCursorScreenPos();
    if (tex && !tex->empty())
      ImGui::Image(tex->imgui_id(), tile);
    else
      ImGui::Dummy(tile);
    return p0;
  };
  int u = 0, v = 0;

  begin_tile("colour");
  ImVec2 p0 = image(view.color_tex);
  if (hovered_pixel(p0, tile, view.color.size(), u, v)) frame_tooltip(view, u, v);
  end_tile();

  begin_tile("depth");
  p0 = image(view.depth_tex);
  if (hovered_pixel(p0, tile, view.color.size(), u, v)) frame_tooltip(view, u, v);
  draw_color_bar(tile.x, view.depth_lo_m, view.depth_hi_m, "m");
  end_tile();

  begin_tile("ground-truth coordinates");
  p0 = image(view.ground_truth_tex);
  if (hovered_pixel(p0, tile, view.color.size(), u, v)) frame_tooltip(view, u, v);
  ImGui::TextDisabled("XYZ -> RGB, %s", view.coords_note.c_str());
  end_tile();

  begin_tile("predicted coordinates");
  if (have_prediction) {
    p0 = image(view.predicted_tex);
    if (hovered_pixel(p0, tile, view.predicted.size(), u, v)) prediction_tooltip(view, u, v);
    ImGui::TextDisabled("%s", view.prediction_label.c_str());
  } else {
    ImVec2 q = ImGui::GetCursorScreenPos();
    ImGui::GetWindowDrawList()->AddRect(q, ImVec2(q.x + tile.x, q.y + tile.y), IM_COL32(70, 70, 80, 255));
    ImGui::Dummy(tile);
    ImGui::TextDisabled("%s", view.prediction_hint.c_str());
  }
  end_tile();

  begin_tile("error");
  if (have_prediction && view.error_tex && !view.error_tex->empty()) {
    p0 = image(view.error_tex);
    if (hovered_pixel(p0, tile, view.error_m.size(), u, v)) prediction_tooltip(view, u, v);
    draw_color_bar(tile.x, 0.0f, state.error_max_cm, "cm");
    ImGui::Text("median %.1f cm", view.median_error_m * 100.0);
    ImGui::SetNextItemWidth(tile.x);
    if (ImGui::SliderFloat("##errmax", &state.error_max_cm, 1.0f, 200.0f, "max %.0f cm", ImGuiSliderFlags_Logarithmic))
      state.error_range_changed = true;
  } else {
    ImVec2 q = ImGui::GetCursorScreenPos();
    ImGui::GetWindowDrawList()->AddRect(q, ImVec2(q.x + tile.x, q.y + tile.y), IM_COL32(70, 70, 80, 255));
    ImGui::Dummy(tile);
  }
  end_tile();
}

}  // namespace scr::ui
