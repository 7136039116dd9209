// The refinement alone: Levenberg-Marquardt on SE(3) converges from a perturbed pose.
#include <gtest/gtest.h>

#include "geometry/pose_error.h"
#include "solver/refine.h"
#include "solver/synthetic.h"

namespace scr {
namespace {

TEST(solver, refine_converges_from_perturbed_pose) {
  SyntheticProblemOptions o;
  o.noise_px = 0;
  SyntheticProblem p = make_synthetic_problem(o, 5);
  std::vector<Eigen::Vector2d> pixels;
  std::vector<Eigen::Vector3d> points;
  for (const auto& c : p.correspondences) pixels.push_back(c.pixel), points.push_back(c.p_world);
  Rigid3 pose = p.cam_from_world;
  pose.rotation = rotation_from_axis_angle(Eigen::Vector3d(0.02, -0.03, 0.01)) * pose.rotation;
  pose.translation += Eigen::Vector3d(0.05, -0.02, 0.04);
  RefineOptions ro;
  ro.max_iterations = 30;
  RefineReport r = refine_pose_lm(o.camera, pixels.data(), points.data(), nullptr, 100, &pose, ro);
  EXPECT_TRUE(r.improved);
  EXPECT_EQ(r.points, 100);
  EXPECT_GT(r.initial_rms_px, 5.0);
  EXPECT_LT(r.final_rms_px, 1e-6);
  PoseError e = pose_error(pose.inverse(), p.world_from_cam);
  EXPECT_LT(e.translation_m, 1e-8);
  EXPECT_LT(e.rotation_deg, 1e-6);
}

TEST(solver, refine_leaves_pose_with_too_few_points) {
  SyntheticProblemOptions o;
  SyntheticProblem p = make_synthetic_problem(o, 6);
  std::vector<Eigen::Vector2d> pixels;
  std::vector<Eigen::Vector3d> points;
  for (const auto& c : p.correspondences) pixels.push_back(c.pixel), points.push_back(c.p_world);
  Rigid3 pose = p.cam_from_world;
  pose.translation.x() += 0.1;
  const Rigid3 before = pose;
  RefineReport r = refine_pose_lm(o.camera, pixels.data(), points.data(), nullptr, 2, &pose);
  EXPECT_FALSE(r.improved);
  EXPECT_EQ(pose.translation, before.translation);
}

}  // namespace
}  // namespace scr
