// The top-level solver (Algorithm 1): accuracy, outliers, determinism across threads, degenerate input, trace.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include "common/test_support.h"
#include "geometry/pose_error.h"
#include "solver/ransac.h"
#include "solver/solver.h"
#include "solver/synthetic.h"

namespace scr {
namespace {

const PinholeCamera kCamera = PinholeCamera::seven_scenes_color();

TEST(solver, recovers_exact_pose_noise_free) {
  SyntheticProblemOptions o;
  o.noise_px = 0;
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    SyntheticProblem p = make_synthetic_problem(o, seed);
    SolverResult r = solve_pose(p.correspondences, kCamera, {}, seed);
    ASSERT_TRUE(r.success) << r.reason;
    EXPECT_EQ(r.status, SolverStatus::kOk);
    EXPECT_EQ(r.inlier_count, 1600);
    PoseError e = pose_error(r.world_from_cam, p.world_from_cam);
    EXPECT_LT(e.translation_m, 1e-7);
    EXPECT_LT(e.rotation_deg, 1e-5);
    EXPECT_NEAR((r.world_from_cam * r.cam_from_world).translation.norm(), 0, 1e-12);
  }
}

TEST(solver, accurate_under_pixel_noise) {
  SyntheticProblemOptions o;
  o.noise_px = 1;
  for (uint64_t seed = 10; seed < 15; ++seed) {
    SyntheticProblem p = make_synthetic_problem(o, seed);
    SolverResult r = solve_pose(p.correspondences, kCamera, {}, seed);
    ASSERT_TRUE(r.success) << r.reason;
    PoseError e = pose_error(r.world_from_cam, p.world_from_cam);
    EXPECT_LT(e.translation_m, 0.01) << "seed " << seed;
    EXPECT_LT(e.rotation_deg, 0.3) << "seed " << seed;
    EXPECT_GT(r.inlier_count, 1590);
    EXPECT_GE(r.refinement_steps, 1);
  }
}

TEST(solver, handles_70_percent_outliers) {
  SyntheticProblemOptions o;
  o.outlier_ratio = 0.7;
  for (uint64_t seed = 20; seed < 25; ++seed) {
    SyntheticProblem p = make_synthetic_problem(o, seed);
    SolverResult r = solve_pose(p.correspondences, kCamera, {}, seed);
    ASSERT_TRUE(r.success) << r.reason;
    PoseError e = pose_error(r.world_from_cam, p.world_from_cam);
    EXPECT_LT(e.translation_m, 0.02) << "seed " << seed;
    EXPECT_LT(e.rotation_deg, 0.5) << "seed " << seed;
    // About 480 true inliers; a few planted outliers may fall within tau by chance.
    EXPECT_GT(r.inlier_count, 450);
    EXPECT_LT(r.inlier_count, 560);
    int true_inliers_found = 0;
    for (int i : r.inliers) true_inliers_found += !p.is_outlier[i];
    EXPECT_GT(true_inliers_found, 450);
  }
}

TEST(solver, same_pose_for_any_thread_count) {
  SyntheticProblemOptions o;
  o.outlier_ratio = 0.5;
  SyntheticProblem p = make_synthetic_problem(o, 30);
  SolverOptions so;
  so.trace = true;
  so.ransac.threads = 1;
  SolverResult r1 = solve_pose(p.correspondences, kCamera, so, 77);
  ASSERT_TRUE(r1.success);
  for (int threads : {2, 4, 7}) {
    so.ransac.threads = threads;
    SolverResult r = solve_pose(p.correspondences, kCamera, so, 77);
    ASSERT_TRUE(r.success);
    EXPECT_TRUE(r.cam_from_world.rotation == r1.cam_from_world.rotation) << threads << " threads";
    EXPECT_TRUE(r.cam_from_world.translation == r1.cam_from_world.translation) << threads << " threads";
    EXPECT_EQ(r.inliers, r1.inliers);
    EXPECT_EQ(r.draws, r1.draws);
    EXPECT_EQ(r.trace.winner, r1.trace.winner);
    ASSERT_EQ(r.trace.hypotheses.size(), r1.trace.hypotheses.size());
    for (size_t k = 0; k < r.trace.hypotheses.size(); ++k) {
      EXPECT_EQ(r.trace.hypotheses[k].score, r1.trace.hypotheses[k].score);
      EXPECT_EQ(r.trace.hypotheses[k].sample, r1.trace.hypotheses[k].sample);
    }
  }
  // A different seed gives a different (but still good) run.
  so.ransac.threads = 1;
  SolverResult other = solve_pose(p.correspondences, kCamera, so, 78);
  ASSERT_TRUE(other.success);
  EXPECT_NE(other.trace.hypotheses[0].sample, r1.trace.hypotheses[0].sample);
}

TEST(solver, degenerate_inputs_fail_cleanly) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  SyntheticProblem p = make_synthetic_problem({}, 40);
  SolverOptions so;
  // Nothing at all.
  SolverResult r = solve_pose({}, kCamera, so, 1);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.status, SolverStatus::kTooFewCorrespondences);
  EXPECT_FALSE(r.reason.empty());
  // Three valid points.
  std::vector<Correspondence> three(p.correspondences.begin(), p.correspondences.begin() + 3);
  EXPECT_EQ(solve_pose(three, kCamera, so, 1).status, SolverStatus::kTooFewCorrespondences);
  // Many points, but only three usable: the rest invalid or non-finite.
  std::vector<Correspondence> mostly_bad = p.correspondences;
  for (size_t i = 3; i < mostly_bad.size(); ++i) {
    if (i % 3 == 0) mostly_bad[i].valid = false;
    if (i % 3 == 1) mostly_bad[i].p_world.y() = nan;
    if (i % 3 == 2) mostly_bad[i].pixel.x() = inf;
  }
  EXPECT_EQ(solve_pose(mostly_bad, kCamera, so, 1).status, SolverStatus::kTooFewCorrespondences);
  // All scene points coincident.
  std::vector<Correspondence> coincident = p.correspondences;
  for (auto& c : coincident) c.p_world = Eigen::Vector3d(1, 2, 3);
  r = solve_pose(coincident, kCamera, so, 1);
  EXPECT_EQ(r.status, SolverStatus::kNoValidHypothesis);
  EXPECT_LE(r.draws, so.ransac.hypotheses * so.ransac.max_draws_per_hypothesis);
  // All scene points on one line.
  std::vector<Correspondence> collinear = p.correspondences;
  for (size_t i = 0; i < collinear.size(); ++i) collinear[i].p_world = Eigen::Vector3d(0.001 * i, 0.002 * i, 3.0);
  EXPECT_EQ(solve_pose(collinear, kCamera, so, 1).status, SolverStatus::kNoValidHypothesis);
  // Only four distinct points, repeated: the draws see duplicates; still no crash.
  std::vector<Correspondence> repeated;
  for (int k = 0; k < 400; ++k) repeated.push_back(p.correspondences[k % 4]);
  r = solve_pose(repeated, kCamera, so, 1);
  EXPECT_TRUE(r.status == SolverStatus::kOk || r.status == SolverStatus::kNoValidHypothesis);
  // A bad camera.
  PinholeCamera bad = kCamera;
  bad.fx = 0;
  EXPECT_EQ(solve_pose(p.correspondences, bad, so, 1).status, SolverStatus::kInvalidCamera);
  bad.fx = nan;
  EXPECT_EQ(solve_pose(p.correspondences, bad, so, 1).status, SolverStatus::kInvalidCamera);
  // Non-finite entries among good data are skipped.
  std::vector<Correspondence> some_bad = p.correspondences;
  for (size_t i = 0; i < some_bad.size(); i += 5) some_bad[i].p_world.z() = nan;
  r = solve_pose(some_bad, kCamera, so, 1);
  ASSERT_TRUE(r.success) << r.reason;
  EXPECT_EQ(r.usable_correspondences, 1600 - 320);
  EXPECT_LT(pose_error(r.world_from_cam, p.world_from_cam).translation_m, 0.01);
  // Invalid options throw, naming the field.
  SolverOptions wrong;
  wrong.ransac.hypotheses = 0;
  try {
    solve_pose(p.correspondences, kCamera, wrong, 1);
    FAIL() << "expected scr::Error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("hypotheses"), std::string::npos);
  }
}

TEST(solver, trace_agrees_with_result) {
  SyntheticProblemOptions o;
  o.outlier_ratio = 0.4;
  SyntheticProblem p = make_synthetic_problem(o, 50);
  SolverOptions so;
  so.trace = true;
  SolverResult r = solve_pose(p.correspondences, kCamera, so, 5);
  ASSERT_TRUE(r.success);
  const SolverTrace& t = r.trace;
  ASSERT_EQ(t.hypotheses.size(), 256u);
  ASSERT_GE(t.winner, 0);
  int best = -1, first_best = -1, valid = 0, draws = 0;
  for (size_t k = 0; k < t.hypotheses.size(); ++k) {
    const HypothesisTrace& h = t.hypotheses[k];
    draws += h.draws;
    EXPECT_GE(h.draws, 1);
    for (int i : h.sample) EXPECT_TRUE(i >= 0 && i < 1600);  // the last draw, valid or not
    if (!h.valid) {
      EXPECT_EQ(h.score, 0);
      EXPECT_EQ(h.draws, so.ransac.max_draws_per_hypothesis);
      continue;
    }
    ++valid;
    if (h.score > best) best = h.score, first_best = static_cast<int>(k);
    for (int i : h.sample) EXPECT_TRUE(i >= 0 && i < 1600);
  }
  EXPECT_EQ(t.winner, first_best);  // argmax, ties to the lowest index
  EXPECT_EQ(t.hypotheses[t.winner].score, best);
  EXPECT_EQ(r.winner_score, best);
  EXPECT_EQ(r.valid_hypotheses, valid);
  EXPECT_EQ(r.draws, draws);

  // Refinement steps: each starts from the inliers of the previous pose (the winner's for the first).
  PnpProblem problem(p.correspondences, kCamera);
  std::vector<int> buf(problem.size());
  auto inliers_of = [&](const Rigid3& pose) {
    int n = problem.collect_inliers(pose, so.ransac.inlier_threshold_px, buf.data());
    std::vector<int> out;
    for (int j = 0; j < n; ++j) out.push_back(problem.source_index(buf[j]));
    return out;
  };
  ASSERT_EQ(static_cast<int>(t.refinement.size()), r.refinement_steps);
  ASSERT_GE(r.refinement_steps, 1);
  EXPECT_EQ(static_cast<int>(t.refinement[0].inliers.size()), best);
  Rigid3 previous = t.hypotheses[t.winner].cam_from_world;
  for (const RefinementStepTrace& step : t.refinement) {
    EXPECT_EQ(step.inliers, inliers_of(previous));
    EXPECT_GE(static_cast<int>(step.inliers.size()), so.refinement_min_inliers);
    EXPECT_EQ(step.used.size(), std::min<size_t>(step.inliers.size(), so.refinement_max_inliers));
    EXPECT_TRUE(std::is_sorted(step.used.begin(), step.used.end()));
    for (int i : step.used) EXPECT_TRUE(std::binary_search(step.inliers.begin(), step.inliers.end(), i));
    EXPECT_LE(step.rms_after_px, step.rms_before_px + 1e-12);
    previous = step.cam_from_world;
  }
  EXPECT_TRUE(r.cam_from_world.rotation == previous.rotation);
  EXPECT_EQ(r.inliers, inliers_of(previous));
  EXPECT_EQ(r.inlier_count, static_cast<int>(r.inliers.size()));
  EXPECT_GE(r.timings.total_ms, r.timings.sampling_ms + r.timings.scoring_ms);

  // Without trace nothing is recorded, and the pose is the same.
  so.trace = false;
  SolverResult plain = solve_pose(p.correspondences, kCamera, so, 5);
  EXPECT_TRUE(plain.trace.hypotheses.empty());
  EXPECT_TRUE(plain.trace.refinement.empty());
  EXPECT_TRUE(plain.cam_from_world.translation == r.cam_from_world.translation);
}

TEST(solver, refinement_respects_q) {
  SyntheticProblemOptions o;
  SyntheticProblem p = make_synthetic_problem(o, 60);
  SolverOptions so;
  so.trace = true;
  so.refinement_min_inliers = 5000;  // more than N: no step runs
  SolverResult r = solve_pose(p.correspondences, kCamera, so, 3);
  ASSERT_TRUE(r.success);
  EXPECT_EQ(r.refinement_steps, 0);
  EXPECT_TRUE(r.cam_from_world.translation == r.trace.hypotheses[r.trace.winner].cam_from_world.translation);
  so.refinement_min_inliers = 50;
  so.refinement_steps = 3;
  r = solve_pose(p.correspondences, kCamera, so, 3);
  EXPECT_EQ(r.refinement_steps, 3);
}

}  // namespace
}  // namespace scr

namespace scr {

// The registry of SolverOptions (solver_fields), RansacOptions' and RefineOptions' fields lifted into it: every
// field reads back the struct's default, takes a value in its range by key, flag and symbol, and refuses one
// outside it (or a fraction for an integer) naming the name it was given; check() uses the same ranges.
TEST(solver, options_registry_reads_back_defaults_and_names_bad_values) {
  using F = OptionField<SolverOptions>;
  const SolverOptions d;
  const std::vector<F>& fields = solver_fields();
  ASSERT_GE(fields.size(), 11u);
  EXPECT_DOUBLE_EQ(find_field(fields, "K")->number(d), 256);
  EXPECT_DOUBLE_EQ(find_field(fields, "tau")->number(d), 10);
  EXPECT_EQ(find_field(fields, "inlier_threshold_px"), find_field(fields, "tau"));
  EXPECT_EQ(find_field(fields, "refinement-inliers"), find_field(fields, "P"));
  EXPECT_EQ(find_field(fields, "nope"), nullptr);
  // The nested structs' members, through the one table.
  SolverOptions o;
  find_field(fields, "K")->set_text(o, "64", "K");
  find_field(fields, "max-draws")->set_text(o, "3", "max-draws");
  find_field(fields, "refine_max_iterations")->set_text(o, "7", "refine_max_iterations");
  find_field(fields, "refine-damping")->set_text(o, "0.5", "refine-damping");
  EXPECT_EQ(o.ransac.hypotheses, 64);
  EXPECT_EQ(o.ransac.max_draws_per_hypothesis, 3);
  EXPECT_EQ(o.refine.max_iterations, 7);
  EXPECT_EQ(o.refine.initial_damping, 0.5);
  EXPECT_EQ(fields_to_json(fields, o).at("refine_max_iterations"), 7);
  for (const F& f : fields) {
    SCOPED_TRACE(f.key);
    ASSERT_TRUE(f.is_number());
    const bool integer = f.type == FieldType::kInt;
    SolverOptions s;
    f.set_number(s, f.lo, f.key);
    EXPECT_DOUBLE_EQ(f.number(s), f.lo);
    EXPECT_NO_THROW(s.check());
    f.set_number(s, f.hi, f.key);
    EXPECT_DOUBLE_EQ(f.number(s), f.hi);
    const std::string err = test::error_of([&] { f.set_number(s, f.hi * 2 + 1, std::string("--") + f.flag); });
    EXPECT_NE(err.find(std::string("--") + f.flag), std::string::npos) << err;
    EXPECT_NE(err.find("out of range"), std::string::npos) << err;
    if (integer) {
      EXPECT_NE(test::error_of([&] { f.set_text(s, "3.5", f.key); }).find("integer"), std::string::npos);
    }
    // check() refuses the same value set behind the registry's back, naming the key.
    SolverOptions bad;
    if (integer)
      f.get<int>(bad) = static_cast<int>(f.hi) + 1;
    else
      f.get<double>(bad) = f.hi * 2 + 1;
    EXPECT_NE(test::error_of([&] { bad.check(); }).find(f.key), std::string::npos);
  }
}

}  // namespace scr
