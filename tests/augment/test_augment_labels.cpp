// Labels at a network's output stride (coords_at_stride: the point at each block's centre) and the photometric
// jitter (apply_photometric), the parts of a training sample the local network adds.
#include <gtest/gtest.h>

#include "augment_test_util.h"

namespace scr {
namespace {

// On a tilted plane, each block's label is the plane's point on the ray through the block's centre, the
// output pixel's centre under PinholeCamera::scaled_to (the pixel the solver puts the output at).
TEST(augment, strided_labels_are_the_points_at_the_block_centres) {
  const Frame f = test::plane_frame(64, 48, 2.0, 35.0);
  const cv::Mat labels = coords_at_stride(f.coords, 8, f.world_from_cam.translation, kStrideLabelDepthRatio);
  ASSERT_EQ(labels.cols, 8);
  ASSERT_EQ(labels.rows, 6);
  const PinholeCamera out_camera = f.camera.scaled_to(8, 6);
  const Rigid3 cam_from_world = f.world_from_cam.inverse();
  double worst_px = 0;
  for (int v = 0; v < labels.rows; ++v)
    for (int u = 0; u < labels.cols; ++u) {
      const cv::Vec3f& p = labels.at<cv::Vec3f>(v, u);
      ASSERT_FALSE(std::isnan(p[0])) << u << "," << v;
      const Eigen::Vector2d px = out_camera.project(cam_from_world * Eigen::Vector3d(p[0], p[1], p[2]));
      worst_px = std::max({worst_px, std::abs(px.x() - u), std::abs(px.y() - v)});
    }
  std::printf("strided labels: the worst projects %.2e output pixels from its pixel's centre\n", worst_px);
  EXPECT_LT(worst_px, 1e-3);  // exact but for the plane's curvature over one input pixel (and float32)
  // Stride 1 is the frame's own coordinates.
  EXPECT_EQ(coords_at_stride(f.coords, 1, f.world_from_cam.translation, kStrideLabelDepthRatio).data, f.coords.data);
}

// An invalid pixel among a block's four centre pixels, or a depth edge through them, leaves the block without a
// label instead of a point between two surfaces.
TEST(augment, strided_labels_leave_blocks_at_holes_and_depth_edges_out) {
  // Depth 2 m left of column 36, 3 m from it on: the edge runs between the centre pixels of the block at u = 4.
  Frame f = test::frame_from_depth_fn(64, 48, [](int u, int) { return u < 36 ? 2.0 : 3.0; });
  const float nan = std::numeric_limits<float>::quiet_NaN();
  f.coords.at<cv::Vec3f>(20, 12) = {nan, nan, nan};  // a hole at a centre pixel of the block (1, 2)
  const cv::Mat labels = coords_at_stride(f.coords, 8, f.world_from_cam.translation, kStrideLabelDepthRatio);
  int valid = 0;
  for (int v = 0; v < labels.rows; ++v)
    for (int u = 0; u < labels.cols; ++u) {
      const bool ok = !std::isnan(labels.at<cv::Vec3f>(v, u)[0]);
      valid += ok;
      if (u == 4 || (u == 1 && v == 2)) {
        EXPECT_FALSE(ok) << u << "," << v;
      }
    }
  EXPECT_EQ(valid, 8 * 6 - 6 - 1);  // the edge's column of blocks and the hole's block
}

TEST(augment, photometric_jitter_scales_brightness_contrast_and_saturation) {
  cv::Mat img(4, 4, CV_8UC3, cv::Scalar(100, 120, 140));
  img.at<cv::Vec3b>(0, 0) = {10, 20, 30};
  cv::Mat same = img.clone();
  apply_photometric(same, PhotometricParams{});
  EXPECT_EQ(cv::norm(same, img, cv::NORM_INF), 0.0);
  cv::Mat bright = img.clone();
  apply_photometric(bright, PhotometricParams{1.2, 1.0, 1.0});
  EXPECT_EQ(bright.at<cv::Vec3b>(1, 1), cv::Vec3b(120, 144, 168));
  cv::Mat grey = img.clone();
  apply_photometric(grey, PhotometricParams{1.0, 1.0, 0.0});  // no saturation: each pixel its channel mean
  EXPECT_EQ(grey.at<cv::Vec3b>(1, 1), cv::Vec3b(120, 120, 120));
  cv::Mat flat = img.clone();
  apply_photometric(flat, PhotometricParams{1.0, 0.0, 1.0});  // no contrast: every value the image's mean grey
  EXPECT_LE(cv::norm(flat.at<cv::Vec3b>(0, 0), flat.at<cv::Vec3b>(3, 3), cv::NORM_INF), 0.0);
  cv::Mat clipped = img.clone();
  apply_photometric(clipped, PhotometricParams{3.0, 1.0, 1.0});
  EXPECT_EQ(clipped.at<cv::Vec3b>(1, 1), cv::Vec3b(255, 255, 255));
  // The sampler draws the factors within the ranges, after the geometry's draws (which stay what they were).
  AugmentOptions o;
  o.brightness_max = 0.2;
  o.contrast_max = 0.1;
  o.saturation_max = 0.3;
  AugmentOptions plain;
  for (uint64_t seed = 1; seed <= 50; ++seed) {
    Rng a(seed), b(seed);
    const AugmentParams p = sample_augment_params(o, a), q = sample_augment_params(plain, b);
    EXPECT_GE(p.photometric.brightness, 0.8);
    EXPECT_LE(p.photometric.brightness, 1.2);
    EXPECT_GE(p.photometric.contrast, 0.9);
    EXPECT_LE(p.photometric.contrast, 1.1);
    EXPECT_GE(p.photometric.saturation, 0.7);
    EXPECT_LE(p.photometric.saturation, 1.3);
    EXPECT_EQ(p.affine.scale, q.affine.scale);
    EXPECT_EQ(p.noise_seed, q.noise_seed);
    EXPECT_TRUE(q.photometric.identity());
  }
}

}  // namespace
}  // namespace scr
