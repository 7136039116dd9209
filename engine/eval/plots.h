// Plots of the evaluation as PNG images (drawn with OpenCV imgproc, written by data/image_io): the
// cumulative error curves of the paper's Figure 3 and the scene-coordinate error histogram of Figure 4.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/fs.h"
#include "eval/pose_metrics.h"

namespace scr {

// RGB CV_8UC3 plot of a cumulative histogram (x: error, y: share of frames 0..1).
cv::Mat plot_cumulative(const CumulativeHistogram& h, const std::string& x_label, const std::string& title,
                        int width = 640, int height = 400);
// RGB plot of a histogram of `values` over [0, max_value] with `bins` bins (values beyond go in the last).
cv::Mat plot_histogram(const std::vector<double>& values, double max_value, int bins, const std::string& x_label,
                       const std::string& title, int width = 640, int height = 400);

void write_cumulative_plot(const fs::path& path, const CumulativeHistogram& h, const std::string& x_label,
                           const std::string& title);
void write_histogram_plot(const fs::path& path, const std::vector<double>& values, double max_value, int bins,
                          const std::string& x_label, const std::string& title);

}  // namespace scr
