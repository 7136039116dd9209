#include <gtest/gtest.h>

#include "geometry/camera.h"
#include "geometry/pose_error.h"
#include "geometry/rigid.h"

namespace scr {

TEST(geometry, rigid_inverse_and_composition) {
  Rigid3 a(rotation_from_axis_angle(Eigen::Vector3d(0.1, -0.4, 0.3)), Eigen::Vector3d(1, 2, 3));
  Rigid3 b(rotation_from_axis_angle(Eigen::Vector3d(-0.2, 0.1, 0.9)), Eigen::Vector3d(-1, 0.5, 0));
  Eigen::Vector3d p(0.3, -0.7, 2.0);
  EXPECT_LT(((a * a.inverse()) * p - p).norm(), 1e-12);
  EXPECT_LT(((a * b) * p - a * (b * p)).norm(), 1e-12);
  EXPECT_LT((Rigid3::from_matrix(a.matrix()).matrix() - a.matrix()).norm(), 1e-15);
}

TEST(geometry, axis_angle_round_trip) {
  Eigen::Vector3d w(0.3, -1.1, 0.4);
  EXPECT_LT((axis_angle_from_rotation(rotation_from_axis_angle(w)) - w).norm(), 1e-12);
}

TEST(geometry, nearest_rotation_fixes_slightly_non_orthonormal_matrix) {
  Eigen::Matrix3d r = rotation_from_axis_angle(Eigen::Vector3d(0.5, 0.2, -0.3));
  Eigen::Matrix3d noisy = r * Eigen::Vector3d(1.0001, 0.9999, 1.0).asDiagonal();
  EXPECT_NEAR(orthonormality_error(noisy), 1e-4, 1e-9);
  Eigen::Matrix3d fixed = nearest_rotation(noisy);
  EXPECT_LT(orthonormality_error(fixed), 1e-12);
  EXPECT_NEAR(fixed.determinant(), 1.0, 1e-12);
  EXPECT_LT((fixed - r).norm(), 1e-8);
}

TEST(geometry, pose_error_is_zero_for_identical_non_orthonormal_rotation) {
  // 7-Scenes rotations are off orthonormal by ~1e-4; the raw trace formula would report a spurious angle.
  Eigen::Matrix3d r = rotation_from_axis_angle(Eigen::Vector3d(0.5, 0.2, -0.3));
  Eigen::Matrix3d gt = r * Eigen::Vector3d(1.0002, 0.9998, 1.0001).asDiagonal();
  PoseError e = pose_error(Rigid3(r, Eigen::Vector3d(1, 1, 1)), Rigid3(gt, Eigen::Vector3d(1, 1, 1.01)));
  EXPECT_LT(e.rotation_deg, 1e-4);
  EXPECT_NEAR(e.translation_m, 0.01, 1e-12);
  Rigid3 turned(r * rotation_from_axis_angle(Eigen::Vector3d(0, 0, 5.0 * M_PI / 180)), Eigen::Vector3d::Zero());
  EXPECT_NEAR(pose_error(turned, Rigid3(r, Eigen::Vector3d::Zero())).rotation_deg, 5.0, 1e-9);
}

TEST(geometry, camera_project_backproject) {
  PinholeCamera c = PinholeCamera::seven_scenes_color();
  Eigen::Vector3d p = c.backproject(100.25, 400.5, 2.5);
  Eigen::Vector2d uv = c.project(p);
  EXPECT_NEAR(uv.x(), 100.25, 1e-12);
  EXPECT_NEAR(uv.y(), 400.5, 1e-12);
  EXPECT_NEAR(p.z(), 2.5, 1e-15);
}

TEST(geometry, scaled_camera_sees_the_same_ray_at_the_scaled_pixel) {
  PinholeCamera c = PinholeCamera::seven_scenes_color();
  PinholeCamera s = c.scaled_to(160, 120);
  EXPECT_DOUBLE_EQ(s.fx, 131.25);
  EXPECT_DOUBLE_EQ(s.cx, (320 + 0.5) / 4 - 0.5);
  Eigen::Vector3d p(0.3, -0.2, 1.7);
  Eigen::Vector2d full = c.project(p), small = s.project(p);
  EXPECT_NEAR(small.x(), scale_pixel_coordinate(full.x(), 0.25), 1e-12);
  EXPECT_NEAR(small.y(), scale_pixel_coordinate(full.y(), 0.25), 1e-12);
  // The image corners map onto each other.
  EXPECT_DOUBLE_EQ(scale_pixel_coordinate(-0.5, 0.25), -0.5);
  EXPECT_DOUBLE_EQ(scale_pixel_coordinate(639.5, 0.25), 159.5);
}

}  // namespace scr
