// The 2D affine augmentation: colour bilinear with cv::warpAffine, coordinates and mask nearest with an
// explicit loop whose rounding is the documented one (floor(x + 0.5)), never blending coordinates; the same
// loop paints the pixels without a source in the fill colour.
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "augment/augment.h"
#include "augment/frame_check.h"

namespace scr {

Frame augment_2d(const Frame& sample, const Affine2dParams& params, const std::array<uint8_t, 3>& fill_rgb) {
  check_augment_input(sample, "augment 2d");
  if (!(params.scale > 0.0) || !std::isfinite(params.scale))
    fail("augment 2d", "scale must be positive and finite (got " + std::to_string(params.scale) + ")");
  const int w = sample.width(), h = sample.height();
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
        if (sample.mask.ptr<uint8_t>(iy)[ix] && is_valid_point(src)) {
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
