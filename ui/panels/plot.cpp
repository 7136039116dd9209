#include "panels/plot.h"

#include <imgui.h>
#include <imgui_internal.h>  // SetItemUsingMouseWheel

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <map>
#include <vector>

#include "eval/plots.h"

namespace scr::ui {
namespace {

// What a plot keeps between frames (by title).
struct PlotState {
  XRange shown;
  bool zoomed = false;
  int png_countdown = -1;  // frames until the PNG request is posted (-1: none asked for)
  bool csv_pending = false;
  PlotRecord record;
  int last_frame = -10;
};

std::map<std::string, PlotState>& states() {
  static std::map<std::string, PlotState> s;
  return s;
}
std::vector<PlotSaveRequest>& requests() {
  static std::vector<PlotSaveRequest> r;
  return r;
}

bool recent(const PlotState& s) { return s.last_frame >= ImGui::GetFrameCount() - 2; }

ScreenRect rect_of(ImVec2 a, ImVec2 b) { return {a.x, a.y, b.x - a.x, b.y - a.y}; }

}  // namespace

std::vector<PlotSaveRequest> take_plot_save_requests() {
  std::vector<PlotSaveRequest> out;
  out.swap(requests());
  return out;
}

bool request_plot_save(const std::string& title, bool png, bool csv) {
  auto it = states().find(title);
  if (it == states().end() || !recent(it->second)) return false;
  if (png) it->second.png_countdown = 2;  // the menu (if any) is gone by then
  if (csv) it->second.csv_pending = true;
  return true;
}

std::vector<PlotRecord> plot_records() {
  std::vector<PlotRecord> out;
  for (const auto& [title, s] : states())
    if (recent(s)) out.push_back(s.record);
  return out;
}

namespace {

// The plot's value axis: y after PlotOptions' scale (log10 of it with log_y), its range and ticks.
double axis_y(double y, const PlotOptions& o) {
  return o.log_y ? std::log10(std::max(y * o.y_scale, 1e-12)) : y * o.y_scale;
}

struct YAxis {
  double lo = 0, hi = 1;
  std::vector<double> ticks;
};

// y fits the samples shown: round ticks on linear axes (eval/plots.h nice_ticks: 0, 10, 20 cm rather than
// 0, 13.9, 27.8); top / middle / bottom on log axes and fixed ranges.
YAxis fit_y_axis(const std::vector<PlotSeries>& series, const XRange& shown, const PlotOptions& o) {
  double y_min = DBL_MAX, y_max = -DBL_MAX;
  for (const PlotSeries& s : series)
    for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i)
      if (std::isfinite(s.y[i]) && s.x[i] >= shown.lo && s.x[i] <= shown.hi) {
        y_min = std::min(y_min, axis_y(s.y[i], o));
        y_max = std::max(y_max, axis_y(s.y[i], o));
      }
  if (y_min > y_max) y_min = y_max = 0;
  if (o.y_from_zero && !o.log_y) {
    y_min = std::min(0.0, y_min);
    if (y_max <= 0) y_max = 1;
  }
  if (y_max - y_min < 1e-12) {
    double d = std::max(1e-6, std::abs(y_max) * 0.1);
    y_min -= d;
    y_max += d;
  }
  const double y_pad = 0.05 * (y_max - y_min);
  y_min -= o.y_from_zero && !o.log_y && y_min == 0.0 ? 0.0 : y_pad;
  y_max += y_pad;
  YAxis axis;
  if (!o.log_y && !o.y_fixed) {
    axis.ticks = nice_ticks(y_min, y_max, 4);
    y_min = axis.ticks.front();
    y_max = axis.ticks.back();
  }
  if (o.y_fixed) {
    y_min = o.y_lo;
    y_max = o.y_hi;
  }
  if (axis.ticks.empty())
    for (int k = 0; k < 3; ++k) axis.ticks.push_back(y_min + (y_max - y_min) * k / 2.0);
  axis.lo = y_min;
  axis.hi = y_max;
  return axis;
}

// Where a plot's data go on screen: the area p0-p1, the x range shown and the y axis.
struct PlotArea {
  ImVec2 p0, p1;
  XRange shown;
  YAxis y;
  float px(double x) const { return p0.x + static_cast<float>((x - shown.lo) / shown.width()) * (p1.x - p0.x); }
  float py(double y_axis) const { return p1.y - static_cast<float>((y_axis - y.lo) / (y.hi - y.lo)) * (p1.y - p0.y); }
};

// The right-click menu (also over an empty plot: a CSV of nothing is still a file) and the saves it asked for:
// the CSV at once, the PNG two frames later (the menu is gone by then; request_plot_save).
void plot_menu_and_saves(const char* title, PlotState& st, const std::vector<PlotSeries>& series,
                         const PlotOptions& o) {
  if (ImGui::BeginPopupContextItem("##plot_menu")) {
    if (ImGui::MenuItem("Save PNG and CSV")) request_plot_save(title, true, true);
    if (ImGui::MenuItem("Save PNG")) request_plot_save(title, true, false);
    if (ImGui::MenuItem("Save CSV")) request_plot_save(title, false, true);
    if (ImGui::MenuItem("Reset zoom", "double-click", false, st.zoomed)) st.zoomed = false;
    ImGui::EndPopup();
  }
  if (st.csv_pending) {
    st.csv_pending = false;
    requests().push_back({title, false, true, st.record.frame, plot_csv(series, o.x_label)});
  }
  if (st.png_countdown > 0) {
    --st.png_countdown;
  } else if (st.png_countdown == 0) {
    st.png_countdown = -1;
    requests().push_back({title, true, false, st.record.frame, ""});
  }
}

// Zoom (wheel, about the mouse), pan (drag), reset (double-click): the x range shown now.
XRange zoom_and_pan(PlotState& st, const XRange& full, bool hovered, bool active, ImVec2 p0, ImVec2 p1) {
  const ImGuiIO& io = ImGui::GetIO();
  XRange shown = st.zoomed ? st.shown : full;
  const double mouse_x = shown.lo + (io.MousePos.x - p0.x) / (p1.x - p0.x) * shown.width();
  if (hovered && io.MouseWheel != 0) {
    shown = zoom_x_range(shown, full, mouse_x, std::pow(0.8, io.MouseWheel));
    st.zoomed = true;
  }
  if (active && ImGui::IsMouseDragging(ImGuiMouseButton_Left) && io.MouseDelta.x != 0) {
    shown = pan_x_range(shown, full, -io.MouseDelta.x / (p1.x - p0.x) * shown.width());
    st.zoomed = true;
  }
  if (hovered && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) st.zoomed = false;
  if (!st.zoomed) shown = full;
  st.shown = shown;
  return shown;
}

// Axis labels: y at the ticks, x at both ends, and a note when zoomed.
void draw_axes(ImDrawList* dl, const PlotArea& a, const PlotOptions& o, bool zoomed, float ui) {
  char buf[96];
  const ImU32 label_color = IM_COL32(160, 160, 170, 255);
  for (double y : a.y.ticks) {
    double value = o.log_y ? std::pow(10.0, y) : y;
    std::snprintf(buf, sizeof buf, o.y_format, value);
    float yy = a.py(y);
    dl->AddLine(ImVec2(a.p0.x, yy), ImVec2(a.p1.x, yy), IM_COL32(50, 52, 60, 255));
    ImVec2 ts = ImGui::CalcTextSize(buf);
    dl->AddText(ImVec2(a.p0.x - ts.x - 4 * ui, yy - ts.y * 0.5f), label_color, buf);
  }
  const char* x_format = a.shown.width() >= 20 ? "%.0f" : "%.4g";
  std::snprintf(buf, sizeof buf, x_format, a.shown.lo);
  dl->AddText(ImVec2(a.p0.x, a.p1.y + 1), label_color, buf);
  std::snprintf(buf, sizeof buf, x_format, a.shown.hi);
  dl->AddText(ImVec2(a.p1.x - ImGui::CalcTextSize(buf).x, a.p1.y + 1), label_color, buf);
  if (zoomed) {
    const char* z = "zoomed (double-click: all)";
    dl->AddText(ImVec2(0.5f * (a.p0.x + a.p1.x - ImGui::CalcTextSize(z).x), a.p1.y + 1), label_color, z);
  }
}

// Each series as a polyline (clipped to the area), with dots where at most 40 of its samples are shown.
void draw_series(ImDrawList* dl, const PlotArea& a, const std::vector<PlotSeries>& series, const PlotOptions& o,
                 float ui) {
  dl->PushClipRect(a.p0, a.p1, true);
  for (const PlotSeries& s : series) {
    std::vector<ImVec2> pts;
    size_t visible = 0;
    const size_t n = std::min(s.x.size(), s.y.size());
    pts.reserve(n);
    for (size_t i = 0; i < n; ++i)
      if (std::isfinite(s.y[i])) {
        pts.emplace_back(a.px(s.x[i]), a.py(axis_y(s.y[i], o)));
        visible += s.x[i] >= a.shown.lo && s.x[i] <= a.shown.hi;
      }
    if (pts.size() > 1) dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), s.color, 0, 2.0f * ui);
    if (visible <= 40)
      for (const ImVec2& p : pts) dl->AddCircleFilled(p, 2.5f * ui, s.color);
  }
  dl->PopClipRect();
}

// Legend and hover read-out: the sample nearest to the mouse, marked, with its x and y (into rec.hover).
void draw_legend_and_hover(ImDrawList* dl, const PlotArea& a, const std::vector<PlotSeries>& series,
                           const PlotOptions& o, bool hovered, float ui, PlotRecord& rec) {
  float lx = a.p0.x + 6 * ui;
  for (const PlotSeries& s : series) {
    if (series.size() < 2) break;
    dl->AddText(ImVec2(lx, a.p0.y + 2), s.color, s.label.c_str());
    lx += ImGui::CalcTextSize(s.label.c_str()).x + 12 * ui;
  }
  if (!hovered) return;
  const ImGuiIO& io = ImGui::GetIO();
  rec.hover = nearest_sample(series, a.shown, io.MousePos.x, io.MousePos.y, [&](double x, double y) {
    return std::make_pair(double(a.px(x)), double(a.py(axis_y(y, o))));
  });
  ImGui::BeginTooltip();
  if (rec.hover) {
    const PlotSeries& s = series[rec.hover->series];
    rec.hover_label = s.label;
    const ImVec2 at(a.px(rec.hover->x), a.py(axis_y(rec.hover->y, o)));
    dl->AddLine(ImVec2(at.x, a.p0.y), ImVec2(at.x, a.p1.y), IM_COL32(200, 200, 210, 120));
    dl->AddCircle(at, 5.0f * ui, IM_COL32(255, 255, 255, 255), 0, 1.5f * ui);
    char buf[96];
    std::snprintf(buf, sizeof buf, o.y_format, rec.hover->y * o.y_scale);
    ImGui::Text("%s  %s %.6g: %s", s.label.c_str(), o.x_label, rec.hover->x, buf);
  }
  ImGui::TextDisabled("wheel: zoom   drag: pan   double-click: all   right-click: save");
  ImGui::EndTooltip();
}

}  // namespace

void draw_plot(const char* title, const std::vector<PlotSeries>& series, const PlotOptions& o) {
  PlotState& st = states()[title];
  st.last_frame = ImGui::GetFrameCount();
  const bool capturing = st.png_countdown == 0;  // this frame's pixels are the PNG: no hover marks
  ImGui::TextUnformatted(title);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const float ui = ImGui::GetFontSize() / 13.0f;
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const float width = std::max(80.0f * ui, ImGui::GetContentRegionAvail().x);
  const ImVec2 size(width, o.height_px * ui);
  ImGui::InvisibleButton(title, size);
  ImGui::SetItemUsingMouseWheel();
  const bool hovered = ImGui::IsItemHovered() && !capturing;
  const bool active = ImGui::IsItemActive();
  const float left = 66.0f * ui, bottom = 16.0f * ui, pad = 6.0f * ui;
  const ImVec2 p0(origin.x + left, origin.y + pad), p1(origin.x + size.x - pad, origin.y + size.y - bottom);
  const ImVec2 end(origin.x + size.x, origin.y + size.y);
  dl->AddRectFilled(origin, end, IM_COL32(22, 24, 28, 255));
  dl->AddRect(p0, p1, IM_COL32(90, 90, 100, 255));

  PlotRecord& rec = st.record;
  rec = {};
  rec.title = title;
  rec.frame = rect_of(origin, end);
  rec.area = rect_of(p0, p1);
  rec.x_label = o.x_label;
  plot_menu_and_saves(title, st, series, o);

  const std::optional<XRange> full_opt = data_x_range(series);
  if (!full_opt) {
    const char* text = "no data yet";
    ImVec2 ts = ImGui::CalcTextSize(text);
    dl->AddText(ImVec2(0.5f * (p0.x + p1.x - ts.x), 0.5f * (p0.y + p1.y - ts.y)), IM_COL32(140, 140, 150, 255), text);
    st.zoomed = false;
    return;
  }
  XRange full = *full_opt;
  if (full.width() < 1e-12) full = {full.lo - 0.5, full.hi + 0.5};
  rec.full = full;
  const XRange shown = zoom_and_pan(st, full, hovered, active, p0, p1);
  rec.shown = shown;
  rec.zoomed = st.zoomed;

  const PlotArea area{p0, p1, shown, fit_y_axis(series, shown, o)};
  draw_axes(dl, area, o, st.zoomed, ui);
  draw_series(dl, area, series, o, ui);
  draw_legend_and_hover(dl, area, series, o, hovered, ui, rec);
}

}  // namespace scr::ui
