#include "vis/image_vis.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace scr::ui {

cv::Mat coords_to_rgb(const cv::Mat& coords, const Bounds3& bounds) {
  CV_Assert(coords.type() == CV_32FC3);
  cv::Mat out(coords.size(), CV_8UC3);
  Eigen::Vector3f extent = (bounds.max - bounds.min).cwiseMax(1e-6f);
  for (int v = 0; v < coords.rows; ++v) {
    const cv::Vec3f* in = coords.ptr<cv::Vec3f>(v);
    cv::Vec3b* o = out.ptr<cv::Vec3b>(v);
    for (int u = 0; u < coords.cols; ++u) {
      const cv::Vec3f& p = in[u];
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) {
        o[u] = kInvalidColor;
        continue;
      }
      for (int c = 0; c < 3; ++c) {
        float t = (p[c] - bounds.min[c]) / extent[c];
        o[u][c] = static_cast<uint8_t>(std::lround(std::clamp(t, 0.0f, 1.0f) * 255.0f));
      }
    }
  }
  return out;
}

cv::Mat depth_from_coords(const cv::Mat& coords, const Rigid3& world_from_cam) {
  CV_Assert(coords.type() == CV_32FC3);
  const Rigid3 cam_from_world = world_from_cam.inverse();
  const Eigen::Vector3d row = cam_from_world.rotation.row(2).transpose();
  const double tz = cam_from_world.translation.z();
  cv::Mat out(coords.size(), CV_32FC1);
  for (int v = 0; v < coords.rows; ++v) {
    const cv::Vec3f* in = coords.ptr<cv::Vec3f>(v);
    float* o = out.ptr<float>(v);
    for (int u = 0; u < coords.cols; ++u) {
      const cv::Vec3f& p = in[u];
      o[u] = std::isfinite(p[0]) ? static_cast<float>(row.x() * p[0] + row.y() * p[1] + row.z() * p[2] + tz) : NAN;
    }
  }
  return out;
}

cv::Vec3b heat_color(float t) {
  // OpenCV's Turbo map as a 256-entry table, made once by applying it to a ramp (it returns BGR).
  static const cv::Mat table = [] {
    cv::Mat ramp(1, 256, CV_8UC1), bgr, rgb;
    for (int i = 0; i < 256; ++i) ramp.at<uint8_t>(0, i) = static_cast<uint8_t>(i);
    cv::applyColorMap(ramp, bgr, cv::COLORMAP_TURBO);
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    return rgb;
  }();
  if (!std::isfinite(t)) return kInvalidColor;
  return table.at<cv::Vec3b>(0, static_cast<int>(std::lround(std::clamp(t, 0.0f, 1.0f) * 255.0f)));
}

cv::Mat colorize(const cv::Mat& values, float lo, float hi) {
  CV_Assert(values.type() == CV_32FC1);
  cv::Mat out(values.size(), CV_8UC3);
  const float scale = 1.0f / std::max(1e-9f, hi - lo);
  for (int v = 0; v < values.rows; ++v) {
    const float* in = values.ptr<float>(v);
    cv::Vec3b* o = out.ptr<cv::Vec3b>(v);
    for (int u = 0; u < values.cols; ++u)
      o[u] = std::isfinite(in[u]) ? heat_color((in[u] - lo) * scale) : kInvalidColor;
  }
  return out;
}

cv::Mat coordinate_error_m(const cv::Mat& predicted, const cv::Mat& ground_truth) {
  CV_Assert(predicted.type() == CV_32FC3 && ground_truth.type() == CV_32FC3);
  cv::Mat gt = ground_truth;
  if (gt.size() != predicted.size()) cv::resize(ground_truth, gt, predicted.size(), 0, 0, cv::INTER_NEAREST);
  cv::Mat out(predicted.size(), CV_32FC1);
  for (int v = 0; v < predicted.rows; ++v) {
    const cv::Vec3f* p = predicted.ptr<cv::Vec3f>(v);
    const cv::Vec3f* g = gt.ptr<cv::Vec3f>(v);
    float* o = out.ptr<float>(v);
    for (int u = 0; u < predicted.cols; ++u) {
      cv::Vec3f d = p[u] - g[u];
      float e = std::sqrt(d.dot(d));
      o[u] = std::isfinite(e) ? e : NAN;
    }
  }
  return out;
}

void finite_range(const cv::Mat& values, float& lo, float& hi) {
  CV_Assert(values.type() == CV_32FC1);
  lo = INFINITY;
  hi = -INFINITY;
  for (int v = 0; v < values.rows; ++v) {
    const float* p = values.ptr<float>(v);
    for (int u = 0; u < values.cols; ++u)
      if (std::isfinite(p[u])) {
        lo = std::min(lo, p[u]);
        hi = std::max(hi, p[u]);
      }
  }
  if (!std::isfinite(lo)) lo = 0, hi = 1;
  if (hi - lo < 1e-3f) hi = lo + 1e-3f;
}

double finite_median(const cv::Mat& values) {
  CV_Assert(values.type() == CV_32FC1);
  std::vector<float> v;
  v.reserve(values.total());
  for (int r = 0; r < values.rows; ++r) {
    const float* p = values.ptr<float>(r);
    for (int c = 0; c < values.cols; ++c)
      if (std::isfinite(p[c])) v.push_back(p[c]);
  }
  if (v.empty()) return NAN;
  auto mid = v.begin() + v.size() / 2;
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace scr::ui
