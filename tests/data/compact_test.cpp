// The compact form of scene coordinates (data/compact_coords.h), the coordinate cache that stores it, and the
// store of training frames within a memory budget (data/frame_store.h), on made-up geometry, synthetic scenes
// and a scene folder of links that name the same few files many times (as a 7000-frame scene would, without
// 7000 frames).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <thread>

#include "common/test_support.h"
#include "data/compact_coords.h"
#include "data/coordinate_cache.h"
#include "data/frame_store.h"
#include "data/registration.h"
#include "data/scene.h"
#include "geometry/rigid.h"

namespace scr {
namespace {

double max_abs_difference(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat diff;
  cv::absdiff(a.reshape(1), b.reshape(1), diff);
  cv::patchNaNs(diff, 0);
  return cv::norm(diff, cv::NORM_INF);
}

bool same_frame(const Frame& a, const Frame& b) {
  return a.id == b.id && cv::norm(a.color, b.color, cv::NORM_INF) == 0 && cv::countNonZero(a.mask != b.mask) == 0 &&
         max_abs_difference(a.coords, b.coords) == 0 &&
         (a.world_from_cam.matrix() - b.world_from_cam.matrix()).norm() == 0;
}

}  // namespace

// The compact form keeps every valid coordinate to well under a millimetre (1/4 mm of depth, 1/16 px of
// where it projects), the mask exactly, and needs no orthonormal rotation.
TEST(data, compact_coordinates_round_trip_within_a_fraction_of_a_millimetre) {
  const SceneConfig config = test::made_up_calibrated_config();
  cv::Mat depth(240, 320, CV_16UC1, cv::Scalar(2000));
  depth(cv::Rect(140, 100, 40, 40)).setTo(1000);
  depth(cv::Rect(0, 0, 320, 20)).setTo(4500);
  depth.at<uint16_t>(5, 5) = 0;
  // A rotation 1e-4 off orthonormal, as 7-Scenes' are.
  Rigid3 world_from_depth(1.0001 * rotation_from_axis_angle(Eigen::Vector3d(0.1, 0.2, 0.3)), Eigen::Vector3d(1, 2, 3));
  const CoordinateImage ci = compute_scene_coordinates(depth, world_from_depth, config, config.color, config.color);
  const Rigid3 world_from_color = color_world_from_cam(world_from_depth, config);
  CompactLoss loss;
  const CompactCoords c = compact_coords(ci.coords, world_from_color, config.color, &loss);
  EXPECT_EQ(loss.dropped, 0);
  EXPECT_EQ(loss.clamped, 0);
  EXPECT_EQ(c.bytes(), 3u * 320 * 240);
  cv::Mat coords, mask;
  expand_coords(c, world_from_color, config.color, coords, mask);
  EXPECT_EQ(cv::countNonZero(mask != ci.mask), 0);
  EXPECT_GT(cv::countNonZero(mask), 0.7 * 320 * 240);
  // Per camera axis: the depth 0.125 mm (stretched by at most 1.7 along these rays), where it projects at most
  // 1/28 px, at 4.5 m and 262.5 px 0.61 mm; a world axis mixes the camera's three: at most 1.2 mm. Most
  // points are nearer and off by much less.
  const double err = max_abs_difference(coords, ci.coords);
  EXPECT_LT(err, 1.2e-3);
  EXPECT_GT(err, 0.0);  // it is a quantisation: something moved
  std::vector<float> errors;
  for (int v = 0; v < 240; ++v)
    for (int u = 0; u < 320; ++u)
      if (mask.at<uint8_t>(v, u))
        errors.push_back(static_cast<float>(cv::norm(coords.at<cv::Vec3f>(v, u) - ci.coords.at<cv::Vec3f>(v, u))));
  std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
  EXPECT_LT(errors[errors.size() / 2], 0.4e-3);
  // The expanded form is its own fixed point: compacting it again changes nothing.
  const CompactCoords again = compact_coords(coords, world_from_color, config.color);
  EXPECT_EQ(again.depth, c.depth);
  EXPECT_EQ(again.offset, c.offset);

  // What cannot be kept is counted: a point behind the camera and one beyond 16.38 m.
  cv::Mat odd = ci.coords.clone();
  odd.at<cv::Vec3f>(50, 50) = [&] {
    const Eigen::Vector3d w = world_from_color * Eigen::Vector3d(0, 0, -1);
    return cv::Vec3f(float(w.x()), float(w.y()), float(w.z()));
  }();
  odd.at<cv::Vec3f>(60, 60) = [&] {
    const Eigen::Vector3d w = world_from_color * config.color.backproject(60, 60, 20.0);
    return cv::Vec3f(float(w.x()), float(w.y()), float(w.z()));
  }();
  compact_coords(odd, world_from_color, config.color, &loss);
  EXPECT_EQ(loss.dropped, 2);
}

// A cache entry at 640x480 holds 3 bytes a pixel and its key: under 1 MB (the float32 XYZ it replaces took
// 3.7 MB); a frame read from it is the frame first computed, bit for bit.
TEST(data, a_cache_entry_at_640x480_is_under_a_megabyte) {
  test::TempDir tmp;
  const fs::path dir = test::small_synthetic_scene("room", 640, 480, 2, 1, 5);
  SceneOptions o;
  o.cache_dir = tmp.path() / "cache";
  const Scene scene = Scene::open(dir, o);
  const FrameId id = scene.frames(Split::kTrain)[0];
  const Frame cold = scene.load(id);
  const Frame cached = scene.load(id);
  EXPECT_TRUE(same_frame(cold, cached));
  SceneOptions off = o;
  off.use_cache = false;
  EXPECT_TRUE(same_frame(cold, Scene::open(dir, off).load(id)));  // the same ground truth without a cache
  std::vector<fs::path> entries;
  for (auto& e : fs::recursive_directory_iterator(o.cache_dir))
    if (e.is_regular_file()) entries.push_back(e.path());
  ASSERT_EQ(entries.size(), 1u);
  const auto bytes = fs::file_size(entries[0]);
  EXPECT_GT(bytes, 3u * 640 * 480);
  EXPECT_LE(bytes, 1u << 20);
  // A damaged entry is a miss: the frame is computed again, the same.
  fs::resize_file(entries[0], bytes - 1);
  EXPECT_TRUE(same_frame(cold, scene.load(id)));
  EXPECT_EQ(fs::file_size(entries[0]), bytes);  // and written again
}

TEST(data, cache_entries_that_are_not_whole_are_misses) {
  CompactCoords c;
  c.width = 3;
  c.height = 2;
  c.depth = {1, 2, 3, 4, 5, 0};
  c.offset = {0, 1, 2, 3, 4, 0xF0};
  test::TempDir tmp;
  const CoordinateCache cache(tmp.path());
  cache.put("a.bin", "key", c);
  const auto bytes = read_file_bytes(tmp.path() / "a.bin");
  const auto back = CoordinateCache::parse(bytes, "key");
  ASSERT_TRUE(back);
  EXPECT_EQ(back->depth, c.depth);
  EXPECT_EQ(back->offset, c.offset);
  EXPECT_FALSE(CoordinateCache::parse(bytes, "other key"));
  for (size_t n : {size_t{0}, size_t{3}, size_t{8}, size_t{12}, bytes.size() - 1}) {
    const std::vector<uint8_t> cut(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(n));
    EXPECT_FALSE(CoordinateCache::parse(cut, "key")) << n;
  }
  std::vector<uint8_t> longer = bytes;
  longer.push_back(0);
  EXPECT_FALSE(CoordinateCache::parse(longer, "key"));
}

// A scene of 60 training frames made of links to 3 frames' files: with a budget of 10 frames, 10 are kept
// and the resident bytes stay within the budget; every frame, kept or read again, is the scene's own.
TEST(data, frame_store_keeps_what_the_budget_holds_and_reads_the_rest) {
  const fs::path src = test::small_synthetic_scene("room", 160, 120, 3, 1, 9);
  test::TempDir tmp;
  const fs::path dir = tmp.path() / "linked";
  fs::create_directories(dir / "seq-01");
  fs::create_directories(dir / "seq-02");
  const int n = 60;
  for (int i = 0; i < n; ++i) {
    const FrameId from{"seq-01", i % 3}, to{"seq-01", i};
    for (const char* ext : {".color.png", ".depth.png", ".pose.txt"})
      fs::create_symlink(src / from.sequence / (from.stem() + ext), dir / to.sequence / (to.stem() + ext));
  }
  for (const char* ext : {".color.png", ".depth.png", ".pose.txt"})
    fs::create_symlink(src / "seq-02" / (std::string("frame-000000") + ext),
                       dir / "seq-02" / (std::string("frame-000000") + ext));
  std::ofstream(dir / "TrainSplit.txt") << "sequence1\n";
  std::ofstream(dir / "TestSplit.txt") << "sequence2\n";
  if (fs::exists(src / "scr_scene.json")) fs::copy_file(src / "scr_scene.json", dir / "scr_scene.json");

  SceneOptions o;
  o.cache_dir = tmp.path() / "cache";
  const Scene scene = Scene::open(dir, o);
  ASSERT_EQ(scene.frames(Split::kTrain).size(), size_t(n));
  const int64_t per_frame = 160 * 120 * 3 + 3 * 160 * 120;  // colour + compact coordinates
  const int64_t budget = 10 * per_frame + per_frame / 2;
  size_t progress_calls = 0;
  const FrameStore store(scene, scene.frames(Split::kTrain), budget, {}, [&](size_t, size_t) { ++progress_calls; });
  EXPECT_GT(progress_calls, 0u);
  EXPECT_EQ(store.size(), size_t(n));
  EXPECT_EQ(store.bytes_per_frame(), per_frame);
  EXPECT_EQ(store.resident_frames(), 10u);
  EXPECT_LE(store.resident_bytes(), budget);
  for (size_t i : {size_t{0}, size_t{9}, size_t{10}, size_t{59}})
    EXPECT_TRUE(same_frame(store.frame(i), scene.load(store.id(i)))) << i;
  EXPECT_EQ(store.reads(), 2);  // frames 10 and 59
  // Frames i and i + 3 are links to the same files: the same frame under another name.
  const Frame a = store.frame(1), b = store.frame(31);
  EXPECT_EQ(max_abs_difference(a.coords, b.coords), 0);
  // A store that may keep nothing still reads every frame, and stopping early leaves what was read.
  const FrameStore none(scene, scene.frames(Split::kTrain), 0);
  EXPECT_EQ(none.resident_frames(), 0u);
  EXPECT_EQ(none.mean_coordinate(), store.mean_coordinate());
  int asked = 0;
  const FrameStore stopped(scene, scene.frames(Split::kTrain), budget, [&] { return ++asked > 5; });
  EXPECT_TRUE(stopped.stopped());
  EXPECT_EQ(stopped.size(), 5u);
}

// The training loader's threads share one store (ThreadSanitizer runs this in scripts/tsan.sh): frames read
// from four threads at once, kept or read again, are the frames read one at a time.
TEST(data, frame_store_serves_threads_the_frames_it_serves_one) {
  test::TempDir tmp;
  SceneOptions o;
  o.cache_dir = tmp.path() / "cache";
  const Scene scene = Scene::open(test::small_synthetic_scene("room", 64, 48, 8, 1, 4), o);
  const FrameStore one(scene, scene.frames(Split::kTrain), 0);
  const FrameStore store(scene, scene.frames(Split::kTrain), 3 * one.bytes_per_frame());
  ASSERT_EQ(store.resident_frames(), 3u);
  std::vector<Frame> expected;
  for (size_t i = 0; i < one.size(); ++i) expected.push_back(one.frame(i));
  std::vector<int> same(4, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int round = 0; round < 3; ++round)
        for (size_t i = 0; i < store.size(); ++i)
          same[t] += same_frame(store.frame((i + t) % store.size()), expected[(i + t) % store.size()]);
    });
  for (auto& th : threads) th.join();
  for (int t = 0; t < 4; ++t) EXPECT_EQ(same[t], 3 * static_cast<int>(store.size())) << t;
  EXPECT_EQ(store.reads(), 4 * 3 * 5);  // the five frames not kept, read again each time
}

}  // namespace scr
