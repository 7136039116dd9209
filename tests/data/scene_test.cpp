// Scene reading, registration geometry, downscaling, the cache and bad input, on synthetic scenes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "common/test_support.h"
#include "core/error.h"
#include "data/image_io.h"
#include "data/npy.h"
#include "data/registration.h"
#include "data/scene.h"

namespace scr {
namespace {

using test::error_of;
using test::no_cache;

// Max distance (px) between each valid coordinate's projection and its pixel centre.
double max_reprojection_px(const Frame& f) {
  Rigid3 cam_from_world = f.world_from_cam.inverse();
  double worst = 0;
  for (int v = 0; v < f.height(); ++v)
    for (int u = 0; u < f.width(); ++u) {
      if (!f.mask.at<uint8_t>(v, u)) continue;
      const cv::Vec3f& c = f.coords.at<cv::Vec3f>(v, u);
      Eigen::Vector2d px = f.camera.project(cam_from_world * Eigen::Vector3d(c[0], c[1], c[2]));
      worst = std::max(worst, std::max(std::abs(px.x() - u), std::abs(px.y() - v)));
    }
  return worst;
}

}  // namespace

TEST(data, synthetic_scene_lists_frames_and_loads) {
  Scene scene = Scene::open(test::small_synthetic_scene("room", 160, 120, 6, 3), no_cache());
  EXPECT_EQ(scene.config().registration, Registration::kNone);
  ASSERT_EQ(scene.frames(Split::kTrain).size(), 6u);
  ASSERT_EQ(scene.frames(Split::kTest).size(), 3u);
  EXPECT_EQ(scene.frames(Split::kTest)[0].sequence, "seq-02");
  Frame f = scene.load(scene.frames(Split::kTrain)[2]);
  EXPECT_EQ(f.width(), 160);
  EXPECT_EQ(f.color.type(), CV_8UC3);
  EXPECT_EQ(f.coords.type(), CV_32FC3);
  EXPECT_GT(f.valid_count(), 0.5 * 160 * 120);
  // NaN exactly where the mask is 0.
  for (int v = 0; v < f.height(); ++v)
    for (int u = 0; u < f.width(); ++u)
      ASSERT_EQ(std::isnan(f.coords.at<cv::Vec3f>(v, u)[0]), f.mask.at<uint8_t>(v, u) == 0);
  // Registered depth: each coordinate projects to its own pixel (millimetre depth quantisation aside).
  EXPECT_LT(max_reprojection_px(f), 0.05);
}

TEST(data, calibrated_registration_reprojects_into_colour_pixels_and_keeps_nearest) {
  // Depth camera sees a plane at 2 m with a square box at 1 m in front; a made-up extrinsic of 5 cm and 2
  // degrees; colour focal differs from depth focal like the Kinect's.
  const SceneConfig config = test::made_up_calibrated_config();
  cv::Mat depth(240, 320, CV_16UC1, cv::Scalar(2000));
  depth(cv::Rect(140, 100, 40, 40)).setTo(1000);
  depth.at<uint16_t>(5, 5) = 0;      // invalid
  depth.at<uint16_t>(5, 6) = 65535;  // invalid
  Rigid3 world_from_depth(rotation_from_axis_angle(Eigen::Vector3d(0.1, 0.2, 0.3)), Eigen::Vector3d(1, 2, 3));
  CoordinateImage ci = compute_scene_coordinates(depth, world_from_depth, config, config.color, config.color);
  Rigid3 world_from_color = color_world_from_cam(world_from_depth, config);
  // The colour pose is world_from_depth * inverse(color_from_depth).
  EXPECT_LT((world_from_color.matrix() - (world_from_depth * config.color_from_depth.inverse()).matrix()).norm(),
            1e-12);
  Frame f;
  f.coords = ci.coords;
  f.mask = ci.mask;
  f.color = cv::Mat(240, 320, CV_8UC3, cv::Scalar(0, 0, 0));
  f.camera = config.color;
  f.world_from_cam = world_from_color;
  EXPECT_LE(max_reprojection_px(f), 0.5 + 1e-3);  // float arithmetic
  // Every valid coordinate lies at depth 1 m or 2 m in the depth camera; the box's centre pixel shows the box.
  Rigid3 depth_from_world = world_from_depth.inverse();
  int on_box = 0, valid = 0;
  for (int v = 0; v < 240; ++v)
    for (int u = 0; u < 320; ++u) {
      if (!ci.mask.at<uint8_t>(v, u)) continue;
      ++valid;
      const cv::Vec3f& c = ci.coords.at<cv::Vec3f>(v, u);
      double z = (depth_from_world * Eigen::Vector3d(c[0], c[1], c[2])).z();
      ASSERT_TRUE(std::abs(z - 1.0) < 1e-4 || std::abs(z - 2.0) < 1e-4) << z;
      on_box += std::abs(z - 1.0) < 1e-4;
    }
  EXPECT_GT(valid, 0.7 * 320 * 240);
  EXPECT_GT(on_box, 1000);
  // Where the box and the wall behind it both land (the box's shifted silhouette), the nearer one wins:
  // the colour pixel at the box's projected centre holds a box point.
  Eigen::Vector3d box_centre_depth = config.depth.backproject(159.5, 119.5, 1.0);
  Eigen::Vector2d px = config.color.project(config.color_from_depth * box_centre_depth);
  const cv::Vec3f& c =
      ci.coords.at<cv::Vec3f>(static_cast<int>(std::lround(px.y())), static_cast<int>(std::lround(px.x())));
  EXPECT_NEAR((depth_from_world * Eigen::Vector3d(c[0], c[1], c[2])).z(), 1.0, 1e-4);
}

TEST(data, downscaled_frame_has_scaled_intrinsics_and_consistent_coordinates) {
  fs::path dir = test::small_synthetic_scene("room", 320, 240, 4, 2);
  Scene full = Scene::open(dir, no_cache());
  SceneOptions o = no_cache();
  o.width = 80;
  o.height = 60;
  Scene small = Scene::open(dir, o);
  const FrameId& id = full.frames(Split::kTrain)[1];
  Frame a = full.load(id), b = small.load(id);
  EXPECT_EQ(b.width(), 80);
  EXPECT_DOUBLE_EQ(b.camera.fx, a.camera.fx / 4);
  EXPECT_DOUBLE_EQ(b.camera.cx, (a.camera.cx + 0.5) / 4 - 0.5);
  // Each coordinate lies on its pixel's centre ray (a point from elsewhere in the pixel's footprint, as
  // the nearest-depth choice of a z-buffer gives, would be up to 0.5 px off: a bias the solver sees).
  EXPECT_LE(max_reprojection_px(b), 0.01);
  EXPECT_GT(b.valid_count(), 0.5 * 80 * 60);
  // The small frame's coordinate at a pixel is near the full frame's at the matching pixel (away from edges).
  int near = 0, total = 0;
  for (int v = 0; v < 60; ++v)
    for (int u = 0; u < 80; ++u) {
      if (!b.mask.at<uint8_t>(v, u)) continue;
      int fu = 4 * u + 2, fv = 4 * v + 2;
      if (!a.mask.at<uint8_t>(fv, fu)) continue;
      cv::Vec3f d = b.coords.at<cv::Vec3f>(v, u) - a.coords.at<cv::Vec3f>(fv, fu);
      ++total;
      near += cv::norm(d) < 0.05;
    }
  EXPECT_GT(near, 0.9 * total);
}

TEST(data, cache_returns_the_same_coordinates_and_never_writes_into_the_scene) {
  test::TempDir tmp;
  fs::path dir = test::copy_small_scene(tmp);
  SceneOptions o;
  o.cache_dir = tmp.path() / "cache";
  Scene scene = Scene::open(dir, o);
  const FrameId& id = scene.frames(Split::kTrain)[0];
  size_t files_before = std::distance(fs::recursive_directory_iterator(dir), fs::recursive_directory_iterator());
  Frame a = scene.load(id);
  Frame b = scene.load(id);  // from the cache
  size_t files_after = std::distance(fs::recursive_directory_iterator(dir), fs::recursive_directory_iterator());
  EXPECT_EQ(files_before, files_after);
  size_t cache_files = 0;
  for (auto& e : fs::recursive_directory_iterator(o.cache_dir)) cache_files += e.is_regular_file();
  EXPECT_EQ(cache_files, 1u);
  EXPECT_EQ(cv::countNonZero(a.mask != b.mask), 0);
  cv::Mat diff;
  cv::absdiff(a.coords.reshape(1), b.coords.reshape(1), diff);
  cv::patchNaNs(diff, 0);
  EXPECT_EQ(cv::norm(diff, cv::NORM_INF), 0);
  // A changed pose file invalidates the entry.
  Rigid3 moved = a.world_from_cam;
  moved.translation.x() += 1.0;
  write_pose_file(scene.paths(id).pose, moved);
  fs::last_write_time(scene.paths(id).pose, fs::last_write_time(scene.paths(id).pose) + std::chrono::seconds(2));
  Frame c = scene.load(id);
  int u = 80, v = 60;
  ASSERT_TRUE(c.mask.at<uint8_t>(v, u));
  EXPECT_NEAR(c.coords.at<cv::Vec3f>(v, u)[0] - a.coords.at<cv::Vec3f>(v, u)[0], 1.0, 1e-3);
}

TEST(data, unwritable_cache_is_a_warning_not_an_error) {
  SceneOptions o;
  o.cache_dir = "/proc/scr-no-such-cache";  // cannot be created
  Scene scene = Scene::open(test::small_synthetic_scene(), o);
  EXPECT_NO_THROW(scene.load(scene.frames(Split::kTrain)[0]));
}

TEST(data, bad_frames_are_errors_naming_the_file_or_skipped) {
  test::TempDir tmp;
  fs::path dir = test::copy_small_scene(tmp);
  Scene scene = Scene::open(dir, no_cache());
  const auto& frames = scene.frames(Split::kTrain);
  // Truncated depth.
  auto depth_bytes = read_file_bytes(scene.paths(frames[0]).depth);
  write_file_atomic(scene.paths(frames[0]).depth, depth_bytes.data(), depth_bytes.size() / 3);
  std::string e = error_of([&] { scene.load(frames[0]); });
  EXPECT_NE(e.find(scene.paths(frames[0]).depth.filename().string()), std::string::npos) << e;
  // Wrong image size.
  write_png(scene.paths(frames[1]).color, cv::Mat(100, 100, CV_8UC3, cv::Scalar(1, 2, 3)));
  e = error_of([&] { scene.load(frames[1]); });
  EXPECT_NE(e.find("100x100"), std::string::npos) << e;
  EXPECT_NE(e.find(".color.png"), std::string::npos) << e;
  // Pose with NaN; pose far from a rotation; missing pose.
  write_file_atomic(scene.paths(frames[2]).pose, std::string("1 0 0 nan\n0 1 0 0\n0 0 1 0\n0 0 0 1\n"));
  EXPECT_NE(error_of([&] { scene.load(frames[2]); }).find(".pose.txt"), std::string::npos);
  write_file_atomic(scene.paths(frames[3]).pose, std::string("1.02 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n"));
  EXPECT_NE(error_of([&] { scene.load(frames[3]); }).find("not a rotation"), std::string::npos);
  fs::remove(scene.paths(frames[4]).pose);
  EXPECT_NE(error_of([&] { scene.load(frames[4]); }).find("frame-000004.pose.txt"), std::string::npos);
  // An 8-bit depth file.
  write_png(scene.paths(frames[5]).depth, cv::Mat(120, 160, CV_8UC1, cv::Scalar(9)));
  EXPECT_NE(error_of([&] { scene.load(frames[5]); }).find("16-bit"), std::string::npos);
  // With skip_bad_frames the same frames are skipped with a warning.
  SceneOptions skip = no_cache();
  skip.skip_bad_frames = true;
  Scene lenient = Scene::open(dir, skip);
  for (const FrameId& id : lenient.frames(Split::kTrain))
    EXPECT_FALSE(lenient.load_or_skip(id).has_value()) << id.name();
  EXPECT_TRUE(lenient.load_or_skip(lenient.frames(Split::kTest)[0]).has_value());
}

TEST(data, bad_splits_and_folders_are_errors) {
  test::TempDir tmp;
  fs::path dir = test::copy_small_scene(tmp);
  EXPECT_NE(error_of([&] { Scene::open(tmp.path() / "nope"); }).find("nope"), std::string::npos);
  write_file_atomic(dir / "TestSplit.txt", std::string("# no sequences\r\n"));
  EXPECT_NE(error_of([&] { Scene::open(dir, no_cache()); }).find("empty split"), std::string::npos);
  write_file_atomic(dir / "TestSplit.txt", std::string("sequence2\nsequence9\n"));
  std::string e = error_of([&] { Scene::open(dir, no_cache()); });
  EXPECT_NE(e.find("seq-09"), std::string::npos) << e;
  SceneOptions skip = no_cache();
  skip.skip_bad_frames = true;
  EXPECT_EQ(Scene::open(dir, skip).frames(Split::kTest).size(), 3u);
  fs::remove(dir / "TrainSplit.txt");
  EXPECT_NE(error_of([&] { Scene::open(dir, no_cache()); }).find("TrainSplit.txt"), std::string::npos);
  EXPECT_THROW(split_from_string("validation"), Error);
}

TEST(data, frame_numbers_need_not_start_at_zero_and_per_frame_intrinsics_apply) {
  test::TempDir tmp;
  fs::path dir = test::copy_small_scene(tmp);
  fs::path seq = dir / "seq-01";
  for (int i = 5; i >= 0; --i)
    for (const char* ext : {".color.png", ".depth.png", ".pose.txt"}) {
      char from[64], to[64];
      std::snprintf(from, sizeof from, "frame-%06d%s", i, ext);
      std::snprintf(to, sizeof to, "frame-%06d%s", i + 150, ext);
      fs::rename(seq / from, seq / to);
    }
  Scene scene = Scene::open(dir, no_cache());
  ASSERT_EQ(scene.frames(Split::kTrain).size(), 6u);
  EXPECT_EQ(scene.frames(Split::kTrain)[0].number, 150);
  const FrameId& id = scene.frames(Split::kTrain)[0];
  Frame before = scene.load(id);
  write_file_atomic(scene.paths(id).intrinsics, std::string("140 140 79.5 59.5\n"));
  Frame after = scene.load(id);
  EXPECT_DOUBLE_EQ(after.camera.fx, 140);
  EXPECT_DOUBLE_EQ(after.camera.cy, 59.5);
  EXPECT_DOUBLE_EQ(before.camera.fx, 131.25);
}

TEST(data, scene_config_json_round_trip_and_errors) {
  SceneConfig c;
  c.registration = Registration::kNone;
  c.color = {320, 240, 200, 201, 160.5, 119.5};
  c.depth = c.color;
  SceneConfig d = SceneConfig::from_json(c.to_json(), "cfg");
  EXPECT_EQ(d.registration, Registration::kNone);
  EXPECT_DOUBLE_EQ(d.color.fy, 201);
  EXPECT_NE(error_of([] {
              SceneConfig::from_json(Json{{"regstration", "none"}}, "scene.json");
            }).find("regstration"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              SceneConfig::from_json(Json{{"registration", "maybe"}}, "scene.json");
            }).find("maybe"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              SceneConfig::from_json(Json{{"color", {{"fx", -3}}}}, "scene.json");
            }).find("color: key 'fx'"),
            std::string::npos);
  // Registered depth with one camera given: it is both.
  SceneConfig one = SceneConfig::from_json(
      Json{{"registration", "none"}, {"color", {{"width", 320}, {"height", 240}, {"fx", 250}, {"fy", 250}}}}, "c");
  EXPECT_DOUBLE_EQ(one.depth.fx, 250);
  EXPECT_DOUBLE_EQ(one.depth.cx, 160);
}

TEST(data, cli_coords_writes_the_frame_coordinates_and_errors_exit_nonzero) {
  test::TempDir tmp;
  fs::path scr = test::build_dir() / "bin" / "scr";
  if (!fs::exists(scr)) GTEST_SKIP() << "scr binary not built at " << scr;
  fs::path dir = test::small_synthetic_scene();
  fs::path out = tmp.path() / "c.npy";
  std::string cmd = scr.string() + " coords --no-cache --scene " + dir.string() +
                    " --frame seq-01/frame-000003 --out " + out.string() + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  Frame f = Scene::open(dir, no_cache()).load(FrameId::parse("seq-01/frame-000003"));
  cv::Mat c = read_npy(out);
  ASSERT_EQ(c.rows, f.coords.rows);
  cv::Mat diff;
  cv::absdiff(c.reshape(1), f.coords.reshape(1), diff);
  cv::patchNaNs(diff, 0);
  EXPECT_EQ(cv::norm(diff, cv::NORM_INF), 0);
  // A bad frame name and a missing scene are errors (exit 1), not crashes; a usage error exits 2.
  std::string bad = scr.string() + " coords --no-cache --scene " + dir.string() +
                    " --frame seq-01/frame-000999 --out " + out.string() + " > " + (tmp.path() / "err.txt").string() +
                    " 2>&1";
  EXPECT_EQ(WEXITSTATUS(std::system(bad.c_str())), 1);
  EXPECT_NE(read_file_text(tmp.path() / "err.txt").find("frame-000999"), std::string::npos);
  std::string usage = scr.string() + " coords --frobnicate > /dev/null 2>&1";
  EXPECT_EQ(WEXITSTATUS(std::system(usage.c_str())), 2);
  std::string info = scr.string() + " scene info " + (tmp.path() / "nowhere").string() + " > /dev/null 2>&1";
  EXPECT_EQ(WEXITSTATUS(std::system(info.c_str())), 1);
}

}  // namespace scr
