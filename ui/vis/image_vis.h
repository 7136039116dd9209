// Pictures of scene data for the Studio's image panels (and for the tests that check them): scene coordinates
// as colour (XYZ mapped to RGB over the scene's bounding box), depth and per-pixel error as colour-mapped
// images, and the colour map behind the colour bars. Plain OpenCV, no OpenGL: the GUI uploads the results.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "geometry/camera.h"
#include "geometry/rigid.h"

namespace scr::ui {

// An axis-aligned box in world coordinates (metres).
struct Bounds3 {
  Eigen::Vector3f min = Eigen::Vector3f::Constant(-1.0f);
  Eigen::Vector3f max = Eigen::Vector3f::Constant(1.0f);
  Eigen::Vector3f centre() const { return 0.5f * (min + max); }
  float diagonal() const { return (max - min).norm(); }
};

// Colour for an invalid pixel (NaN coordinates, no depth): dark grey.
inline const cv::Vec3b kInvalidColor(40, 40, 44);

// CV_32FC3 p_world (NaN invalid) -> CV_8UC3 RGB with R, G, B = (x, y, z) scaled from `bounds` to 0..255
// (clamped). The same function draws the ground-truth and the predicted images, so they compare.
cv::Mat coords_to_rgb(const cv::Mat& coords, const Bounds3& bounds);

// Depth along the optical axis (CV_32FC1 metres, NaN invalid) of each pixel's scene coordinate:
// z of cam_from_world * p_world.
cv::Mat depth_from_coords(const cv::Mat& coords, const Rigid3& world_from_cam);

// Google's Turbo colour map (OpenCV's COLORMAP_TURBO, 256 steps) used by the Studio: t in [0, 1] (clamped) -> RGB
// (dark blue, blue, cyan, green, yellow, red, dark red); NaN -> kInvalidColor.
cv::Vec3b heat_color(float t);
// CV_32FC1 values (NaN invalid) -> CV_8UC3 RGB with heat_color((v - lo) / (hi - lo)).
cv::Mat colorize(const cv::Mat& values, float lo, float hi);

// Per-pixel Euclidean distance |predicted - ground_truth| in metres (CV_32FC1, NaN where either is invalid).
// The ground truth is resampled (nearest pixel) to the prediction's size when they differ.
cv::Mat coordinate_error_m(const cv::Mat& predicted, const cv::Mat& ground_truth);

// Smallest and largest finite value of a CV_32FC1 image (0, 1 if none; hi >= lo + 1e-3): the depth range.
void finite_range(const cv::Mat& values, float& lo, float& hi);

// Median of the finite values of a CV_32FC1 image (NaN if none).
double finite_median(const cv::Mat& values);

}  // namespace scr::ui
