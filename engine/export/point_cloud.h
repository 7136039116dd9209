// The point sets scr hands to other tools, as plain data in world coordinates (metres) with a colour per
// point: the points of one scene coordinate image (a frame's ground truth, or a network's prediction of it)
// and the scene's cloud, sampled from the ground truth of the training frames. The Studio's 3D view draws
// these very clouds and `scr export cloud` writes them (ply.h); docs/exports.md says what each one holds.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include <opencv2/core.hpp>

#include "data/scene.h"

namespace scr {

struct PointCloud {
  std::vector<float> xyz;    // 3 floats per point: p_world, metres
  std::vector<uint8_t> rgb;  // 3 bytes per point: red, green, blue
  size_t size() const { return xyz.size() / 3; }
  bool empty() const { return xyz.empty(); }
  void add(const float* p_world, const uint8_t* color) {
    xyz.insert(xyz.end(), p_world, p_world + 3);
    rgb.insert(rgb.end(), color, color + 3);
  }
};

// The points of a scene coordinate image (CV_32FC3, p_world per pixel, NaN where invalid): every `stride`-th
// pixel in both directions from (0, 0) whose three coordinates are finite, in row-major order, each coloured
// by `color`'s pixel (CV_8UC3 RGB; resized with INTER_AREA to the coordinates' size when it differs, as the
// network resizes its input, so a prediction at the network's size takes the colours the network saw; empty:
// grey 200). A frame's ground truth holds its valid depth pixels; a prediction has every pixel.
PointCloud image_points(const cv::Mat& coords, const cv::Mat& color, int stride = 1);
// The smallest stride whose grid holds at most `max_points` pixels of `image_size` (at least 1).
int stride_for_points(const cv::Size& image_size, int64_t max_points);

// One point per occupied cube of edge `voxel_m` (cubes aligned to the world origin): the mean position and
// the mean colour (rounded) of the points in it, cubes in the order of their first point. voxel_m > 0.
PointCloud voxel_downsample(const PointCloud& cloud, double voxel_m);

struct SceneCloudOptions {
  int64_t point_budget = 300000;  // points at most (before voxel_m); the Studio's --points
  int max_frames = 300;           // training frames read at most, evenly spaced (first and last included)
  uint64_t seed = 1;              // which pixels are taken
  double voxel_m = 0;             // > 0: then voxel_downsample with this edge (metres); 0: off
  void check() const;             // throws scr::Error naming the field
};

struct SceneCloud {
  PointCloud points;  // in a seeded random order once complete, so that any prefix is an even subsample
  int frames_used = 0, frames_skipped = 0, frames_total = 0;
  bool complete = false;  // false in the partial results given to `progress`, and after `should_stop`
};

// The scene's point cloud: the ground-truth scene coordinates (valid depth pixels, in world coordinates, with
// their colour) of up to max_frames training frames, point_budget / frames of them per frame, drawn at
// random (Rng::derive(seed, k) for the k-th frame read); then voxel_m's downsampling and the seeded shuffle.
// Deterministic for the scene (at its options' resolution) and the options. A frame that cannot be loaded
// is skipped when the scene skips bad frames (SceneOptions::skip_bad_frames), an error otherwise.
// `progress` gets a partial cloud every ~10 % of the frames; `should_stop` returning true ends early.
SceneCloud scene_point_cloud(const Scene& scene, const SceneCloudOptions& options,
                             const std::function<void(const SceneCloud&)>& progress = {},
                             const std::function<bool()>& should_stop = {});

}  // namespace scr
