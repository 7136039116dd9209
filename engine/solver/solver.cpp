#include "solver/solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "core/rng.h"
#include "solver/ransac.h"

namespace scr {
namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// The refinement's random stream, independent of the hypotheses' streams derive(seed, k).
constexpr uint64_t kRefinementStream = ~0ull;

}  // namespace

const std::vector<OptionField<SolverOptions>>& solver_fields() {
  using O = SolverOptions;
  static const std::vector<OptionField<O>> fields = [] {
    std::vector<OptionField<O>> f = lift_fields(ransac_option_fields(), &O::ransac);
    f.push_back(with_symbol(int_field<O>("refinement_steps", "refinement-steps", "", 0, 1000, &O::refinement_steps,
                                         "refinement steps at most"),
                            "R"));
    f.push_back(with_symbol(int_field<O>("refinement_max_inliers", "refinement-inliers", "", 3, 1e6,
                                         &O::refinement_max_inliers, "inliers per refinement step at most"),
                            "P"));
    f.push_back(with_symbol(int_field<O>("refinement_min_inliers", "refinement-min-inliers", "", 3, 1e6,
                                         &O::refinement_min_inliers, "stop refining below this many inliers"),
                            "Q"));
    for (OptionField<O>& r : lift_fields(refine_option_fields(), &O::refine)) f.push_back(std::move(r));
    return f;
  }();
  return fields;
}

void SolverOptions::check() const { fields_check(solver_fields(), *this); }

const char* to_string(SolverStatus status) {
  switch (status) {
    case SolverStatus::kOk:
      return "ok";
    case SolverStatus::kInvalidCamera:
      return "invalid camera";
    case SolverStatus::kTooFewCorrespondences:
      return "too few correspondences";
    case SolverStatus::kNoValidHypothesis:
      return "no valid hypothesis";
  }
  return "unknown";
}

SolverResult solve_pose(const std::vector<Correspondence>& correspondences, const PinholeCamera& camera,
                        const SolverOptions& options, uint64_t seed) {
  options.check();
  const auto t_start = std::chrono::steady_clock::now();
  SolverResult result;
  auto finish = [&](SolverStatus status, const std::string& reason) {
    result.status = status;
    result.success = status == SolverStatus::kOk;
    result.reason = reason;
    result.world_from_cam = result.cam_from_world.inverse();
    result.timings.total_ms = ms_since(t_start);
    return result;
  };
  if (!(camera.fx > 0) || !(camera.fy > 0) || !std::isfinite(camera.fx) || !std::isfinite(camera.fy) ||
      !std::isfinite(camera.cx) || !std::isfinite(camera.cy))
    return finish(SolverStatus::kInvalidCamera, "camera focal lengths must be positive and finite");

  const PnpProblem problem(correspondences, camera);
  result.usable_correspondences = problem.size();
  if (problem.size() < 4) {
    std::ostringstream os;
    os << problem.size() << " usable correspondences of " << correspondences.size() << " (at least 4 needed)";
    return finish(SolverStatus::kTooFewCorrespondences, os.str());
  }

  RansacOutput ransac;
  run_ransac(problem, options.ransac, seed, &ransac);
  result.timings.sampling_ms = ransac.sampling_ms;
  result.timings.scoring_ms = ransac.scoring_ms;
  result.valid_hypotheses = ransac.valid;
  result.draws = ransac.draws;
  if (options.trace) {
    result.trace.hypotheses.resize(ransac.hypotheses.size());
    for (size_t k = 0; k < ransac.hypotheses.size(); ++k) {
      const Hypothesis& h = ransac.hypotheses[k];
      HypothesisTrace& t = result.trace.hypotheses[k];
      for (int j = 0; j < 4; ++j) t.sample[j] = h.sample[j] >= 0 ? problem.source_index(h.sample[j]) : -1;
      t.cam_from_world = h.cam_from_world;
      t.score = h.score;
      t.draws = h.draws;
      t.valid = h.valid;
    }
    result.trace.winner = ransac.winner;
  }
  if (ransac.winner < 0) {
    std::ostringstream os;
    os << "no valid hypothesis in " << ransac.draws << " draws (" << problem.size()
       << " usable correspondences; degenerate points or too many outliers)";
    return finish(SolverStatus::kNoValidHypothesis, os.str());
  }
  result.winner_score = ransac.hypotheses[ransac.winner].score;

  // Refinement: up to R steps on at most P sampled inliers of the current pose, while it has at least Q.
  const auto t_refine = std::chrono::steady_clock::now();
  Rigid3 pose = ransac.hypotheses[ransac.winner].cam_from_world;
  const int n = problem.size();
  std::vector<int> inliers(n), previous, pool(n), used;
  used.reserve(std::min(n, options.refinement_max_inliers));
  const double tau = options.ransac.inlier_threshold_px;
  const uint64_t refine_seed = Rng::derive(seed, kRefinementStream);
  for (int step = 0; step < options.refinement_steps; ++step) {
    const int count = problem.collect_inliers(pose, tau, inliers.data());
    if (count < options.refinement_min_inliers) break;
    const bool all_used = count <= options.refinement_max_inliers;
    // Nothing would change: the same inliers, all used, from the pose they converged to.
    if (all_used && step > 0 && previous.size() == static_cast<size_t>(count) &&
        std::equal(previous.begin(), previous.end(), inliers.begin()))
      break;
    used.clear();
    if (all_used) {
      used.assign(inliers.begin(), inliers.begin() + count);
    } else {
      // Partial Fisher-Yates: P of the inliers, uniformly, from this step's own stream.
      Rng rng(Rng::derive(refine_seed, static_cast<uint64_t>(step)));
      std::copy(inliers.begin(), inliers.begin() + count, pool.begin());
      for (int j = 0; j < options.refinement_max_inliers; ++j) {
        int pick = j + static_cast<int>(rng.below(static_cast<uint64_t>(count - j)));
        std::swap(pool[j], pool[pick]);
        used.push_back(pool[j]);
      }
      std::sort(used.begin(), used.end());
    }
    RefineReport rep = refine_pose_lm(camera, problem.pixels(), problem.points(), used.data(),
                                      static_cast<int>(used.size()), &pose, options.refine);
    ++result.refinement_steps;
    previous.assign(inliers.begin(), inliers.begin() + count);
    if (options.trace) {
      RefinementStepTrace t;
      t.inliers.resize(count);
      for (int j = 0; j < count; ++j) t.inliers[j] = problem.source_index(inliers[j]);
      t.used.resize(used.size());
      for (size_t j = 0; j < used.size(); ++j) t.used[j] = problem.source_index(used[j]);
      t.cam_from_world = pose;
      t.rms_before_px = rep.initial_rms_px;
      t.rms_after_px = rep.final_rms_px;
      t.iterations = rep.iterations;
      result.trace.refinement.push_back(std::move(t));
    }
  }
  const int count = problem.collect_inliers(pose, tau, inliers.data());
  result.inlier_count = count;
  result.inliers.resize(count);
  for (int j = 0; j < count; ++j) result.inliers[j] = problem.source_index(inliers[j]);
  result.timings.refinement_ms = ms_since(t_refine);
  result.cam_from_world = pose;
  return finish(SolverStatus::kOk, "");
}

}  // namespace scr
