// The pinhole camera (no distortion). Pixel convention: integer coordinates are pixel centres, so pixel
// (0, 0) covers [-0.5, 0.5]^2 and a W x H image spans [-0.5, W - 0.5] x [-0.5, H - 0.5]. The camera looks down
// +z, x to the right, y down (OpenCV / 7-Scenes convention). Units: focal lengths and principal point in
// pixels; points in metres.
#pragma once

#include <Eigen/Core>

namespace scr {

struct PinholeCamera {
  int width = 640;
  int height = 480;
  double fx = 525.0;
  double fy = 525.0;
  double cx = 320.0;
  double cy = 240.0;

  // 7-Scenes' colour camera (focal 525) and depth camera (focal 585), principal point at (320, 240).
  static PinholeCamera seven_scenes_color() { return {640, 480, 525.0, 525.0, 320.0, 240.0}; }
  static PinholeCamera seven_scenes_depth() { return {640, 480, 585.0, 585.0, 320.0, 240.0}; }

  Eigen::Matrix3d K() const {
    Eigen::Matrix3d k;
    k << fx, 0, cx, 0, fy, cy, 0, 0, 1;
    return k;
  }

  // p_cam (metres, z > 0) -> pixel. No check of z.
  Eigen::Vector2d project(const Eigen::Vector3d& p_cam) const {
    return {fx * p_cam.x() / p_cam.z() + cx, fy * p_cam.y() / p_cam.z() + cy};
  }
  // Pixel (u, v) at depth z (metres along the optical axis) -> p_cam.
  Eigen::Vector3d backproject(double u, double v, double z) const { return {(u - cx) / fx * z, (v - cy) / fy * z, z}; }
  bool contains(double u, double v) const { return u >= -0.5 && v >= -0.5 && u < width - 0.5 && v < height - 0.5; }

  // The same camera for an image resampled to new_width x new_height covering the same field of view:
  // u' = (u + 0.5) * sx - 0.5 with sx = new_width / width (likewise v).
  PinholeCamera scaled_to(int new_width, int new_height) const;
};

// The pixel of a point scaled from one image size to another under the convention above.
inline double scale_pixel_coordinate(double u, double scale) { return (u + 0.5) * scale - 0.5; }

}  // namespace scr
