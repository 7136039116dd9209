// The RANSAC layer of Algorithm 1: the prepared problem (valid correspondences in structure-of-arrays form for
// fast scoring), one hypothesis draw (4 distinct correspondences, P3P on three, the fourth picks among the
// solutions, all four must reproject within tau), scoring, and the loop over K hypotheses in parallel.
// Hypothesis k draws from its own stream Rng(Rng::derive(seed, k)), so the result is the same for any thread
// count; nothing is allocated inside the loop.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "core/option_fields.h"
#include "core/rng.h"
#include "geometry/camera.h"
#include "geometry/rigid.h"
#include "solver/correspondences.h"

namespace scr {

// A pose prepared for the inlier test: rows of K [R | t] in float (fx, fy folded into the first two rows).
struct ScoringPose {
  float m[12];
};

// The usable correspondences of one problem, in the order of the input (source_index maps back).
class PnpProblem {
 public:
  PnpProblem() = default;
  // Keeps every correspondence that is_usable(); `camera` is the original image's colour camera.
  PnpProblem(const std::vector<Correspondence>& correspondences, const PinholeCamera& camera);

  int size() const { return static_cast<int>(source_index_.size()); }
  const PinholeCamera& camera() const { return camera_; }
  int source_index(int i) const { return source_index_[i]; }
  const std::vector<int>& source_indices() const { return source_index_; }
  const Eigen::Vector2d* pixels() const { return pixel_.data(); }
  const Eigen::Vector3d* points() const { return p_world_.data(); }
  const Eigen::Vector3d& bearing(int i) const { return bearing_[i]; }

  ScoringPose scoring_pose(const Rigid3& cam_from_world) const;
  // Correspondence i is an inlier of `pose`: in front of the camera (z > 0) and reprojection error < tau px.
  // Evaluated without division: |K [R|t] X - z u|^2 < tau^2 z^2, in float.
  bool is_inlier(const ScoringPose& pose, int i, float tau_px) const;
  // The score of Algorithm 1: how many correspondences are inliers of `cam_from_world` (tight loop, no branch).
  int count_inliers(const Rigid3& cam_from_world, double tau_px) const;
  // Writes the (problem-local, ascending) inlier indices to `out` (room for size() entries); returns the count.
  // Gives exactly the inliers count_inliers counts.
  int collect_inliers(const Rigid3& cam_from_world, double tau_px, int* out) const;

 private:
  PinholeCamera camera_;
  std::vector<int> source_index_;
  std::vector<Eigen::Vector2d> pixel_;
  std::vector<Eigen::Vector3d> p_world_;
  std::vector<Eigen::Vector3d> bearing_;
  // SoA float copies for scoring: scene point and pixel minus principal point.
  std::vector<float> x_, y_, z_, u_, v_;
};

// One hypothesis of the loop. `sample` holds problem-local indices of the last draw (the fourth picked among
// P3P's solutions; for an invalid hypothesis the last rejected draw; -1 when nothing was drawn).
struct Hypothesis {
  std::array<int, 4> sample{{-1, -1, -1, -1}};
  Rigid3 cam_from_world;
  int draws = 0;       // draws of 4 correspondences spent on it (at most max_draws)
  bool valid = false;  // a draw passed the all-4-within-tau test
  int score = 0;       // inlier count (0 when not valid)
};

// Draws until a hypothesis passes or `max_draws` draws are spent: 4 distinct indices, P3P on the first three,
// the solution with the smallest reprojection error of the fourth, kept if all four are inliers (z > 0, error
// < tau). Needs problem.size() >= 4. Does not score.
Hypothesis draw_hypothesis(const PnpProblem& problem, Rng& rng, double tau_px, int max_draws);

struct RansacOptions {
  int hypotheses = 256;               // K: pose hypotheses per frame
  double inlier_threshold_px = 10;    // tau: inlier reprojection error, original image pixels
  int max_draws_per_hypothesis = 10;  // a hypothesis is given up after this many failed draws (10 K in all)
  int threads = 1;                    // 1 = the calling thread only; 0 = all hardware threads

  void check() const;  // each field's range (ransac_option_fields())
};
// RansacOptions' fields (core/option_fields.h): their keys, `scr`'s flags, the paper's symbols and ranges.
// SolverOptions holds a RansacOptions and lists these among its own (solver_fields()).
const std::vector<OptionField<RansacOptions>>& ransac_option_fields();

struct RansacOutput {
  std::vector<Hypothesis> hypotheses;  // all K, in order
  int winner = -1;                     // argmax score, ties to the lowest index; -1 if none is valid
  int valid = 0;                       // valid hypotheses
  int draws = 0;                       // draws in all
  double sampling_ms = 0;              // wall time drawing hypotheses (P3P included)
  double scoring_ms = 0;               // wall time scoring them
};

// K hypotheses, hypothesis k from Rng(Rng::derive(seed, k)); each valid one is scored; the winner is the
// argmax. Bit-identical for any thread count. `out->hypotheses` is reused between calls (no reallocation when
// K is unchanged).
void run_ransac(const PnpProblem& problem, const RansacOptions& options, uint64_t seed, RansacOutput* out);

// Runs fn(begin, end) over [0, n) split into `threads` contiguous chunks (threads <= 1: inline).
void parallel_chunks(int threads, int n, const std::function<void(int, int)>& fn);

// options.threads resolved: 0 -> std::thread::hardware_concurrency() (at least 1).
int resolve_threads(int threads);

}  // namespace scr
