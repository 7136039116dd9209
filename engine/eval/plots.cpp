#include "eval/plots.h"

#include <algorithm>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "data/image_io.h"

namespace scr {
namespace {

struct Axes {
  cv::Mat img;
  cv::Rect area;
};

Axes make_axes(int width, int height, const std::string& x_label, const std::string& y_label, const std::string& title,
               double x_max, double y_max) {
  Axes a;
  a.img = cv::Mat(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  a.area = cv::Rect(60, 30, width - 80, height - 80);
  cv::rectangle(a.img, a.area, cv::Scalar(0, 0, 0), 1);
  const cv::Scalar grey(200, 200, 200), black(0, 0, 0);
  for (int i = 0; i <= 5; ++i) {
    int x = a.area.x + a.area.width * i / 5, y = a.area.y + a.area.height - a.area.height * i / 5;
    cv::line(a.img, {x, a.area.y}, {x, a.area.y + a.area.height}, grey, 1);
    cv::line(a.img, {a.area.x, y}, {a.area.x + a.area.width, y}, grey, 1);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", x_max * i / 5);
    cv::putText(a.img, buf, {x - 12, a.area.y + a.area.height + 18}, cv::FONT_HERSHEY_SIMPLEX, 0.4, black, 1,
                cv::LINE_AA);
    std::snprintf(buf, sizeof buf, "%.3g", y_max * i / 5);
    cv::putText(a.img, buf, {8, y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, black, 1, cv::LINE_AA);
  }
  cv::putText(a.img, x_label, {a.area.x + a.area.width / 2 - 80, height - 12}, cv::FONT_HERSHEY_SIMPLEX, 0.5, black, 1,
              cv::LINE_AA);
  cv::putText(a.img, y_label + "   " + title, {a.area.x, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, black, 1, cv::LINE_AA);
  return a;
}

}  // namespace

cv::Mat plot_cumulative(const CumulativeHistogram& h, const std::string& x_label, const std::string& title, int width,
                        int height) {
  double x_max = h.edges.empty() ? 1.0 : h.edges.back();
  Axes a = make_axes(width, height, x_label, "share of frames", title, x_max, 1.0);
  std::vector<cv::Point> pts{{a.area.x, a.area.y + a.area.height}};
  for (size_t i = 0; i < h.edges.size(); ++i)
    pts.push_back({a.area.x + static_cast<int>(a.area.width * h.edges[i] / x_max),
                   a.area.y + a.area.height - static_cast<int>(a.area.height * h.share[i])});
  cv::polylines(a.img, pts, false, cv::Scalar(200, 40, 40), 2, cv::LINE_AA);  // RGB: red
  return a.img;
}

cv::Mat plot_histogram(const std::vector<double>& values, double max_value, int bins, const std::string& x_label,
                       const std::string& title, int width, int height) {
  std::vector<double> count(bins, 0);
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    int b = std::clamp(static_cast<int>(v / max_value * bins), 0, bins - 1);
    count[b] += 1;
  }
  double total = std::max<double>(1, values.size());
  double y_max = 0;
  for (double& c : count) y_max = std::max(y_max, c /= total);
  y_max = std::max(1e-3, y_max * 1.1);
  Axes a = make_axes(width, height, x_label, "share of pixels", title, max_value, y_max);
  for (int b = 0; b < bins; ++b) {
    int x0 = a.area.x + a.area.width * b / bins, x1 = a.area.x + a.area.width * (b + 1) / bins - 1;
    int y = a.area.y + a.area.height - static_cast<int>(a.area.height * count[b] / y_max);
    cv::rectangle(a.img, cv::Point(x0, y), cv::Point(x1, a.area.y + a.area.height), cv::Scalar(40, 90, 200),
                  cv::FILLED);
  }
  return a.img;
}

void write_cumulative_plot(const fs::path& path, const CumulativeHistogram& h, const std::string& x_label,
                           const std::string& title) {
  write_png(path, plot_cumulative(h, x_label, title));
}

void write_histogram_plot(const fs::path& path, const std::vector<double>& values, double max_value, int bins,
                          const std::string& x_label, const std::string& title) {
  write_png(path, plot_histogram(values, max_value, bins, x_label, title));
}

}  // namespace scr
