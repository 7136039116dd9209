// Real 7-Scenes frames from $SCR_TEST_DATA (../shared/data in CI): redkitchen-mini and stairs-sample.
#include <gtest/gtest.h>

#include "common/test_support.h"
#include "core/error.h"
#include "data/consistency.h"
#include "data/image_io.h"
#include "data/scene.h"

namespace scr {
namespace {

SceneOptions with(const std::string& registration) {
  SceneOptions o;
  o.registration = registration;
  o.use_cache = false;
  return o;
}

}  // namespace

TEST(data, real_redkitchen_lists_and_loads) {
  SCR_REQUIRE_TEST_DATA(root);
  Scene scene = Scene::open(root / "redkitchen-mini", with(""));
  EXPECT_EQ(scene.config().registration, Registration::kCalibrated);
  ASSERT_EQ(scene.frames(Split::kTrain).size(), 40u);
  ASSERT_EQ(scene.frames(Split::kTest).size(), 10u);
  EXPECT_EQ(scene.frames(Split::kTrain)[0].number, 150);
  EXPECT_EQ(scene.frames(Split::kTest)[0].name(), "seq-02/frame-000190");
  Frame f = scene.load(scene.frames(Split::kTrain)[0]);
  EXPECT_DOUBLE_EQ(f.camera.fx, 525);
  // The depth camera's narrower field of view leaves the colour image's border without coordinates.
  double share = static_cast<double>(f.valid_count()) / f.mask.total();
  EXPECT_GT(share, 0.5);
  EXPECT_LT(share, 0.95);
  EXPECT_EQ(f.mask.at<uint8_t>(240, 2), 0);
}

TEST(data, real_redkitchen_cross_frame_geometry_and_colour) {
  SCR_REQUIRE_TEST_DATA(root);
  Scene calibrated = Scene::open(root / "redkitchen-mini", with("calibrated"));
  Scene none = Scene::open(root / "redkitchen-mini", with("none"));
  const auto& frames = calibrated.frames(Split::kTrain);
  Frame a_cal = calibrated.load(frames[0]), a_none = none.load(frames[0]);
  double sum_cal = 0, sum_none = 0;
  for (int gap : {3, 10, 20, 39}) {
    CrossFrameStats c = cross_frame_consistency(a_cal, calibrated.load(frames[gap]));
    CrossFrameStats n = cross_frame_consistency(a_none, none.load(frames[gap]));
    std::printf(
        "frames %s -> +%d: median 3D %.2f cm (calibrated) %.2f cm (none); grey |diff| %.1f (calibrated) %.1f (none)\n",
        frames[0].name().c_str(), gap, 100 * c.median_3d_m, 100 * n.median_3d_m, c.mean_abs_grey, n.mean_abs_grey);
    ASSERT_GT(c.pixels, 50000);
    // (1) Geometry: a few cm at most, in both modes (both use consistent depth geometry).
    EXPECT_LT(c.median_3d_m, 0.03);
    EXPECT_LT(n.median_3d_m, 0.03);
    // (2) Colour: the registration is right only in calibrated mode, and the gap widens with the motion.
    if (gap >= 10) {
      EXPECT_LT(c.mean_abs_grey, n.mean_abs_grey) << gap;
      sum_cal += c.mean_abs_grey;
      sum_none += n.mean_abs_grey;
    }
  }
  EXPECT_LT(sum_cal, 0.85 * sum_none);
}

TEST(data, real_stairs_sample_reads_jpg_colour) {
  SCR_REQUIRE_TEST_DATA(root);
  Scene scene = Scene::open(root / "stairs-sample", with(""));
  EXPECT_EQ(scene.paths(scene.frames(Split::kTrain)[0]).color.extension(), ".jpg");
  EXPECT_EQ(scene.frames(Split::kTrain).size(), 6u);  // sequence2, sequence3: 3 frames each
  EXPECT_EQ(scene.frames(Split::kTest).size(), 6u);   // sequence1, sequence4
  Frame f = scene.load(scene.frames(Split::kTest)[0]);
  EXPECT_EQ(f.width(), 640);
  EXPECT_EQ(f.color.type(), CV_8UC3);
  EXPECT_GT(f.valid_count(), 1000);
}

TEST(data, real_frame_png_written_exactly) {
  // A real colour frame and its 16-bit depth (0 = invalid) written by encode_png come back bit for bit at the
  // default level and scr synth's; the figures of `scr bench data` are docs/benchmarks.md's.
  SCR_REQUIRE_TEST_DATA(root);
  const fs::path dir = root / "redkitchen-mini" / "seq-01";
  const cv::Mat color = read_color_image(dir / "frame-000150.color.png");
  const cv::Mat depth = read_depth_image(dir / "frame-000150.depth.png");
  for (int level : {-1, 1}) {
    std::vector<uint8_t> png = encode_png(color, level);
    EXPECT_EQ(cv::norm(decode_color_image(png.data(), png.size(), "color"), color, cv::NORM_INF), 0) << level;
    png = encode_png(depth, level);
    EXPECT_EQ(cv::norm(decode_depth_image(png.data(), png.size(), "depth"), depth, cv::NORM_INF), 0) << level;
  }
}

}  // namespace scr
