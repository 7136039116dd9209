// The plot widget's arithmetic without ImGui (ui/panels/plot.h draws it): the series, the shown x range (zoom about a
// point, pan, both kept inside the data's range), the sample nearest to the mouse, and the series as CSV.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace scr::ui {

struct PlotSeries {
  std::string label;
  std::vector<double> x, y;
  unsigned color = 0xFF40C0FF;  // ImU32 (ABGR)
};

struct XRange {
  double lo = 0, hi = 1;
  double width() const { return hi - lo; }
  bool operator==(const XRange& o) const { return lo == o.lo && hi == o.hi; }
};

// The x range of the samples with a finite y; nullopt without any.
std::optional<XRange> data_x_range(const std::vector<PlotSeries>& series);
// Zooms `shown` by `factor` (< 1: in, > 1: out) keeping `about` (an x value) where it is on screen; the result
// lies inside `full` and is at least 1e-6 of its width (and above 0) wide. `shown` outside `full` is clamped first.
XRange zoom_x_range(const XRange& shown, const XRange& full, double about, double factor);
// Moves `shown` by `dx` (x units), stopping at `full`'s ends.
XRange pan_x_range(const XRange& shown, const XRange& full, double dx);

struct NearestSample {
  size_t series = 0, index = 0;
  double x = 0, y = 0;     // the sample's data values (y unscaled)
  double distance_px = 0;  // from the mouse, on screen
};
// The sample with a finite y inside `shown` (x) nearest to the mouse (mx, my) on screen, where `to_screen`
// maps a sample's (x, y) to pixels; nullopt when none is shown.
std::optional<NearestSample> nearest_sample(const std::vector<PlotSeries>& series, const XRange& shown, double mx,
                                            double my,
                                            const std::function<std::pair<double, double>(double, double)>& to_screen);

// The series as CSV: a header "series,<x_label>,value", then one row per sample (label, x, y) with 17
// significant digits; a missing y (NaN: e.g. a frame without a pose) is an empty field. Values are the series'
// own (e.g. metres where the plot shows cm).
std::string plot_csv(const std::vector<PlotSeries>& series, const std::string& x_label);

// A file name from a plot title: lower case letters, digits and '-' ("validation: within 5 cm" ->
// "validation-within-5-cm").
std::string plot_file_stem(const std::string& title);

}  // namespace scr::ui
