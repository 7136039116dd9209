#include "data/consistency.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace scr {

CrossFrameStats cross_frame_consistency(const Frame& a, const Frame& b) {
  cv::Mat grey_a, grey_b;
  cv::cvtColor(a.color, grey_a, cv::COLOR_RGB2GRAY);
  cv::cvtColor(b.color, grey_b, cv::COLOR_RGB2GRAY);
  const Rigid3 b_from_world = b.world_from_cam.inverse();
  std::vector<double> dist;
  double grey_sum = 0;
  for (int v = 0; v < a.coords.rows; ++v) {
    for (int u = 0; u < a.coords.cols; ++u) {
      if (!a.mask.at<uint8_t>(v, u)) continue;
      const cv::Vec3f& c = a.coords.at<cv::Vec3f>(v, u);
      Eigen::Vector3d p_world(c[0], c[1], c[2]);
      Eigen::Vector3d p_b = b_from_world * p_world;
      if (p_b.z() <= 1e-6) continue;
      Eigen::Vector2d px = b.camera.project(p_b);
      if (px.x() < 0 || px.y() < 0 || px.x() > b.width() - 1 || px.y() > b.height() - 1) continue;
      int iu = static_cast<int>(std::lround(px.x())), iv = static_cast<int>(std::lround(px.y()));
      if (!b.mask.at<uint8_t>(iv, iu)) continue;
      const cv::Vec3f& cb = b.coords.at<cv::Vec3f>(iv, iu);
      dist.push_back((p_world - Eigen::Vector3d(cb[0], cb[1], cb[2])).norm());
      // Bilinear grey of B.
      int x0 = std::min(static_cast<int>(px.x()), b.width() - 2),
          y0 = std::min(static_cast<int>(px.y()), b.height() - 2);
      double fx = px.x() - x0, fy = px.y() - y0;
      double g = (1 - fx) * (1 - fy) * grey_b.at<uint8_t>(y0, x0) + fx * (1 - fy) * grey_b.at<uint8_t>(y0, x0 + 1) +
                 (1 - fx) * fy * grey_b.at<uint8_t>(y0 + 1, x0) + fx * fy * grey_b.at<uint8_t>(y0 + 1, x0 + 1);
      grey_sum += std::abs(g - grey_a.at<uint8_t>(v, u));
    }
  }
  CrossFrameStats s;
  s.pixels = static_cast<int>(dist.size());
  if (dist.empty()) return s;
  std::nth_element(dist.begin(), dist.begin() + dist.size() / 2, dist.end());
  s.median_3d_m = dist[dist.size() / 2];
  s.mean_abs_grey = grey_sum / dist.size();
  return s;
}

}  // namespace scr
