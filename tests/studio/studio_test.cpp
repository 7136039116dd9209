// scr-studio under Xvfb: screenshots are not blank and show the engine's own images.
#include <gtest/gtest.h>

#include <cstdlib>
#include <opencv2/imgproc.hpp>

#include "common/test_support.h"
#include "data/image_io.h"
#include "data/scene.h"

namespace scr {
namespace {

bool have_xvfb() { return std::system("command -v xvfb-run > /dev/null 2>&1") == 0; }

// Runs scr-studio under xvfb-run with `args`; returns the exit status.
int run_studio(const std::string& args, const fs::path& log) {
  fs::path studio = test::build_dir() / "bin" / "scr-studio";
  std::string cmd = "xvfb-run -a -s '-screen 0 1920x1080x24' " + studio.string() + " " + args + " > " + log.string() + " 2>&1";
  int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// Best normalised squared difference of `needle` anywhere in `hay` (0 = exact match).
double best_match(const cv::Mat& hay, const cv::Mat& needle) {
  cv::Mat result;
  cv::matchTemplate(hay, needle, result, cv::TM_SQDIFF_NORMED);
  double min_v = 0;
  cv::minMaxLoc(result, &min_v);
  return min_v;
}

}  // namespace

TEST(studio, screenshot_shows_the_scene_frame) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run not installed";
  test::TempDir tmp;
  fs::path scene_dir = test::small_synthetic_scene("room", 160, 120, 4, 2);
  fs::path shot = tmp.path() / "shot.png";
  ASSERT_EQ(run_studio("--scene " + scene_dir.string() + " --screenshot " + shot.string() + " --frames 3 --size 1280x800",
                       tmp.path() / "log.txt"),
            0)
      << read_file_text(tmp.path() / "log.txt");
  cv::Mat img = read_color_image(shot);
  EXPECT_EQ(img.cols, 1280);
  EXPECT_EQ(img.rows, 800);
  cv::Scalar mean, stddev;
  cv::meanStdDev(img, mean, stddev);
  EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 10.0);  // not blank
  // The first training frame, as the engine loads it, appears in the window pixel for pixel.
  Scene scene = Scene::open(scene_dir);
  Frame f = scene.load(scene.frames(Split::kTrain)[0]);
  EXPECT_LT(best_match(img, f.color), 0.01);
  // And another frame does not (the check can fail).
  Frame other = scene.load(scene.frames(Split::kTest)[1]);
  EXPECT_GT(best_match(img, other.color), 0.01);
}

TEST(studio, bad_scene_path_is_a_message_not_a_crash) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run not installed";
  test::TempDir tmp;
  fs::path shot = tmp.path() / "shot.png";
  EXPECT_EQ(run_studio("--scene /no/such/scene --screenshot " + shot.string() + " --frames 2", tmp.path() / "log.txt"), 0);
  EXPECT_TRUE(fs::exists(shot));
  EXPECT_EQ(run_studio("--frobnicate", tmp.path() / "log2.txt"), 2);
}

}  // namespace scr
