// The RANSAC player's plain data (no OpenGL, no network): one frame's run of the engine's pipeline
// (eval/frame_pipeline.h: a model's prediction or, like `scr localize --oracle`, the ground truth with planted
// noise and outliers; the frame's seeds follow from its name, so the run is the CLI's for the same frame) with
// the solver's trace, and what each step of the trace shows (per hypothesis: which correspondences it counts
// as inliers; per refinement step: the inliers it started from and how much the pose moved).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "data/frame.h"
#include "eval/oracle.h"
#include "geometry/pose_error.h"
#include "solver/solver.h"

namespace scr::ui {

// Where the Studio's tools (RANSAC player, inspector, live localisation) take scene coordinates from: the
// engine's source (eval/frame_pipeline.h), so a tool runs a frame as every other caller does.
using CoordinateSource = scr::CoordinateSource;

// The oracle options of a source: scr::oracle_options (eval/oracle.h).

// What a step of the player shows of one correspondence.
enum class Mark : uint8_t { kUnusable = 0, kOutlier = 1, kInlier = 2 };

struct RefinementView {
  int inliers = 0;  // inliers of the pose the step started from
  int used = 0;     // of which the step's least squares used (at most P)
  double rms_before_px = 0, rms_after_px = 0;
  PoseError change;                // how far the step moved the pose (rotation deg, camera centre m)
  std::vector<Mark> marks;         // kInlier: an inlier of the starting pose; others kOutlier / kUnusable
  std::vector<uint8_t> used_mask;  // 1 for the correspondences the step used
};

// One frame's solver run with everything the player draws. Indices are into `correspondences`.
struct RansacRun {
  FrameId id;
  int index = -1;  // position in its split (for display; the seeds follow from `id`)
  std::string source_label;
  uint64_t seed = 1;
  uint64_t request_id = 0;  // echoed from the request
  cv::Mat color;            // CV_8UC3 colour at the resolution of `image_camera` (pixels of correspondences)
  PinholeCamera image_camera;
  Rigid3 world_from_cam_gt;
  std::vector<Correspondence> correspondences;      // the grid's N (invalid ones included, valid = false)
  std::vector<uint8_t> planted;                     // oracle: 1 where an outlier was planted
  SolverOptions solver;                             // as run (trace on)
  SolverResult result;                              // with its trace
  std::vector<std::vector<Mark>> hypothesis_marks;  // [k][i] for every hypothesis k (all kUnusable if invalid)
  std::vector<RefinementView> refinement;           // per refinement step
  std::vector<Mark> final_marks;                    // the final pose's inliers
  int max_score = 0;                                // best hypothesis score
  PoseError winner_error, final_error;              // against the ground truth (+inf when not valid)
  double network_ms = 0;
  std::string error;  // why there is no run (no model, unreadable frame)
};

// Takes a run of the pipeline (run_frame with solver.trace on) into `run` and fills the marks, refinement
// views and errors from its trace (run.image_camera and run.world_from_cam_gt must be set).
void take_frame_run(RansacRun& run, FrameRun&& frame_run, const SolverOptions& solver);

// "key=value" for the player's solver options (the Studio's --solver flag): any field of solver_fields() by its
// key, flag or symbol (hypotheses or K, inlier_threshold_px or tau, R, P, Q, refine_max_iterations, ...), or seed.
// Throws scr::Error naming an unknown key or a value SolverOptions::check() rejects.
void set_solver_option(SolverOptions& solver, uint64_t& seed, const std::string& key_equals_value);

// The player's timeline: steps 0..K-1 are the hypotheses, K..K+R-1 the refinement steps run, K+R the final pose.
struct PlayerStep {
  enum class Kind { kHypothesis, kRefinement, kFinal } kind = Kind::kHypothesis;
  int index = 0;  // hypothesis k, refinement step r, or 0
};
int player_step_count(const RansacRun& run);
PlayerStep player_step(const RansacRun& run, int step);
// The marks of a step (hypothesis: its inliers; refinement: the inliers it started from; final: the result's).
const std::vector<Mark>& step_marks(const RansacRun& run, int step);

}  // namespace scr::ui
