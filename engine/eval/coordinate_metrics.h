// Scene-coordinate accuracy as in the paper's Table 4: of the pixels where both the prediction and the ground
// truth are valid, the share whose predicted p_world lies within d of the ground truth, and the mean error of
// those, for a few distances d. Accumulates over frames (pixel-weighted).
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace scr {

struct CoordinateAccuracy {
  std::vector<double> thresholds_m;      // the distances d, metres
  int64_t compared = 0;                  // pixels with a valid prediction and valid ground truth
  int64_t predicted = 0;                 // pixels with a valid (finite) prediction
  int64_t ground_truth = 0;              // pixels with valid ground truth
  std::vector<int64_t> within;           // per threshold: compared pixels with error <= d
  std::vector<double> error_sum_within;  // per threshold: sum of their errors (metres)
  double error_sum = 0;                  // sum of the errors of all compared pixels

  double share_within(size_t k) const;         // within[k] / compared (0 when nothing was compared)
  double mean_error_within_m(size_t k) const;  // error_sum_within[k] / within[k] (NaN when none)
  double mean_error_m() const;                 // error_sum / compared (NaN when none)
  // Adds another frame's counts; the thresholds must be the same (scr::Error otherwise).
  void add(const CoordinateAccuracy& other);
};

// `predicted` and `ground_truth`: CV_32FC3 p_world images of one size, NaN (any non-finite component) where
// invalid. Thresholds ascending or not, each > 0. Throws scr::Error on a type or size mismatch.
CoordinateAccuracy coordinate_accuracy(const cv::Mat& predicted, const cv::Mat& ground_truth,
                                       const std::vector<double>& thresholds_m = {0.05, 0.10});

}  // namespace scr
