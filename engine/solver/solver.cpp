#include "solver/solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "core/options.h"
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

const std::vector<SolverField>& solver_fields() {
  using O = SolverOptions;
  static const std::vector<SolverField> fields = {
      {"hypotheses", "hypotheses", "K", "", "pose hypotheses per frame", true, 1, 1e6, &O::hypotheses, nullptr},
      {"inlier_threshold_px", "tau", "tau", "px", "inlier threshold, original image pixels", false, 1e-6, 1e6, nullptr,
       &O::inlier_threshold_px},
      {"refinement_steps", "refinement-steps", "R", "", "refinement steps at most", true, 0, 1000, &O::refinement_steps,
       nullptr},
      {"refinement_max_inliers", "refinement-inliers", "P", "", "inliers per refinement step at most", true, 3, 1e6,
       &O::refinement_max_inliers, nullptr},
      {"refinement_min_inliers", "refinement-min-inliers", "Q", "", "stop refining below this many inliers", true, 3,
       1e6, &O::refinement_min_inliers, nullptr},
      {"threads", "threads", "", "", "solver threads per frame (0 = all cores); the pose does not depend on it", true,
       0, 1024, &O::threads, nullptr},
  };
  return fields;
}

const SolverField* find_solver_field(const std::string& name) {
  for (const SolverField& f : solver_fields())
    if (name == f.key || name == f.flag || (f.symbol[0] && name == f.symbol)) return &f;
  return nullptr;
}

void SolverField::set(SolverOptions& o, double value, const std::string& name) const {
  if (integer && value != std::floor(value))
    throw Error("option " + name + ": " + format(value) + " is not an integer");
  if (!(value >= lo && value <= hi))  // NaN fails too
    throw Error("option " + name + " = " + format(value) + " is outside [" + format(lo) + ", " + format(hi) + "]");
  if (integer)
    o.*int_field = static_cast<int>(value);
  else
    o.*double_field = value;
}

std::string SolverField::format(double value) const {
  std::ostringstream os;
  os << value;
  return os.str();
}

void SolverOptions::check() const {
  for (const SolverField& f : solver_fields()) {
    const double v = f.get(*this);
    if (!(v >= f.lo && v <= f.hi))
      throw Error("option " + std::string(f.key) + " = " + f.format(v) + " is outside [" + f.format(f.lo) + ", " +
                  f.format(f.hi) + "]");
  }
  check_range("max_draws_per_hypothesis", max_draws_per_hypothesis, 1, 1000000);
  refine.check();
}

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

  RansacOptions ro;
  ro.hypotheses = options.hypotheses;
  ro.inlier_threshold_px = options.inlier_threshold_px;
  ro.max_draws_per_hypothesis = options.max_draws_per_hypothesis;
  ro.threads = options.threads;
  RansacOutput ransac;
  run_ransac(problem, ro, seed, &ransac);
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
  const double tau = options.inlier_threshold_px;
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
