#include "vis/ransac_trace.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "core/error.h"
#include "solver/ransac.h"

namespace scr::ui {
namespace {

PoseError infinite_error() {
  PoseError e;
  e.rotation_deg = e.translation_m = std::numeric_limits<double>::infinity();
  return e;
}

// Marks of `cam_from_world` over the problem's correspondences (mapped back to the input's indices).
std::vector<Mark> marks_of(const PnpProblem& problem, size_t n, const Rigid3& cam_from_world, double tau,
                           std::vector<int>& scratch) {
  std::vector<Mark> marks(n, Mark::kUnusable);
  for (int i = 0; i < problem.size(); ++i) marks[problem.source_index(i)] = Mark::kOutlier;
  const int count = problem.collect_inliers(cam_from_world, tau, scratch.data());
  for (int j = 0; j < count; ++j) marks[problem.source_index(scratch[j])] = Mark::kInlier;
  return marks;
}

}  // namespace

void take_frame_run(RansacRun& run, FrameRun&& frame_run, const SolverOptions& solver) {
  run.solver = solver;
  run.correspondences = std::move(frame_run.correspondences);
  run.planted = std::move(frame_run.planted);
  run.result = std::move(frame_run.solver);
  run.network_ms = frame_run.network_ms;
  const size_t n = run.correspondences.size();
  const PnpProblem problem(run.correspondences, run.image_camera);
  std::vector<int> scratch(std::max(1, problem.size()));
  const double tau = run.solver.ransac.inlier_threshold_px;
  const SolverTrace& t = run.result.trace;
  run.hypothesis_marks.clear();
  run.max_score = 0;
  for (const HypothesisTrace& h : t.hypotheses) {
    if (h.valid)
      run.hypothesis_marks.push_back(marks_of(problem, n, h.cam_from_world, tau, scratch));
    else
      run.hypothesis_marks.emplace_back(n, Mark::kUnusable);
    run.max_score = std::max(run.max_score, h.score);
  }
  run.refinement.clear();
  Rigid3 previous = t.winner >= 0 ? t.hypotheses[t.winner].cam_from_world : Rigid3();
  for (const RefinementStepTrace& s : t.refinement) {
    RefinementView v;
    v.inliers = static_cast<int>(s.inliers.size());
    v.used = static_cast<int>(s.used.size());
    v.rms_before_px = s.rms_before_px;
    v.rms_after_px = s.rms_after_px;
    v.change = pose_error(s.cam_from_world.inverse(), previous.inverse());
    previous = s.cam_from_world;
    v.marks.assign(n, Mark::kUnusable);
    for (int i = 0; i < problem.size(); ++i) v.marks[problem.source_index(i)] = Mark::kOutlier;
    for (int i : s.inliers) v.marks[i] = Mark::kInlier;
    v.used_mask.assign(n, 0);
    for (int i : s.used) v.used_mask[i] = 1;
    run.refinement.push_back(std::move(v));
  }
  run.final_marks.assign(n, Mark::kUnusable);
  for (int i = 0; i < problem.size(); ++i) run.final_marks[problem.source_index(i)] = Mark::kOutlier;
  for (int i : run.result.inliers) run.final_marks[i] = Mark::kInlier;
  run.winner_error = t.winner >= 0 ? pose_error(t.hypotheses[t.winner].cam_from_world.inverse(), run.world_from_cam_gt)
                                   : infinite_error();
  run.final_error =
      run.result.success ? pose_error(run.result.world_from_cam, run.world_from_cam_gt) : infinite_error();
}

void set_solver_option(SolverOptions& solver, uint64_t& seed, const std::string& text) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) throw Error("'" + text + "': expected KEY=VALUE");
  const std::string key = text.substr(0, eq), v = text.substr(eq + 1);
  char* end = nullptr;
  const double value = std::strtod(v.c_str(), &end);
  if (v.empty() || *end || !std::isfinite(value)) throw Error("'" + text + "': the value is not a number");
  if (key == "seed") {
    if (value < 0 || value != std::floor(value) || value >= 0x1p64)
      throw Error("'" + text + "': the seed is a non-negative integer");
    seed = static_cast<uint64_t>(value);
    return;
  }
  const OptionField<SolverOptions>* f = find_field(solver_fields(), key);
  if (!f) {
    std::string keys;
    for (const OptionField<SolverOptions>& g : solver_fields())
      keys += std::string(g.key) + (*g.symbol ? std::string(" (") + g.symbol + ")" : "") + ", ";
    throw Error("solver option '" + key + "' does not exist (" + keys + "seed)");
  }
  SolverOptions o = solver;
  f->set_text(o, v, f->key);  // the field's own parsing: "1.5" is not an integer
  o.check();
  solver = o;
}

int player_step_count(const RansacRun& run) {
  return static_cast<int>(run.result.trace.hypotheses.size() + run.result.trace.refinement.size()) + 1;
}

PlayerStep player_step(const RansacRun& run, int step) {
  const int k = static_cast<int>(run.result.trace.hypotheses.size());
  const int r = static_cast<int>(run.result.trace.refinement.size());
  step = std::clamp(step, 0, k + r);
  if (step < k) return {PlayerStep::Kind::kHypothesis, step};
  if (step < k + r) return {PlayerStep::Kind::kRefinement, step - k};
  return {PlayerStep::Kind::kFinal, 0};
}

const std::vector<Mark>& step_marks(const RansacRun& run, int step) {
  const PlayerStep s = player_step(run, step);
  if (s.kind == PlayerStep::Kind::kHypothesis && s.index < static_cast<int>(run.hypothesis_marks.size()))
    return run.hypothesis_marks[s.index];
  if (s.kind == PlayerStep::Kind::kRefinement && s.index < static_cast<int>(run.refinement.size()))
    return run.refinement[s.index].marks;
  return run.final_marks;
}

}  // namespace scr::ui
