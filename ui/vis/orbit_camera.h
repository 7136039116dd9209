// The 3D view's virtual camera: orbits a target point around the world's up axis, pans, zooms; gives the
// OpenGL view and projection matrices. Pure math (no OpenGL calls), so it is testable without a window.
#pragma once

#include <Eigen/Core>

#include "vis/image_vis.h"

namespace scr::ui {

class OrbitCamera {
 public:
  // Looks at the box from a 3/4 view above it, far enough to see all of it; `up` is the world's up axis.
  void reset(const Bounds3& bounds, const Eigen::Vector3f& up);
  void orbit(float dx_px, float dy_px);  // mouse drag in pixels: yaw about up, pitch (clamped)
  void pan(float dx_px, float dy_px, float viewport_height_px);
  void zoom(float wheel_steps);  // > 0 moves closer

  Eigen::Vector3f eye() const;
  Eigen::Matrix4f view() const;                    // world -> OpenGL eye (right-handed, -z forward)
  Eigen::Matrix4f projection(float aspect) const;  // perspective, fov_y_deg_
  float distance() const { return distance_; }
  const Eigen::Vector3f& target() const { return target_; }

 private:
  Eigen::Vector3f forward() const;  // unit vector from eye to target
  Eigen::Vector3f up_ = Eigen::Vector3f::UnitZ(), x_axis_ = Eigen::Vector3f::UnitX(),
                  y_axis_ = Eigen::Vector3f::UnitY();
  Eigen::Vector3f target_ = Eigen::Vector3f::Zero();
  float yaw_ = 0.8f, pitch_ = 0.6f, distance_ = 5.0f;  // radians, radians, metres
  float fov_y_deg_ = 50.0f, near_ = 0.01f, far_ = 100.0f;
};

// perspective and look-at in OpenGL conventions, column vectors.
Eigen::Matrix4f perspective_matrix(float fov_y_deg, float aspect, float near_m, float far_m);
Eigen::Matrix4f look_at_matrix(const Eigen::Vector3f& eye, const Eigen::Vector3f& target, const Eigen::Vector3f& up);

}  // namespace scr::ui
