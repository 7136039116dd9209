// `scr bench solver`: our solver against OpenCV's cv::solvePnPRansac (P3P, 256 iterations, 10 px, then
// cv::solvePnPRefineLM on its inliers) on the same synthetic problems (solver/synthetic.h), per outlier ratio.
// Plain data out; the command prints the table and writes the JSON rows.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "solver/solver.h"
#include "solver/synthetic.h"

namespace scr {

struct SolverBenchOptions {
  int frames = 100;  // problems per outlier ratio
  std::vector<double> outlier_ratios = {0, 0.3, 0.5, 0.7, 0.9};
  double noise_px = 1.0;                // pixel noise of the inliers
  int threads = 1;                      // > 1: extra rows of ours with this many threads
  uint64_t seed = 1;                    // problem k of ratio r: derive(derive(seed, r), k)
  bool with_opencv = true;              // also run the three OpenCV configurations
  double success_translation_m = 0.05;  // success: within 5 cm and 5 degrees
  double success_rotation_deg = 5.0;
  SolverOptions solver;  // ours (threads is overridden per row)

  void check() const;
};

struct SolverBenchRow {
  // "ours"; "opencv": solvePnPRansac (confidence 0.99) + solvePnPRefineLM on its inliers; "opencv-k256": the
  // same with confidence 1 - 1e-12 (near the paper's fixed K); "opencv-ransac": solvePnPRansac alone (0.99).
  std::string method;
  double outlier_ratio = 0;
  int threads = 1;
  int frames = 0;
  double median_ms = 0, p90_ms = 0;  // wall time per frame, whole call (input conversion included)
  double success_rate = 0;           // share within the success thresholds
  double median_rot_deg = 0;         // over all frames, failures counted as +inf
  double median_trans_m = 0;
};

// progress(done, total) after each problem.
std::vector<SolverBenchRow> run_solver_bench(const SolverBenchOptions& options,
                                             const std::function<void(int, int)>& progress = {});

// The value at quantile q in [0, 1] (nearest rank on the sorted values); NaN for an empty list.
double quantile(std::vector<double> values, double q);

}  // namespace scr
