// The pose solver of the paper (Algorithm 1, RANSAC + PnP), top layer: correspondences, the colour camera,
// options and a seed in; pose, inliers, status, timings and an optional trace (for the Studio's animation)
// out. Layers below: solver/p3p.h (minimal solver), solver/ransac.h (hypotheses, scoring), solver/refine.h.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "geometry/camera.h"
#include "geometry/rigid.h"
#include "solver/correspondences.h"
#include "solver/refine.h"

namespace scr {

struct SolverOptions {
  int hypotheses = 256;               // K: pose hypotheses per frame
  double inlier_threshold_px = 10;    // tau: inlier reprojection error, original image pixels
  int refinement_steps = 8;           // R: refinement steps at most
  int refinement_max_inliers = 100;   // P: inliers used per refinement step at most (sampled)
  int refinement_min_inliers = 50;    // Q: refinement stops when the pose has fewer inliers than this
  int max_draws_per_hypothesis = 10;  // a hypothesis is given up after this many failed draws (10 K in all)
  int threads = 1;                    // 1 = the calling thread only; 0 = all hardware threads
  bool trace = false;                 // record every hypothesis and refinement step in SolverResult::trace
  RefineOptions refine;               // Levenberg-Marquardt per refinement step

  void check() const;  // throws scr::Error naming the field (the ranges of solver_fields() and the rest)
};

// The user-facing fields of SolverOptions, the one place their names, unit, help and range are written:
// `scr`'s flags (--hypotheses, --tau, ...), scr-studio's --solver KEY=VALUE and the RANSAC player's editors,
// the Studio's state JSON and SolverOptions::check() all read this list. Defaults are the struct's.
struct SolverField {
  const char* key;     // config / KEY=VALUE / JSON name, e.g. "inlier_threshold_px"
  const char* flag;    // scr's flag without "--", e.g. "tau"
  const char* symbol;  // the paper's symbol (K, tau, R, P, Q; also accepted as KEY), "" if none
  const char* unit;    // "px", "" if none
  const char* help;
  bool integer;
  double lo, hi;  // the allowed range
  int SolverOptions::*int_field = nullptr;
  double SolverOptions::*double_field = nullptr;

  double get(const SolverOptions& o) const { return integer ? o.*int_field : o.*double_field; }
  // Sets the field; throws scr::Error naming `name` when `value` is not an integer where one is needed or is
  // outside [lo, hi].
  void set(SolverOptions& o, double value, const std::string& name) const;
  std::string format(double value) const;  // "256", "10"
};
const std::vector<SolverField>& solver_fields();
// The field with this key, flag or symbol; nullptr if none.
const SolverField* find_solver_field(const std::string& name);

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
// camera. The same seed gives the same pose bit for bit whatever options.threads is. Never throws for bad data
// (status says what went wrong); throws scr::Error for invalid options.
SolverResult solve_pose(const std::vector<Correspondence>& correspondences, const PinholeCamera& camera,
                        const SolverOptions& options, uint64_t seed);

}  // namespace scr
