// The RANSAC layer alone: prepared problem, inlier test, one hypothesis draw, the loop of K hypotheses.
#include <gtest/gtest.h>

#include <set>

#include "geometry/pose_error.h"
#include "solver/ransac.h"
#include "solver/synthetic.h"

namespace scr {
namespace {

TEST(solver, problem_keeps_usable_correspondences_only) {
  SyntheticProblem p = make_synthetic_problem({}, 1);
  p.correspondences[3].valid = false;
  p.correspondences[7].p_world.x() = std::numeric_limits<double>::quiet_NaN();
  p.correspondences[9].pixel.y() = std::numeric_limits<double>::infinity();
  PnpProblem problem(p.correspondences, PinholeCamera::seven_scenes_color());
  EXPECT_EQ(problem.size(), 1600 - 3);
  EXPECT_EQ(problem.source_index(3), 4);
  for (int i = 0; i < problem.size(); ++i) EXPECT_TRUE(is_usable(p.correspondences[problem.source_index(i)]));
}

TEST(solver, inlier_test_matches_reprojection_error) {
  SyntheticProblemOptions o;
  o.noise_px = 6;  // errors spread across the threshold
  SyntheticProblem p = make_synthetic_problem(o, 2);
  PnpProblem problem(p.correspondences, o.camera);
  const double tau = 10;
  const ScoringPose sp = problem.scoring_pose(p.cam_from_world);
  int expected = 0, compared = 0, sum = 0;
  for (int i = 0; i < problem.size(); ++i) {
    const Correspondence& c = p.correspondences[problem.source_index(i)];
    Eigen::Vector3d q = p.cam_from_world * c.p_world;
    double err = (o.camera.project(q) - c.pixel).norm();
    bool in = q.z() > 0 && err < tau;
    expected += in;
    sum += problem.is_inlier(sp, i, static_cast<float>(tau));
    // The float test may differ from the double one within rounding of the threshold only.
    if (std::abs(err - tau) < 1e-3) continue;
    ++compared;
    EXPECT_EQ(problem.is_inlier(sp, i, static_cast<float>(tau)), in) << "point " << i << " error " << err;
  }
  EXPECT_GT(compared, 1590);
  EXPECT_EQ(problem.count_inliers(p.cam_from_world, tau), sum);
  EXPECT_NEAR(sum, expected, 2);
  EXPECT_GT(expected, 800);
  EXPECT_LT(expected, 1600);
  std::vector<int> idx(problem.size());
  EXPECT_EQ(problem.collect_inliers(p.cam_from_world, tau, idx.data()), sum);
  // Behind the camera: nothing counts, even though (-x/-z) projects to the same pixel.
  Rigid3 flipped = p.cam_from_world;
  flipped.rotation = -flipped.rotation;
  flipped.translation = -flipped.translation;
  EXPECT_EQ(problem.count_inliers(flipped, tau), 0);
}

TEST(solver, hypothesis_draw_reprojects_its_four_points) {
  SyntheticProblemOptions o;
  o.outlier_ratio = 0.5;
  SyntheticProblem p = make_synthetic_problem(o, 3);
  PnpProblem problem(p.correspondences, o.camera);
  int valid = 0;
  for (uint64_t k = 0; k < 50; ++k) {
    Rng rng(Rng::derive(9, k));
    Hypothesis h = draw_hypothesis(problem, rng, 10, 10);
    EXPECT_GE(h.draws, 1);
    EXPECT_LE(h.draws, 10);
    if (!h.valid) continue;
    ++valid;
    std::set<int> distinct(h.sample.begin(), h.sample.end());
    EXPECT_EQ(distinct.size(), 4u);
    ScoringPose sp = problem.scoring_pose(h.cam_from_world);
    for (int i : h.sample) EXPECT_TRUE(problem.is_inlier(sp, i, 10.0f));
  }
  EXPECT_GT(valid, 10);
}

TEST(solver, ransac_winner_is_close_before_refinement) {
  SyntheticProblemOptions o;
  o.outlier_ratio = 0.5;
  SyntheticProblem p = make_synthetic_problem(o, 4);
  PnpProblem problem(p.correspondences, o.camera);
  RansacOptions ro;
  RansacOutput out;
  run_ransac(problem, ro, 123, &out);
  ASSERT_EQ(out.hypotheses.size(), 256u);
  ASSERT_GE(out.winner, 0);
  EXPECT_LE(out.draws, 256 * 10);
  int best = 0;
  for (const Hypothesis& h : out.hypotheses) best = std::max(best, h.score);
  EXPECT_EQ(out.hypotheses[out.winner].score, best);
  EXPECT_GT(best, 700);
  PoseError e = pose_error(out.hypotheses[out.winner].cam_from_world.inverse(), p.world_from_cam);
  EXPECT_LT(e.translation_m, 0.2);
  EXPECT_LT(e.rotation_deg, 5);
}

TEST(solver, ransac_with_too_few_points_has_no_winner) {
  SyntheticProblem p = make_synthetic_problem({}, 5);
  p.correspondences.resize(3);
  PnpProblem problem(p.correspondences, PinholeCamera::seven_scenes_color());
  RansacOutput out;
  run_ransac(problem, {}, 1, &out);
  EXPECT_EQ(out.winner, -1);
  EXPECT_EQ(out.valid, 0);
}

TEST(solver, parallel_chunks_cover_range_once) {
  for (int threads : {1, 2, 3, 8}) {
    std::vector<int> hits(37, 0);
    parallel_chunks(threads, 37, [&](int b, int e) {
      for (int i = b; i < e; ++i) ++hits[i];
    });
    for (int h : hits) EXPECT_EQ(h, 1);
  }
}

}  // namespace
}  // namespace scr
