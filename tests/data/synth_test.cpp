// The synthetic renderer: determinism, depth consistent with pose, no-return depth, stairs' repetition.
#include <gtest/gtest.h>

#include "common/test_support.h"
#include "data/consistency.h"
#include "data/scene.h"
#include "data/synth.h"

namespace scr {

TEST(data, synth_is_deterministic_for_a_seed) {
  SynthWorld a = SynthWorld::make("room", 5), b = SynthWorld::make("room", 5), c = SynthWorld::make("room", 6);
  PinholeCamera cam = PinholeCamera::seven_scenes_color().scaled_to(96, 72);
  Rigid3 pose = a.camera_path(1, 10)[4];
  EXPECT_LT((pose.matrix() - b.camera_path(1, 10)[4].matrix()).norm(), 1e-15);
  SynthView va = a.render(cam, pose), vb = b.render(cam, pose), vc = c.render(cam, pose);
  EXPECT_EQ(cv::norm(va.color, vb.color, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(va.depth_mm, vb.depth_mm, cv::NORM_INF), 0);
  EXPECT_GT(cv::norm(va.color, vc.color, cv::NORM_L1), 0);  // another seed, other textures
  // Different path indices are different paths (test paths are not copies of training ones).
  EXPECT_GT((a.camera_path(1, 10)[4].translation - a.camera_path(2, 10)[4].translation).norm(), 1e-3);
}

TEST(data, synth_depth_and_pose_agree_across_frames) {
  // Frame A's points projected into frame B land on B's own points: depth and poses are consistent.
  Scene scene = Scene::open(test::small_synthetic_scene("room", 320, 240, 40, 4), SceneOptions{});
  const auto& f = scene.frames(Split::kTrain);
  for (int gap : {1, 3, 6}) {
    CrossFrameStats s = cross_frame_consistency(scene.load(f[0]), scene.load(f[gap]));
    ASSERT_GT(s.pixels, 1000) << gap;
    EXPECT_LT(s.median_3d_m, 0.01) << gap;
    EXPECT_LT(s.mean_abs_grey, 25) << gap;
    std::printf("synthetic gap %d: median 3D %.2f mm, grey %.1f over %d px\n", gap, 1000 * s.median_3d_m,
                s.mean_abs_grey, s.pixels);
  }
}

TEST(data, synth_no_return_beyond_range_is_65535) {
  SynthWorld w = SynthWorld::make("room", 1);
  PinholeCamera cam = PinholeCamera::seven_scenes_color().scaled_to(64, 48);
  // Looking at the window (+x wall, z ~ 1.45 m) from the room centre: sky, no return.
  Eigen::Matrix3d r;
  r.col(2) = Eigen::Vector3d(1, 0, 0);
  r.col(0) = Eigen::Vector3d(0, -1, 0);
  r.col(1) = Eigen::Vector3d(0, 0, -1);
  SynthView v = w.render(cam, Rigid3(r, Eigen::Vector3d(1.5, 0, 1.45)));
  EXPECT_EQ(v.depth_mm.at<uint16_t>(24, 32), 65535);
  // A short range cuts off the far walls too.
  SynthView near = w.render(cam, Rigid3(r, Eigen::Vector3d(-2.5, 0, 1.2)), 1.0);
  EXPECT_EQ(near.depth_mm.at<uint16_t>(10, 32), 65535);
  SynthView far = w.render(cam, Rigid3(r, Eigen::Vector3d(-2.5, 0, 1.2)), 10.0);
  EXPECT_NE(far.depth_mm.at<uint16_t>(10, 32), 65535);
}

TEST(data, synth_stairs_steps_look_identical) {
  // Two cameras one step apart (0.3 m along, 0.18 m up) see the same image of the steps below them.
  SynthWorld w = SynthWorld::make("stairs", 3);
  PinholeCamera cam = PinholeCamera::seven_scenes_color().scaled_to(64, 48);
  Eigen::Matrix3d down;  // looking straight down, image x along world +x
  down.col(0) = Eigen::Vector3d(1, 0, 0);
  down.col(1) = Eigen::Vector3d(0, -1, 0);
  down.col(2) = Eigen::Vector3d(0, 0, -1);
  SynthView a = w.render(cam, Rigid3(down, Eigen::Vector3d(0.75, 0.0, 0.8)));
  SynthView b = w.render(cam, Rigid3(down, Eigen::Vector3d(1.05, 0.0, 0.98)));
  cv::Mat diff;
  cv::absdiff(a.color, b.color, diff);
  EXPECT_LT(cv::mean(diff)[0] + cv::mean(diff)[1] + cv::mean(diff)[2], 6.0);
  EXPECT_GT(cv::norm(a.color, cv::Mat(a.color.size(), CV_8UC3, cv::Scalar(0, 0, 0)), cv::NORM_L1), 0);
  EXPECT_THROW(SynthWorld::make("castle", 1), Error);
}

}  // namespace scr
