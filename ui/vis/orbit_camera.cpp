#include "vis/orbit_camera.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace scr::ui {

Eigen::Matrix4f perspective_matrix(float fov_y_deg, float aspect, float near_m, float far_m) {
  const float f = 1.0f / std::tan(0.5f * fov_y_deg * static_cast<float>(M_PI) / 180.0f);
  Eigen::Matrix4f m = Eigen::Matrix4f::Zero();
  m(0, 0) = f / aspect;
  m(1, 1) = f;
  m(2, 2) = (far_m + near_m) / (near_m - far_m);
  m(2, 3) = 2 * far_m * near_m / (near_m - far_m);
  m(3, 2) = -1;
  return m;
}

Eigen::Matrix4f look_at_matrix(const Eigen::Vector3f& eye, const Eigen::Vector3f& target, const Eigen::Vector3f& up) {
  Eigen::Vector3f f = (target - eye).normalized();
  Eigen::Vector3f s = f.cross(up).normalized();
  Eigen::Vector3f u = s.cross(f);
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

void OrbitCamera::reset(const Bounds3& bounds, const Eigen::Vector3f& up) {
  up_ = up.norm() > 1e-6f ? up.normalized() : Eigen::Vector3f::UnitZ();
  // Any unit vector not parallel to up gives the horizontal basis.
  Eigen::Vector3f helper = std::abs(up_.x()) < 0.9f ? Eigen::Vector3f::UnitX() : Eigen::Vector3f::UnitY();
  x_axis_ = (helper - helper.dot(up_) * up_).normalized();
  y_axis_ = up_.cross(x_axis_);
  target_ = bounds.centre();
  yaw_ = -2.3f;
  pitch_ = 0.75f;
  const float radius = std::max(0.1f, 0.5f * bounds.diagonal());
  distance_ = radius / std::sin(0.5f * fov_y_deg_ * static_cast<float>(M_PI) / 180.0f);  // the bounding sphere fits
  near_ = std::max(0.005f, distance_ * 0.002f);
  far_ = distance_ * 20.0f + radius * 4.0f;
}

Eigen::Vector3f OrbitCamera::forward() const {
  // Direction from the target to the eye is (cos pitch (cos yaw x + sin yaw y) + sin pitch up).
  Eigen::Vector3f to_eye =
      std::cos(pitch_) * (std::cos(yaw_) * x_axis_ + std::sin(yaw_) * y_axis_) + std::sin(pitch_) * up_;
  return -to_eye;
}

Eigen::Vector3f OrbitCamera::eye() const { return target_ - distance_ * forward(); }

void OrbitCamera::orbit(float dx_px, float dy_px) {
  yaw_ -= dx_px * 0.008f;
  pitch_ = std::clamp(pitch_ + dy_px * 0.008f, -1.55f, 1.55f);
}

void OrbitCamera::pan(float dx_px, float dy_px, float viewport_height_px) {
  Eigen::Vector3f f = forward();
  Eigen::Vector3f s = f.cross(up_).normalized();
  Eigen::Vector3f u = s.cross(f);
  // A pixel at the target's depth spans this many metres.
  float metres_per_px = 2.0f * distance_ * std::tan(0.5f * fov_y_deg_ * static_cast<float>(M_PI) / 180.0f) /
                        std::max(1.0f, viewport_height_px);
  target_ += (-dx_px * s + dy_px * u) * metres_per_px;
}

void OrbitCamera::zoom(float wheel_steps) {
  distance_ = std::clamp(distance_ * std::pow(0.88f, wheel_steps), 0.02f, 500.0f);
}

Eigen::Matrix4f OrbitCamera::view() const { return look_at_matrix(eye(), target_, up_); }

Eigen::Matrix4f OrbitCamera::projection(float aspect) const {
  float near_m = std::max(0.002f, std::min(near_, distance_ * 0.01f));
  return perspective_matrix(fov_y_deg_, aspect, near_m, std::max(far_, distance_ * 20.0f));
}

}  // namespace scr::ui
