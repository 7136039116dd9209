// Scene coordinates in 3 bytes a pixel, the form the coordinate cache stores and training holds in memory
// (0.92 MB a frame at 640x480 against 3.7 MB of float32 XYZ). A pixel's point is kept in its frame camera as
// the depth along the optical axis (uint16, units of 1/4 mm: 0.125 mm at most off, up to 16.38 m) and where it
// projects relative to the pixel's centre (4 bits each for u and v, units of 1/14 px over [-0.5, 0.5]: at
// most 1/28 px off, 0.2 mm at 3 m and 525 px). With the frame's pose and camera that gives the world point
// back (expand_coords). Every
// Frame's coordinates come through this form (Scene::load), cached or not, so that a frame's ground truth is
// the same whichever way it was read.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "data/frame.h"

namespace scr {

inline constexpr double kCompactDepthUnitM = 0.00025;  // 1/4 mm
inline constexpr double kCompactOffsetUnitPx = 1.0 / 14;

struct CompactCoords {
  int width = 0, height = 0;
  std::vector<uint16_t> depth;  // row-major, z in the frame camera in kCompactDepthUnitM; 0 = no coordinate
  std::vector<uint8_t> offset;  // row-major, low nibble du, high nibble dv (two's complement in [-7, 7],
                                // kCompactOffsetUnitPx)
  size_t bytes() const { return depth.size() * sizeof(uint16_t) + offset.size(); }
};

// What compact_coords could not keep: points behind the camera, beyond 16.38 m, or projecting more than
// 0.5 px (and half a unit) from their pixel's centre (their offset is clamped).
struct CompactLoss {
  int dropped = 0;  // left out (behind the camera or too far)
  int clamped = 0;  // kept with the offset clamped to the range
};

// `coords`: CV_32FC3 world points, NaN where invalid (a Frame's); `world_from_cam` and `camera`: the frame's.
// The rotation need not be orthonormal (7-Scenes' is not quite): the world-to-camera map is its exact inverse.
CompactCoords compact_coords(const cv::Mat& coords, const Rigid3& world_from_cam, const PinholeCamera& camera,
                             CompactLoss* loss = nullptr);
// The world points (CV_32FC3, NaN where invalid) and mask (CV_8UC1, 255 valid) of `c`.
void expand_coords(const CompactCoords& c, const Rigid3& world_from_cam, const PinholeCamera& camera, cv::Mat& coords,
                   cv::Mat& mask);

// A frame as training holds it: its colour at the output size and its compact coordinates.
struct CompactFrame {
  FrameId id;
  cv::Mat color;  // CV_8UC3, RGB
  CompactCoords coords;
  PinholeCamera camera;
  Rigid3 world_from_cam;
  size_t bytes() const { return color.total() * color.elemSize() + coords.bytes(); }
};

Frame expand(const CompactFrame& f);

}  // namespace scr
