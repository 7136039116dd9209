// The mix: apply a sample's drawn mode, and the one-sample call.
#include "augment/augment.h"
#include "augment/frame_check.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace scr {

void apply_photometric(cv::Mat& color, const PhotometricParams& p) {
  CV_Assert(color.type() == CV_8UC3);
  if (p.identity() || color.empty()) return;
  const double mean_grey = (cv::mean(color)[0] + cv::mean(color)[1] + cv::mean(color)[2]) / 3.0;
  for (int v = 0; v < color.rows; ++v) {
    cv::Vec3b* row = color.ptr<cv::Vec3b>(v);
    for (int u = 0; u < color.cols; ++u) {
      const double grey = (row[u][0] + row[u][1] + row[u][2]) / 3.0;
      for (int c = 0; c < 3; ++c) {
        double x = grey + (row[u][c] - grey) * p.saturation;
        x = (mean_grey + (x - mean_grey) * p.contrast) * p.brightness;
        row[u][c] = static_cast<uint8_t>(std::clamp(std::lround(x), 0L, 255L));
      }
    }
  }
}

Frame apply_augment(const Frame& sample, const AugmentParams& params, const AugmentOptions& options,
                    Reproject3dStats* stats) {
  Frame out;
  switch (params.mode) {
    case AugmentMode::k2d:
      out = augment_2d(sample, params.affine, params.fill_rgb, options.subpixel_depth_ratio);
      break;
    case AugmentMode::k3d:
      out = augment_3d(sample, params.perturb, params.noise_seed, options, stats);
      break;
    case AugmentMode::kOriginal:
      check_augment_input(sample, "augment");
      out.id = sample.id;
      out.camera = sample.camera;
      out.world_from_cam = sample.world_from_cam;
      out.color = sample.color.clone();
      out.coords = sample.coords.clone();
      out.mask = sample.mask.clone();
      break;
  }
  apply_photometric(out.color, params.photometric);
  return out;
}

SampleRayCamera sample_ray_camera(const Frame& augmented, const AugmentParams& params) {
  SampleRayCamera c;
  c.centre_world = augmented.world_from_cam.translation;  // the camera centre: world_from_cam * 0
  c.focal_px = augmented.camera.fx * (params.mode == AugmentMode::k2d ? params.affine.scale : 1.0);
  return c;
}

AugmentResult augment_with_params(const Frame& sample, const AugmentOptions& options, uint64_t seed) {
  options.check();
  Rng rng(seed);
  AugmentResult r;
  r.params = sample_augment_params(options, rng);
  r.frame = apply_augment(sample, r.params, options);
  return r;
}

Frame augment(const Frame& sample, const AugmentOptions& options, uint64_t seed) {
  return augment_with_params(sample, options, seed).frame;
}

cv::Mat coords_at_stride(const cv::Mat& coords, int stride, const Eigen::Vector3d& eye_world, double depth_ratio) {
  CV_Assert(coords.type() == CV_32FC3);
  if (stride == 1) return coords;
  CV_Assert(stride >= 2 && stride % 2 == 0 && coords.cols % stride == 0 && coords.rows % stride == 0);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cv::Mat out(coords.rows / stride, coords.cols / stride, CV_32FC3, cv::Scalar(nan, nan, nan));
  const int half = stride / 2;
  for (int v = 0; v < out.rows; ++v)
    for (int u = 0; u < out.cols; ++u) {
      // The four pixels around the block's centre, (stride u + stride / 2 - 0.5, stride v + ...).
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      double near = std::numeric_limits<double>::infinity(), far = 0;
      bool valid = true;
      for (int dy = -1; dy <= 0 && valid; ++dy)
        for (int dx = -1; dx <= 0 && valid; ++dx) {
          const cv::Vec3f& c = coords.at<cv::Vec3f>(stride * v + half + dy, stride * u + half + dx);
          if (std::isnan(c[0])) {
            valid = false;
            break;
          }
          const Eigen::Vector3d p(c[0], c[1], c[2]);
          const double d = (p - eye_world).norm();
          near = std::min(near, d);
          far = std::max(far, d);
          sum += p;
        }
      if (!valid || far - near > depth_ratio * near) continue;
      const Eigen::Vector3d mean = sum / 4.0;
      out.at<cv::Vec3f>(v, u) =
          cv::Vec3f(static_cast<float>(mean.x()), static_cast<float>(mean.y()), static_cast<float>(mean.z()));
    }
  return out;
}

}  // namespace scr
