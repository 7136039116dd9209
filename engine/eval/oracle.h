// The oracle check of the second stage (`scr localize --oracle`): ground-truth scene coordinates of the test
// frames, with planted Gaussian noise and gross outliers, through the grid sampling, the solver and the
// evaluation. No network involved; the CLI and the tests call this same function.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "data/scene.h"
#include "eval/frame_pipeline.h"
#include "eval/pose_metrics.h"
#include "eval/report.h"
#include "solver/correspondences.h"
#include "solver/solver.h"

namespace scr {

struct OracleOptions {
  double noise_px = 0;       // Gaussian noise (sigma, original image pixels) on each correspondence's pixel
  double noise_m = 0;        // Gaussian noise (sigma, metres, per axis) on each scene point
  double outlier_ratio = 0;  // F: this share (rounded) of the valid sampled correspondences become gross outliers
  std::string outlier_mode = "box";  // "box": a point drawn uniformly from the bounding box of the frame's valid
                                     // sampled points; "shuffle": the scene point of another correspondence
  uint64_t seed = 1;                 // base seed; a frame's seeds follow from it and the frame (frame_seeds)
  GridOptions grid;                  // N = 40 x 40
  SolverOptions solver;              // K, tau, R, P, Q, threads
  PoseThresholds thresholds;         // 5 cm, 5 degrees
  HistogramOptions histograms;

  void check() const;
  CoordinateSource source() const;  // the ground-truth source with these noise and outlier settings
};
// The other way: the oracle options of a ground-truth source, with `solver` (its trace off) and base `seed`,
// as `scr localize --oracle` builds them.
OracleOptions oracle_options(const CoordinateSource& source, const SolverOptions& solver, uint64_t seed);

struct OracleFrame {
  FrameEvaluation evaluation;
  PoseEstimate estimate;  // image name and cam_from_world (identity on failure; estimates() leaves it out)
  SolverStatus status = SolverStatus::kOk;
  std::string reason;
  int correspondences = 0;  // valid sampled correspondences
  int outliers = 0;         // of which turned into outliers
  SolverTimings timings;
};

struct OracleRun {
  std::string scene;
  GroundTruth ground_truth;  // what the frames were scored against (the scene's)
  std::vector<OracleFrame> frames;
  PoseSummary summary;
  ErrorHistograms histograms;

  std::vector<FrameEvaluation> evaluations() const;
  // The solved frames' poses (a frame without a pose has no line in poses.txt, as in `scr eval`; the
  // pseudo-ground-truth evaluation counts a missing image as a failure).
  std::vector<PoseEstimate> estimates() const;
};

// Runs every test frame of `scene` (at the scene's output resolution, SceneOptions width/height) through
// run_frame with the ground-truth source. The coordinates come from Scene::load; correspondences take pixels
// in the original image's units.
// progress(done, total) after each frame. Throws scr::Error when a frame cannot be loaded (unless the scene
// skips bad frames).
OracleRun localize_oracle(const Scene& scene, const OracleOptions& options,
                          const std::function<void(int, int)>& progress = {});

// Plants the oracle's noise and outliers into `correspondences` (invalid entries untouched); returns how many
// became outliers. Exposed for tests.
int perturb_correspondences(std::vector<Correspondence>& correspondences, const OracleOptions& options, uint64_t seed);

// Writes <dir>/frames.csv, summary.txt, summary.json (summary, histograms, the ground truth scored against) and
// poses.txt (the pose file in the pseudo-ground-truth format). Creates dir.
void write_oracle_report(const fs::path& dir, const OracleRun& run, const OracleOptions& options);

}  // namespace scr
