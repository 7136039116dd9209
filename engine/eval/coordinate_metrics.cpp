#include "eval/coordinate_metrics.h"

#include <cmath>
#include <limits>

#include "core/error.h"

namespace scr {
namespace {

bool finite3(const cv::Vec3f& p) { return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]); }

}  // namespace

double CoordinateAccuracy::share_within(size_t k) const {
  return compared ? static_cast<double>(within.at(k)) / compared : 0.0;
}

double CoordinateAccuracy::mean_error_within_m(size_t k) const {
  return within.at(k) ? error_sum_within.at(k) / within.at(k) : std::numeric_limits<double>::quiet_NaN();
}

double CoordinateAccuracy::mean_error_m() const {
  return compared ? error_sum / compared : std::numeric_limits<double>::quiet_NaN();
}

void CoordinateAccuracy::add(const CoordinateAccuracy& o) {
  if (thresholds_m.empty() && compared == 0 && predicted == 0 && ground_truth == 0) {
    *this = o;
    return;
  }
  if (o.thresholds_m != thresholds_m) fail("coordinate_accuracy", "cannot add accuracies with different thresholds");
  compared += o.compared;
  predicted += o.predicted;
  ground_truth += o.ground_truth;
  error_sum += o.error_sum;
  for (size_t k = 0; k < thresholds_m.size(); ++k) {
    within[k] += o.within[k];
    error_sum_within[k] += o.error_sum_within[k];
  }
}

CoordinateAccuracy coordinate_accuracy(const cv::Mat& predicted, const cv::Mat& ground_truth,
                                       const std::vector<double>& thresholds_m) {
  const char* where = "coordinate_accuracy";
  if (predicted.type() != CV_32FC3 || ground_truth.type() != CV_32FC3) fail(where, "images must be CV_32FC3");
  if (predicted.size() != ground_truth.size()) fail(where, "prediction and ground truth differ in size");
  for (double d : thresholds_m)
    if (!(d > 0) || !std::isfinite(d)) fail(where, "thresholds must be positive and finite");
  CoordinateAccuracy a;
  a.thresholds_m = thresholds_m;
  a.within.assign(thresholds_m.size(), 0);
  a.error_sum_within.assign(thresholds_m.size(), 0.0);
  for (int v = 0; v < predicted.rows; ++v) {
    const cv::Vec3f* p = predicted.ptr<cv::Vec3f>(v);
    const cv::Vec3f* g = ground_truth.ptr<cv::Vec3f>(v);
    for (int u = 0; u < predicted.cols; ++u) {
      bool pv = finite3(p[u]), gv = finite3(g[u]);
      a.predicted += pv;
      a.ground_truth += gv;
      if (!pv || !gv) continue;
      double dx = double(p[u][0]) - g[u][0], dy = double(p[u][1]) - g[u][1], dz = double(p[u][2]) - g[u][2];
      double err = std::sqrt(dx * dx + dy * dy + dz * dz);
      ++a.compared;
      a.error_sum += err;
      for (size_t k = 0; k < thresholds_m.size(); ++k)
        if (err <= thresholds_m[k]) {
          ++a.within[k];
          a.error_sum_within[k] += err;
        }
    }
  }
  return a;
}

}  // namespace scr
