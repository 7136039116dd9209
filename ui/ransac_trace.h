// The RANSAC player's plain data (no OpenGL, no network): where the correspondences come from (a model's
// prediction or, like `scr localize --oracle`, the ground truth with planted noise and outliers), the seeds that
// make a frame's run equal to the CLI's for the same frame, one solver run with its trace, and what each step
// of the trace shows (per hypothesis: which correspondences it counts as inliers; per refinement step: the
// inliers it started from and how much the pose moved).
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

// Where the Studio's tools (RANSAC player, inspector, live localisation) take scene coordinates from.
struct CoordinateSource {
  bool oracle = false;               // false: the loaded model's prediction; true: the frame's ground truth
  double noise_px = 0;               // oracle: Gaussian pixel noise, original image pixels (--noise-px)
  double outlier_ratio = 0;          // oracle: share of sampled correspondences made gross outliers (--outliers)
  std::string outlier_mode = "box";  // oracle: box | shuffle (--outlier-mode)
  std::string label() const;         // "model" / "ground truth, noise 2 px, 30% outliers (box)"
};

// The oracle options of a source (seed and solver as given), as `scr localize --oracle` builds them.
OracleOptions oracle_options(const CoordinateSource& source, const SolverOptions& solver, uint64_t seed);

// The seeds of test frame `index` (its position in the test split), so a tool's run of that frame is the CLI's:
// model source: solver seed derive(seed, index) (engine/reloc evaluate_model, `scr eval`); oracle source: noise
// derive(derive(seed, 1), index) and solver derive(derive(seed, 2), index) (engine/eval localize_oracle).
uint64_t model_solver_seed(uint64_t seed, int index);
uint64_t oracle_noise_seed(uint64_t seed, int index);
uint64_t oracle_solver_seed(uint64_t seed, int index);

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
  int index = -1;  // position in its split (seeds)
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

// Runs the solver with its trace on `correspondences` and fills the marks, refinement views and errors.
void solve_and_analyse(RansacRun& run, const SolverOptions& solver, uint64_t solver_seed);

// The oracle's correspondences of a loaded frame: the grid on its ground truth, the noise and outliers planted
// with `noise_seed` (perturb_correspondences), `planted` set where the point changed.
void oracle_correspondences(RansacRun& run, const Frame& frame, const PinholeCamera& image_camera,
                            const OracleOptions& options, uint64_t noise_seed);

// "key=value" for the player's solver options (the Studio's --solver flag): hypotheses (or K),
// inlier_threshold_px (tau), refinement_steps (R), refinement_max_inliers (P), refinement_min_inliers (Q), seed.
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
