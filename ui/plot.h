// A small line-plot widget drawn with ImGui's draw list (Debian's imgui has no ImPlot): one or more series
// over a shared x axis (training step), optional log-scaled y, axis labels and a hover read-out.
#pragma once

#include <string>
#include <vector>

namespace scr::ui {

struct PlotSeries {
  std::string label;
  std::vector<double> x, y;
  unsigned color = 0xFF40C0FF;  // ImU32 (ABGR)
};

struct PlotOptions {
  bool log_y = false;
  const char* y_format = "%.3g";  // printf format of y labels and the read-out
  double y_scale = 1.0;           // values are multiplied by this for display (e.g. 100 for cm, %)
  float height_px = 110.0f;
  bool y_from_zero = false;  // y axis starts at 0 (linear only)
  bool y_fixed = false;      // y axis spans [y_lo, y_hi] (display units) whatever the data
  double y_lo = 0, y_hi = 1;
};

// Draws `title` and the plot filling the available width. Empty series draw an empty frame with "no data".
void draw_plot(const char* title, const std::vector<PlotSeries>& series, const PlotOptions& options = {});

}  // namespace scr::ui
