// The minimal solver alone: the true pose is among P3P's solutions; degenerate triples give none.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/rng.h"
#include "geometry/rigid.h"
#include "solver/p3p.h"

namespace scr {
namespace {

Rigid3 random_pose(Rng& rng) {
  Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  q.normalize();
  return Rigid3(q.toRotationMatrix(), Eigen::Vector3d(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2)));
}

double pose_distance(const Rigid3& a, const Rigid3& b) {
  return (a.rotation - b.rotation).norm() + (a.translation - b.translation).norm();
}

TEST(solver, cubic_roots) {
  double roots[3];
  // (x - 1)(x + 2)(x - 3) = x^3 - 2x^2 - 5x + 6
  ASSERT_EQ(solve_cubic_real(1, -2, -5, 6, roots), 3);
  EXPECT_NEAR(roots[0], -2, 1e-12);
  EXPECT_NEAR(roots[1], 1, 1e-12);
  EXPECT_NEAR(roots[2], 3, 1e-12);
  // x^3 + x + 1: one real root near -0.6823278
  ASSERT_EQ(solve_cubic_real(2, 0, 2, 2, roots), 1);
  EXPECT_NEAR(roots[0], -0.6823278038280193, 1e-12);
  // Degree drops: 2x^2 - 8 = 0
  ASSERT_EQ(solve_cubic_real(0, 2, 0, -8, roots), 2);
  EXPECT_NEAR(roots[0], -2, 1e-12);
  EXPECT_NEAR(roots[1], 2, 1e-12);
  EXPECT_EQ(solve_cubic_real(0, 0, 0, 0, roots), 0);
}

TEST(solver, p3p_returns_true_pose_among_solutions) {
  Rng rng(11);
  int trials = 0, found = 0;
  double worst = 0;
  for (int t = 0; t < 2000; ++t) {
    Rigid3 cam_from_world = random_pose(rng);
    Rigid3 world_from_cam = cam_from_world.inverse();
    std::array<Eigen::Vector3d, 3> bearings, p_world;
    for (int i = 0; i < 3; ++i) {
      Eigen::Vector3d p_cam(rng.uniform(-1, 1), rng.uniform(-0.75, 0.75), 1.0);
      p_cam *= rng.uniform(0.5, 4.0);
      bearings[i] = p_cam.normalized();
      p_world[i] = world_from_cam * p_cam;
    }
    PoseSolutions sols;
    int n = p3p(bearings, p_world, &sols);
    ++trials;
    ASSERT_EQ(n, sols.count);
    ASSERT_LE(n, 4);
    double best = std::numeric_limits<double>::infinity();
    for (int k = 0; k < n; ++k) {
      const Rigid3& s = sols.cam_from_world[k];
      EXPECT_NEAR((s.rotation.transpose() * s.rotation - Eigen::Matrix3d::Identity()).norm(), 0, 1e-12);
      EXPECT_NEAR(s.rotation.determinant(), 1, 1e-12);
      // Every solution is consistent with the data: points in front, along their bearings.
      for (int i = 0; i < 3; ++i) {
        Eigen::Vector3d p = s * p_world[i];
        EXPECT_GT(p.z(), 0);
        EXPECT_NEAR(p.normalized().dot(bearings[i]), 1.0, 1e-8);
      }
      best = std::min(best, pose_distance(s, cam_from_world));
    }
    if (best < 1e-6) ++found;
    if (std::isfinite(best)) worst = std::max(worst, best);
  }
  // Near-degenerate random triples may lose a digit or two, but the true pose must be found essentially always.
  EXPECT_GE(found, trials - 2) << "worst distance " << worst;
}

TEST(solver, p3p_degenerate_inputs_give_no_solution) {
  PoseSolutions sols;
  Eigen::Vector3d a(0, 0, 3), b(0.5, 0, 3), c(1.0, 0, 3);
  std::array<Eigen::Vector3d, 3> bearings{a.normalized(), b.normalized(), c.normalized()};
  // Collinear scene points.
  EXPECT_EQ(p3p(bearings, {a, b, c}, &sols), 0);
  // Coincident scene points.
  EXPECT_EQ(p3p(bearings, {a, a, c}, &sols), 0);
  EXPECT_EQ(p3p(bearings, {a, a, a}, &sols), 0);
  // Parallel bearings.
  Eigen::Vector3d d(0, 1, 3);
  EXPECT_EQ(p3p({a.normalized(), a.normalized(), d.normalized()}, {a, b, d}, &sols), 0);
  // NaN / Inf / zero bearing.
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(p3p(bearings, {a, b, Eigen::Vector3d(nan, 0, 1)}, &sols), 0);
  EXPECT_EQ(p3p(bearings, {a, b, Eigen::Vector3d(inf, 0, 1)}, &sols), 0);
  EXPECT_EQ(p3p({a.normalized(), Eigen::Vector3d::Zero(), d.normalized()}, {a, b, d}, &sols), 0);
  EXPECT_EQ(sols.count, 0);
}

}  // namespace
}  // namespace scr
