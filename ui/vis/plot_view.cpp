#include "vis/plot_view.h"

#include <algorithm>
#include <cctype>
#include <cfloat>
#include <cmath>
#include <cstdio>

namespace scr::ui {

std::optional<XRange> data_x_range(const std::vector<PlotSeries>& series) {
  double lo = DBL_MAX, hi = -DBL_MAX;
  for (const PlotSeries& s : series)
    for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i)
      if (std::isfinite(s.y[i]) && std::isfinite(s.x[i])) {
        lo = std::min(lo, s.x[i]);
        hi = std::max(hi, s.x[i]);
      }
  if (lo > hi) return std::nullopt;
  return XRange{lo, hi};
}

namespace {

XRange clamp_into(XRange r, const XRange& full) {
  const double w = std::min(r.width(), full.width());
  if (r.lo < full.lo) r = {full.lo, full.lo + w};
  if (r.hi > full.hi) r = {full.hi - w, full.hi};
  return r;
}

}  // namespace

XRange zoom_x_range(const XRange& shown_in, const XRange& full, double about, double factor) {
  if (!(full.width() > 0)) return full;
  const XRange shown = clamp_into(shown_in.width() > 0 ? shown_in : full, full);
  const double min_w = std::max(full.width() * 1e-6, 1e-12);
  const double w = std::clamp(shown.width() * factor, min_w, full.width());
  const double t = std::clamp((about - shown.lo) / shown.width(), 0.0, 1.0);  // where `about` is on screen
  const double lo = about - t * w;
  return clamp_into({lo, lo + w}, full);
}

XRange pan_x_range(const XRange& shown, const XRange& full, double dx) {
  return clamp_into({shown.lo + dx, shown.hi + dx}, full);
}

std::optional<NearestSample> nearest_sample(const std::vector<PlotSeries>& series, const XRange& shown, double mx,
                                            double my,
                                            const std::function<std::pair<double, double>(double, double)>& to_screen) {
  std::optional<NearestSample> best;
  for (size_t s = 0; s < series.size(); ++s) {
    const PlotSeries& ps = series[s];
    for (size_t i = 0; i < std::min(ps.x.size(), ps.y.size()); ++i) {
      if (!std::isfinite(ps.y[i]) || ps.x[i] < shown.lo || ps.x[i] > shown.hi) continue;
      const auto [sx, sy] = to_screen(ps.x[i], ps.y[i]);
      const double d = std::hypot(sx - mx, sy - my);
      if (!best || d < best->distance_px) best = NearestSample{s, i, ps.x[i], ps.y[i], d};
    }
  }
  return best;
}

std::string plot_csv(const std::vector<PlotSeries>& series, const std::string& x_label) {
  auto quoted = [](const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  };
  std::string out = "series," + quoted(x_label) + ",value\n";
  char buf[64];
  for (const PlotSeries& s : series)
    for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      out += quoted(s.label) + ",";
      std::snprintf(buf, sizeof buf, "%.17g", s.x[i]);
      out += buf;
      out += ",";
      if (std::isfinite(s.y[i])) {
        std::snprintf(buf, sizeof buf, "%.17g", s.y[i]);
        out += buf;
      }
      out += "\n";
    }
  return out;
}

std::string plot_file_stem(const std::string& title) {
  std::string out;
  for (char c : title) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (std::isalnum(u))
      out += static_cast<char>(std::tolower(u));
    else if (!out.empty() && out.back() != '-')
      out += '-';
  }
  while (!out.empty() && out.back() == '-') out.pop_back();
  return out.empty() ? "plot" : out;
}

}  // namespace scr::ui
