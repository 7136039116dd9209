#include "plot.h"

#include <imgui.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>

namespace scr::ui {

void draw_plot(const char* title, const std::vector<PlotSeries>& series, const PlotOptions& o) {
  ImGui::TextUnformatted(title);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const float width = std::max(80.0f, ImGui::GetContentRegionAvail().x);
  const ImVec2 size(width, o.height_px);
  ImGui::InvisibleButton(title, size);
  const bool hovered = ImGui::IsItemHovered();
  const float left = 66.0f, bottom = 16.0f, pad = 6.0f;
  const ImVec2 p0(origin.x + left, origin.y + pad), p1(origin.x + size.x - pad, origin.y + size.y - bottom);
  dl->AddRectFilled(origin, ImVec2(origin.x + size.x, origin.y + size.y), IM_COL32(22, 24, 28, 255));
  dl->AddRect(p0, p1, IM_COL32(90, 90, 100, 255));

  auto ty = [&](double y) { return o.log_y ? std::log10(std::max(y * o.y_scale, 1e-12)) : y * o.y_scale; };
  double x_min = DBL_MAX, x_max = -DBL_MAX, y_min = DBL_MAX, y_max = -DBL_MAX;
  size_t points = 0;
  for (const PlotSeries& s : series)
    for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!std::isfinite(s.y[i])) continue;
      x_min = std::min(x_min, s.x[i]);
      x_max = std::max(x_max, s.x[i]);
      y_min = std::min(y_min, ty(s.y[i]));
      y_max = std::max(y_max, ty(s.y[i]));
      ++points;
    }
  if (points == 0) {
    const char* text = "no data yet";
    ImVec2 ts = ImGui::CalcTextSize(text);
    dl->AddText(ImVec2(0.5f * (p0.x + p1.x - ts.x), 0.5f * (p0.y + p1.y - ts.y)), IM_COL32(140, 140, 150, 255), text);
    return;
  }
  if (o.y_from_zero && !o.log_y) {
    y_min = std::min(0.0, y_min);
    if (y_max <= 0) y_max = 1;
  }
  if (x_max - x_min < 1e-12) {
    x_min -= 0.5;
    x_max += 0.5;
  }
  if (y_max - y_min < 1e-12) {
    double d = std::max(1e-6, std::abs(y_max) * 0.1);
    y_min -= d;
    y_max += d;
  }
  const double y_pad = 0.05 * (y_max - y_min);
  y_min -= o.y_from_zero && !o.log_y && y_min == 0.0 ? 0.0 : y_pad;
  y_max += y_pad;
  if (o.y_fixed) {
    y_min = o.y_lo;
    y_max = o.y_hi;
  }
  auto px = [&](double x) { return p0.x + static_cast<float>((x - x_min) / (x_max - x_min)) * (p1.x - p0.x); };
  auto py = [&](double y) { return p1.y - static_cast<float>((y - y_min) / (y_max - y_min)) * (p1.y - p0.y); };

  // Axis labels: y at top / middle / bottom, x at both ends.
  char buf[64];
  const ImU32 label_color = IM_COL32(160, 160, 170, 255);
  for (int k = 0; k < 3; ++k) {
    double y = y_min + (y_max - y_min) * k / 2.0;
    double shown = o.log_y ? std::pow(10.0, y) : y;
    std::snprintf(buf, sizeof buf, o.y_format, shown);
    float yy = py(y);
    dl->AddLine(ImVec2(p0.x, yy), ImVec2(p1.x, yy), IM_COL32(50, 52, 60, 255));
    ImVec2 ts = ImGui::CalcTextSize(buf);
    dl->AddText(ImVec2(p0.x - ts.x - 4, yy - ts.y * 0.5f), label_color, buf);
  }
  std::snprintf(buf, sizeof buf, "%.0f", x_min);
  dl->AddText(ImVec2(p0.x, p1.y + 1), label_color, buf);
  std::snprintf(buf, sizeof buf, "%.0f", x_max);
  dl->AddText(ImVec2(p1.x - ImGui::CalcTextSize(buf).x, p1.y + 1), label_color, buf);

  dl->PushClipRect(p0, p1, true);
  for (const PlotSeries& s : series) {
    std::vector<ImVec2> pts;
    const size_t n = std::min(s.x.size(), s.y.size());
    pts.reserve(n);
    for (size_t i = 0; i < n; ++i)
      if (std::isfinite(s.y[i])) pts.emplace_back(px(s.x[i]), py(ty(s.y[i])));
    if (pts.size() > 1) dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), s.color, 0, 2.0f);
    for (const ImVec2& p : pts)
      if (pts.size() <= 40) dl->AddCircleFilled(p, 2.5f, s.color);
  }
  dl->PopClipRect();

  // Legend and hover read-out (the nearest sample by x of each series).
  float lx = p0.x + 6;
  for (const PlotSeries& s : series) {
    if (series.size() < 2) break;
    dl->AddText(ImVec2(lx, p0.y + 2), s.color, s.label.c_str());
    lx += ImGui::CalcTextSize(s.label.c_str()).x + 12;
  }
  if (hovered) {
    const double mx = x_min + (ImGui::GetIO().MousePos.x - p0.x) / (p1.x - p0.x) * (x_max - x_min);
    ImGui::BeginTooltip();
    for (const PlotSeries& s : series) {
      const size_t n = std::min(s.x.size(), s.y.size());
      if (!n) continue;
      size_t best = 0;
      for (size_t i = 1; i < n; ++i)
        if (std::abs(s.x[i] - mx) < std::abs(s.x[best] - mx)) best = i;
      std::snprintf(buf, sizeof buf, o.y_format, s.y[best] * o.y_scale);
      ImGui::Text("%s  step %.0f: %s", s.label.c_str(), s.x[best], buf);
    }
    ImGui::EndTooltip();
  }
}

}  // namespace scr::ui
