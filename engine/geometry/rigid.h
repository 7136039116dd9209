// Rigid transforms in 3D. A Rigid3 is named by what it maps: `world_from_cam * p_cam = p_world`.
// 7-Scenes pose files hold world_from_cam (camera-to-world); PnP returns cam_from_world.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace scr {

struct Rigid3 {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Rigid3() = default;
  Rigid3(const Eigen::Matrix3d& r, const Eigen::Vector3d& t) : rotation(r), translation(t) {}

  // From / to a 4x4 homogeneous matrix [R t; 0 0 0 1]. from_matrix does not check the rotation.
  static Rigid3 from_matrix(const Eigen::Matrix4d& m);
  Eigen::Matrix4d matrix() const;

  Rigid3 inverse() const { return Rigid3(rotation.transpose(), -(rotation.transpose() * translation)); }
  Rigid3 operator*(const Rigid3& other) const {
    return Rigid3(rotation * other.rotation, rotation * other.translation + translation);
  }
  Eigen::Vector3d operator*(const Eigen::Vector3d& p) const { return rotation * p + translation; }
};

// The rotation nearest to `m` in the Frobenius norm (SVD; reflections are corrected to det = +1).
Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& m);

// max_i |sigma_i - 1| over the singular values of `m`: how far `m` is from an orthonormal matrix.
double orthonormality_error(const Eigen::Matrix3d& m);

// The unit quaternion (w, x, y, z) of a rotation (taken to the nearest rotation first), with w >= 0; and back
// (q need not be normalised). The pose files (eval/report.h, export/pose_files.h) write rotations this way.
Eigen::Vector4d quaternion_wxyz(const Eigen::Matrix3d& rotation);
Eigen::Matrix3d rotation_from_quaternion_wxyz(const Eigen::Vector4d& q);

// so(3) exponential map: axis-angle vector (radians) to rotation matrix, and its inverse.
Eigen::Matrix3d rotation_from_axis_angle(const Eigen::Vector3d& omega);
Eigen::Vector3d axis_angle_from_rotation(const Eigen::Matrix3d& rotation);

// Angle in degrees of the rotation r_a^T r_b (both taken to their nearest rotation first).
double rotation_angle_between_deg(const Eigen::Matrix3d& r_a, const Eigen::Matrix3d& r_b);

}  // namespace scr
