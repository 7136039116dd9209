#include "eval/oracle.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/options.h"
#include "core/rng.h"

namespace scr {

void OracleOptions::check() const {
  source().check();  // noise_px, noise_m, outlier_ratio, outlier_mode
  grid.check();
  solver.check();
  thresholds.check();
  histograms.check();
}

CoordinateSource OracleOptions::source() const {
  CoordinateSource s;
  s.oracle = true;
  s.noise_px = noise_px;
  s.noise_m = noise_m;
  s.outlier_ratio = outlier_ratio;
  s.outlier_mode = outlier_mode;
  return s;
}

OracleOptions oracle_options(const CoordinateSource& s, const SolverOptions& solver, uint64_t seed) {
  OracleOptions o;
  o.noise_px = s.noise_px;
  o.noise_m = s.noise_m;
  o.outlier_ratio = s.outlier_ratio;
  o.outlier_mode = s.outlier_mode;
  o.seed = seed;
  o.solver = solver;
  o.solver.trace = false;
  return o;
}

std::vector<FrameEvaluation> OracleRun::evaluations() const {
  std::vector<FrameEvaluation> out;
  for (const OracleFrame& f : frames) out.push_back(f.evaluation);
  return out;
}

std::vector<PoseEstimate> OracleRun::estimates() const {
  std::vector<PoseEstimate> out;
  for (const OracleFrame& f : frames)
    if (f.evaluation.success) out.push_back(f.estimate);
  return out;
}

int perturb_correspondences(std::vector<Correspondence>& c, const OracleOptions& o, uint64_t seed) {
  Rng rng(seed);
  std::vector<int> valid;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (size_t i = 0; i < c.size(); ++i) {
    if (!is_usable(c[i])) continue;
    valid.push_back(static_cast<int>(i));
    lo = lo.cwiseMin(c[i].p_world);
    hi = hi.cwiseMax(c[i].p_world);
  }
  for (int i : valid) {
    if (o.noise_px > 0) c[i].pixel += o.noise_px * Eigen::Vector2d(rng.normal(), rng.normal());
    if (o.noise_m > 0) c[i].p_world += o.noise_m * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
  }
  const int n = static_cast<int>(valid.size());
  const int outliers = static_cast<int>(std::lround(o.outlier_ratio * n));
  if (outliers == 0) return 0;
  // The outliers' positions: a uniform subset (partial Fisher-Yates); their new points from the originals.
  std::vector<Eigen::Vector3d> original(n);
  for (int k = 0; k < n; ++k) original[k] = c[valid[k]].p_world;
  std::vector<int> order(n);
  for (int k = 0; k < n; ++k) order[k] = k;
  for (int k = 0; k < outliers; ++k) {
    std::swap(order[k], order[k + rng.below(static_cast<uint64_t>(n - k))]);
    Correspondence& target = c[valid[order[k]]];
    if (o.outlier_mode == "shuffle" && n > 1) {
      int other = static_cast<int>(rng.below(static_cast<uint64_t>(n - 1)));
      if (other >= order[k]) ++other;
      target.p_world = original[other];
    } else {
      target.p_world = {rng.uniform(lo.x(), hi.x()), rng.uniform(lo.y(), hi.y()), rng.uniform(lo.z(), hi.z())};
    }
  }
  return outliers;
}

OracleRun localize_oracle(const Scene& scene, const OracleOptions& options,
                          const std::function<void(int, int)>& progress) {
  options.check();
  OracleRun run;
  run.scene = scene.name();
  run.ground_truth = scene.ground_truth();
  const std::vector<FrameId>& ids = scene.frames(Split::kTest);
  const int total = static_cast<int>(ids.size());
  const CoordinateSource source = options.source();
  for (int i = 0; i < total; ++i) {
    const FrameId& id = ids[i];
    std::optional<Frame> frame = scene.load_or_skip(id);
    if (!frame) {
      if (progress) progress(i + 1, total);
      continue;
    }
    // The frame camera at full resolution: pixels of the correspondences are in its units.
    const FrameRun fr =
        run_frame(frame_input(*frame, scene.full_camera(id)), source, {}, options.solver, options.grid, options.seed);
    const SolverResult& r = fr.solver;
    OracleFrame of;
    of.correspondences = fr.usable;
    of.outliers = fr.outliers;
    of.status = r.status;
    of.reason = r.reason;
    of.timings = r.timings;
    of.evaluation = evaluate_frame(id.name(), r.success, r.world_from_cam, frame->world_from_cam, r.inlier_count,
                                   r.timings.total_ms, options.thresholds);
    of.evaluation.correspondences = r.usable_correspondences;
    of.evaluation.image = scene.image_name(id);
    of.estimate.image = scene.image_name(id);
    of.estimate.cam_from_world = r.cam_from_world;
    run.frames.push_back(std::move(of));
    if (progress) progress(i + 1, total);
  }
  std::vector<FrameEvaluation> evals = run.evaluations();
  run.summary = summarize_poses(run.scene, evals, options.thresholds);
  run.histograms = error_histograms(evals, options.histograms);
  return run;
}

void write_oracle_report(const fs::path& dir, const OracleRun& run, const OracleOptions& options) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) fail(dir.string(), "cannot write the report folder (" + ec.message() + ")");
  write_frames_csv(dir / "frames.csv", run.evaluations());
  write_file_atomic(dir / "summary.txt", format_summary_table({run.summary}));
  Json j;
  j["scene"] = run.scene;
  j["summary"] = summary_to_json(run.summary);
  j["histograms"] = histograms_to_json(run.histograms);
  j["ground_truth"] = run.ground_truth.to_json();
  j["oracle"] = {{"noise_px", options.noise_px},
                 {"noise_m", options.noise_m},
                 {"outlier_ratio", options.outlier_ratio},
                 {"outlier_mode", options.outlier_mode},
                 {"seed", options.seed},
                 {"grid", {options.grid.cols, options.grid.rows}}};
  j["solver"] = fields_to_json(solver_fields(), options.solver);
  save_json_file(dir / "summary.json", j);
  write_pose_estimates(dir / "poses.txt", run.estimates());
}

}  // namespace scr
