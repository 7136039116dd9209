// A small line-plot widget drawn with ImGui's draw list (Debian's imgui has no ImPlot): one or more series
// over a shared x axis (training step, frame), optional log-scaled y, axis labels. Hovering shows the sample
// nearest to the mouse (x, y); the mouse wheel zooms the x range about the mouse, a drag pans it, a
// double-click resets it (y fits what is shown); the right-click menu saves the plot as PNG (its pixels) and
// CSV (its series): the widget posts save requests, which the app takes once a frame (it owns the files).
// A plot is known by its title: titles are unique on screen.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "panels/layout.h"
#include "vis/plot_view.h"

namespace scr::ui {

struct PlotOptions {
  bool log_y = false;
  const char* y_format = "%.3g";  // printf format of y labels and the read-out
  double y_scale = 1.0;           // values are multiplied by this for display (e.g. 100 for cm, %)
  float height_px = 110.0f;       // at UI scale 1 (the font's size / 13 scales it)
  bool y_from_zero = false;       // y axis starts at 0 (linear only)
  bool y_fixed = false;           // y axis spans [y_lo, y_hi] (display units) whatever the data
  double y_lo = 0, y_hi = 1;
  const char* x_label = "step";  // the read-out's and the CSV's name of x
};

// Draws `title` and the plot filling the available width. Empty series draw an empty frame with "no data".
void draw_plot(const char* title, const std::vector<PlotSeries>& series, const PlotOptions& options = {});

// A save the plot's menu asked for. The PNG is the plot's pixels in the frame the request was posted (drawn
// without its hover marks; the menu closed two frames before), the CSV its series (plot_csv).
struct PlotSaveRequest {
  std::string title;
  bool png = false, csv = false;
  ScreenRect rect;       // the widget's rectangle, ImGui coordinates (png)
  std::string csv_text;  // (csv)
};
// The requests posted since the last call.
std::vector<PlotSaveRequest> take_plot_save_requests();
// What the menu's items do: the plot titled `title` saves itself as it is next drawn. False if no plot of that
// title was drawn in the last two frames.
bool request_plot_save(const std::string& title, bool png, bool csv);

// A plot as drawn in the last two frames (for --state-json and the input script).
struct PlotRecord {
  std::string title;
  ScreenRect frame;  // the widget (ImGui coordinates)
  ScreenRect area;   // its data area, inside the axes
  XRange shown, full;
  bool zoomed = false;
  std::optional<NearestSample> hover;  // the sample the read-out shows
  std::string hover_label;             // its series' label
  std::string x_label;
};
std::vector<PlotRecord> plot_records();

}  // namespace scr::ui
