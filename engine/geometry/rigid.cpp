#include "geometry/rigid.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

namespace scr {

Rigid3 Rigid3::from_matrix(const Eigen::Matrix4d& m) {
  return Rigid3(m.topLeftCorner<3, 3>(), m.topRightCorner<3, 1>());
}

Eigen::Matrix4d Rigid3::matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = rotation;
  m.topRightCorner<3, 1>() = translation;
  return m;
}

Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& m) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d u = svd.matrixU();
  Eigen::Matrix3d v = svd.matrixV();
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  if ((u * v.transpose()).determinant() < 0) d(2, 2) = -1;
  return u * d * v.transpose();
}

double orthonormality_error(const Eigen::Matrix3d& m) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(m);
  Eigen::Vector3d s = svd.singularValues();
  return (s.array() - 1.0).abs().maxCoeff();
}

Eigen::Vector4d quaternion_wxyz(const Eigen::Matrix3d& rotation) {
  Eigen::Quaterniond q(nearest_rotation(rotation));
  q.normalize();
  Eigen::Vector4d out(q.w(), q.x(), q.y(), q.z());
  if (out[0] < 0) out = -out;
  return out;
}

Eigen::Matrix3d rotation_from_quaternion_wxyz(const Eigen::Vector4d& q) {
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
}

Eigen::Matrix3d rotation_from_axis_angle(const Eigen::Vector3d& omega) {
  double angle = omega.norm();
  if (angle < 1e-12) {
    // First-order expansion, then re-orthonormalise via the exact formula's limit.
    Eigen::Matrix3d k;
    k << 0, -omega.z(), omega.y(), omega.z(), 0, -omega.x(), -omega.y(), omega.x(), 0;
    return Eigen::Matrix3d::Identity() + k;
  }
  return Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix();
}

Eigen::Vector3d axis_angle_from_rotation(const Eigen::Matrix3d& rotation) {
  Eigen::AngleAxisd aa(rotation);
  return aa.axis() * aa.angle();
}

double rotation_angle_between_deg(const Eigen::Matrix3d& r_a, const Eigen::Matrix3d& r_b) {
  Eigen::Matrix3d d = nearest_rotation(r_a).transpose() * nearest_rotation(r_b);
  double c = std::clamp((d.trace() - 1.0) / 2.0, -1.0, 1.0);
  // acos is ill-conditioned near 0; use atan2 of sin and cos for small angles.
  Eigen::Vector3d w(d(2, 1) - d(1, 2), d(0, 2) - d(2, 0), d(1, 0) - d(0, 1));
  double s = 0.5 * w.norm();
  return std::atan2(s, c) * 180.0 / M_PI;
}

}  // namespace scr
