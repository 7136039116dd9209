// The pose solver of the paper (Algorithm 1, RANSAC + PnP), top layer: correspondences, the colour camera,
// options and a seed in; pose, inliers, status, timings and an optional trace (for the Studio's animation)
// out. Layers below: solver/p3p.h (minimal solver), solver/ransac.h (hypotheses, scoring), solver/refine.h.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/option_fields.h"
#include "geometry/camera.h"
#include "geometry/rigid.h"
#include "solver/correspondences.h"
#include "solver/ransac.h"
#include "solver/refine.h"

namespace scr {

struct SolverOptions {
  RansacOptions ransac;              // K, tau, the draw cap and the threads (solver/ransac.h)
  int refinement_steps = 8;          // R: refinement steps at most
  int refinement_max_inliers = 100;  // P: inliers used per refinement step at most (sampled)
  int refinement_min_inliers = 50;   // Q: refinement stops when the pose has fewer inliers than this
  bool trace = false;                // record every hypothesis and refinement step in SolverResult::trace
  RefineOptions refine;              // Levenberg-Marquardt per refinement step (solver/refine.h)

  void check() const;  // throws scr::Error naming the field (the ranges of solver_fields())
};

// The user-facing fields of SolverOptions, RansacOptions' and RefineOptions' included: the one table of their
// keys, flags, the paper's symbols (K, tau, R, P, Q: also accepted as keys), ranges and help. `scr`'s flags
// (--hypotheses, --tau, ...), scr-studio's --solver KEY=VALUE and the RANSAC player's editors, the Studio's
// state JSON and SolverOptions::check() all read it. Defaults are the structs'. `trace` is not a user option.
const std::vector<OptionField<SolverOptions>>& solver_fields();

enum class SolverStatus {
  kOk,                     // a pose was found
  kInvalidCamera,          // focal lengths not positive / not finite
  kTooFewCorrespondences,  // fewer than 4 usable (valid and finite) correspondences
  kNoValidHypothesis,      // no draw gave 4 correspondences within tau (degenerate data or too many outliers)
};
const char* to_string(SolverStatus status);

struct SolverTimings {
  double sampling_ms = 0;    // drawing hypotheses (P3P included)
  double scoring_ms = 0;     // scoring them
  double refinement_ms = 0;  // the R refinement steps and the final inlier count
  double total_ms = 0;       // the whole call, preparation included
};

// One hypothesis as the Studio animates it. Indices are into the caller's correspondence list.
struct HypothesisTrace {
  std::array<int, 4> sample{{-1, -1, -1, -1}};  // the last draw's 4 correspondences (the fourth picked the pose)
  Rigid3 cam_from_world;                        // identity when not valid
  int score = 0;                                // inliers (0 when not valid)
  int draws = 0;                                // draws spent
  bool valid = false;
};

// One refinement step: the inliers of the pose it started from, the (at most P) of them it used, its result.
struct RefinementStepTrace {
  std::vector<int> inliers;  // every inlier of the starting pose, ascending
  std::vector<int> used;     // the sampled subset the least squares ran on
  Rigid3 cam_from_world;     // pose after the step
  double rms_before_px = 0;  // RMS reprojection error of `used`, before and after
  double rms_after_px = 0;
  int iterations = 0;  // Levenberg-Marquardt iterations run
};

struct SolverTrace {
  std::vector<HypothesisTrace> hypotheses;      // all K, in order
  int winner = -1;                              // index of the best hypothesis (-1: none valid)
  std::vector<RefinementStepTrace> refinement;  // the steps run (stops early below Q inliers)
};

struct SolverResult {
  bool success = false;
  SolverStatus status = SolverStatus::kNoValidHypothesis;
  std::string reason;        // why not, in words (empty on success)
  Rigid3 cam_from_world;     // the estimate (identity on failure)
  Rigid3 world_from_cam;     // its inverse
  int inlier_count = 0;      // inliers of the final pose (z > 0, error < tau)
  std::vector<int> inliers;  // their indices in the input, ascending
  int usable_correspondences = 0;
  int valid_hypotheses = 0;
  int draws = 0;             // draws of 4 correspondences in all (<= K * max_draws_per_hypothesis)
  int winner_score = 0;      // inliers of the best hypothesis
  int refinement_steps = 0;  // steps run (<= R)
  SolverTimings timings;
  SolverTrace trace;  // only with options.trace
};

// Algorithm 1. `correspondences` carry pixels in the original image's units; `camera` is that image's colour
// camera. The same seed gives the same pose bit for bit whatever options.ransac.threads is. Never throws for bad data
// (status says what went wrong); throws scr::Error for invalid options.
SolverResult solve_pose(const std::vector<Correspondence>& correspondences, const PinholeCamera& camera,
                        const SolverOptions& options, uint64_t seed);

}  // namespace scr
