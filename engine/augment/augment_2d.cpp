// The 2D affine augmentation: colour bilinear with cv::warpAffine, coordinates and mask nearest with an
// explicit loop whose rounding is the documented one (floor(x + 0.5)), never blending coordinates across
// surfaces; optionally (subpixel_depth_ratio > 0) on the sampled position's own ray where the four source
// pixels around it lie on one surface. The same loop paints the pixels without a source in the fill colour.
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "augment/augment.h"
#include "augment/frame_check.h"

namespace scr {

Frame augment_2d(const Frame& sample, const Affine2dParams& params, const std::array<uint8_t, 3>& fill_rgb,
                 double subpixel_depth_ratio) {
  check_augment_input(sample, "augment 2d");
  if (!(params.scale > 0.0) || !std::isfinite(params.scale))
    fail("augment 2d", "scale must be positive and finite (got " + std::to_string(params.scale) + ")");
  if (!(subpixel_depth_ratio >= 0.0) || !std::isfinite(subpixel_depth_ratio))
    fail("augment 2d",
         "subpixel_depth_ratio must be >= 0 and finite (got " + std::to_string(subpixel_depth_ratio) + ")");
  const int w = sample.width(), h = sample.height();
  // For sub-pixel labels: each valid source pixel's depth in the sample's camera (0 where invalid or not in
  // front), computed once.
  cv::Mat depth;
  if (subpixel_depth_ratio > 0.0) {
    const Rigid3 cam_from_world = sample.world_from_cam.inverse();
    depth.create(h, w, CV_64FC1);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const float* q = sample.coords.ptr<float>(y) + 3 * x;
        double z = 0.0;
        if (sample.mask.ptr<uint8_t>(y)[x] && is_valid_point(q))
          z = (cam_from_world * Eigen::Vector3d(q[0], q[1], q[2])).z();
        depth.at<double>(y, x) = z > 0.0 ? z : 0.0;
      }
  }
  // The coordinate on the ray of source position (sx, sy), inverse depth interpolated bilinearly between the
  // four pixels around it (exact on a plane), if they are all valid and their depths differ by at most
  // subpixel_depth_ratio of the nearest.
  auto on_ray = [&](double sx, double sy, float* dst) {
    const int x0 = static_cast<int>(std::floor(sx)), y0 = static_cast<int>(std::floor(sy));
    if (x0 < 0 || y0 < 0 || x0 + 1 >= w || y0 + 1 >= h) return false;
    const double* r0 = depth.ptr<double>(y0) + x0;
    const double* r1 = depth.ptr<double>(y0 + 1) + x0;
    const double z[4] = {r0[0], r0[1], r1[0], r1[1]};
    const double z_min = std::min(std::min(z[0], z[1]), std::min(z[2], z[3]));
    const double z_max = std::max(std::max(z[0], z[1]), std::max(z[2], z[3]));
    if (!(z_min > 0.0) || z_max - z_min > subpixel_depth_ratio * z_min) return false;
    const double ax = sx - x0, ay = sy - y0;
    const double i0 = 1.0 / z[0], i1 = 1.0 / z[1], i2 = 1.0 / z[2], i3 = 1.0 / z[3];
    const double inv = (1 - ay) * ((1 - ax) * i0 + ax * i1) + ay * ((1 - ax) * i2 + ax * i3);
    const Eigen::Vector3d p = sample.world_from_cam * sample.camera.backproject(sx, sy, 1.0 / inv);
    dst[0] = static_cast<float>(p.x());
    dst[1] = static_cast<float>(p.y());
    dst[2] = static_cast<float>(p.z());
    return true;
  };
  const Eigen::Matrix<double, 2, 3> m = params.src_from_out(w, h);

  Frame out;
  out.id = sample.id;
  out.camera = sample.camera;
  out.world_from_cam = sample.world_from_cam;

  cv::Mat m_cv(2, 3, CV_64F);
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 3; ++c) m_cv.at<double>(r, c) = m(r, c);
  // Replicated border: a pixel with a source (see below) never blends in the fill colour; the loop below
  // paints every pixel without one.
  cv::warpAffine(sample.color, out.color, m_cv, sample.color.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                 cv::BORDER_REPLICATE);

  out.coords.create(h, w, CV_32FC3);
  out.mask.create(h, w, CV_8UC1);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const double m00 = m(0, 0), m01 = m(0, 1), m02 = m(0, 2), m10 = m(1, 0), m11 = m(1, 1), m12 = m(1, 2);
  const double x_end = w - 0.5, y_end = h - 0.5;
  for (int y = 0; y < h; ++y) {
    float* dst_c = out.coords.ptr<float>(y);
    uint8_t* dst_m = out.mask.ptr<uint8_t>(y);
    uint8_t* dst_rgb = out.color.ptr<uint8_t>(y);
    const double bx = m01 * y + m02, by = m11 * y + m12;
    for (int x = 0; x < w; ++x) {
      const double sx = m00 * x + bx, sy = m10 * x + by;
      bool valid = false;
      // Inside [-0.5, W - 0.5) x [-0.5, H - 0.5): the nearest pixel exists; sx + 0.5 >= 0, so the cast
      // truncates to floor(sx + 0.5). NaN fails the comparisons.
      if (sx >= -0.5 && sx < x_end && sy >= -0.5 && sy < y_end) {
        const int ix = static_cast<int>(sx + 0.5), iy = static_cast<int>(sy + 0.5);
        const float* src = sample.coords.ptr<float>(iy) + 3 * ix;
        if (!depth.empty() && on_ray(sx, sy, dst_c + 3 * x)) {
          valid = true;
        } else if (sample.mask.ptr<uint8_t>(iy)[ix] && is_valid_point(src)) {
          dst_c[3 * x] = src[0];
          dst_c[3 * x + 1] = src[1];
          dst_c[3 * x + 2] = src[2];
          valid = true;
        }
      } else {
        dst_rgb[3 * x] = fill_rgb[0];
        dst_rgb[3 * x + 1] = fill_rgb[1];
        dst_rgb[3 * x + 2] = fill_rgb[2];
      }
      if (!valid) dst_c[3 * x] = dst_c[3 * x + 1] = dst_c[3 * x + 2] = nan;
      dst_m[x] = valid ? 255 : 0;
    }
  }
  return out;
}

}  // namespace scr
