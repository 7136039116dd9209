#include "solver/benchmark.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "core/options.h"
#include "core/rng.h"
#include "geometry/pose_error.h"
#include "solver/ransac.h"

namespace scr {
namespace {

struct Sample {
  double ms = 0;
  double rot_deg = std::numeric_limits<double>::infinity();
  double trans_m = std::numeric_limits<double>::infinity();
};

using Clock = std::chrono::steady_clock;

// OpenCV's default confidence (it stops once 256 iterations are not needed for it), and the nearest to the
// paper's fixed K that OpenCV allows: with 1 - 1e-12 the adaptive count stays above 256 up to about 90 %
// inliers (it still stops after one iteration when every point is an inlier).
constexpr double kOpenCvConfidence = 0.99;
constexpr double kOpenCvFixedConfidence = 1.0 - 1e-12;

// OpenCV's RANSAC + P3P, then Levenberg-Marquardt on its inliers; world_from_cam out, false on failure.
bool opencv_solve(const std::vector<Correspondence>& correspondences, const PinholeCamera& camera, double confidence,
                  bool refine_lm, const SolverOptions& so, Rigid3* world_from_cam) {
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  object.reserve(correspondences.size());
  image.reserve(correspondences.size());
  for (const Correspondence& c : correspondences) {
    if (!is_usable(c)) continue;
    object.emplace_back(c.p_world.x(), c.p_world.y(), c.p_world.z());
    image.emplace_back(c.pixel.x(), c.pixel.y());
  }
  if (object.size() < 4) return false;
  cv::Matx33d k(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  cv::Mat rvec, tvec;
  std::vector<int> inliers;
  bool ok = false;
  try {
    ok = cv::solvePnPRansac(object, image, k, cv::noArray(), rvec, tvec, false, so.ransac.hypotheses,
                            static_cast<float>(so.ransac.inlier_threshold_px), confidence, inliers, cv::SOLVEPNP_P3P);
    if (ok && refine_lm && inliers.size() >= 4) {
      std::vector<cv::Point3d> obj_in;
      std::vector<cv::Point2d> img_in;
      obj_in.reserve(inliers.size());
      img_in.reserve(inliers.size());
      for (int i : inliers) obj_in.push_back(object[i]), img_in.push_back(image[i]);
      cv::solvePnPRefineLM(obj_in, img_in, k, cv::noArray(), rvec, tvec);
    }
  } catch (const cv::Exception&) {
    return false;
  }
  if (!ok || rvec.empty() || tvec.empty()) return false;
  cv::Mat r;
  cv::Rodrigues(rvec, r);
  Rigid3 cam_from_world;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) cam_from_world.rotation(i, j) = r.at<double>(i, j);
    cam_from_world.translation[i] = tvec.at<double>(i);
  }
  if (!cam_from_world.rotation.allFinite() || !cam_from_world.translation.allFinite()) return false;
  *world_from_cam = cam_from_world.inverse();
  return true;
}

SolverBenchRow summarise(const std::string& method, double ratio, int threads, const std::vector<Sample>& s,
                         const SolverBenchOptions& o) {
  SolverBenchRow row;
  row.method = method;
  row.outlier_ratio = ratio;
  row.threads = threads;
  row.frames = static_cast<int>(s.size());
  std::vector<double> ms, rot, trans;
  int ok = 0;
  for (const Sample& x : s) {
    ms.push_back(x.ms);
    rot.push_back(x.rot_deg);
    trans.push_back(x.trans_m);
    ok += x.rot_deg <= o.success_rotation_deg && x.trans_m <= o.success_translation_m;
  }
  row.median_ms = quantile(ms, 0.5);
  row.p90_ms = quantile(ms, 0.9);
  row.success_rate = s.empty() ? 0 : static_cast<double>(ok) / s.size();
  row.median_rot_deg = quantile(rot, 0.5);
  row.median_trans_m = quantile(trans, 0.5);
  return row;
}

}  // namespace

void SolverBenchOptions::check() const {
  check_range("frames", frames, 1, 1000000);
  check_that(!outlier_ratios.empty(), "outlier_ratios", "at least one ratio");
  for (double r : outlier_ratios) check_range("outlier_ratios", r, 0.0, 1.0);
  check_range("noise_px", noise_px, 0.0, 1e3);
  check_range("threads", threads, 0, 1024);
  solver.check();
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  // Nearest rank: the smallest value with at least q of the list at or below it (the median of an even list
  // is the mean of the two middle values).
  if (q == 0.5) {
    size_t n = values.size();
    return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
  }
  double rank = std::ceil(q * values.size());
  size_t idx = rank < 1 ? 0 : static_cast<size_t>(rank) - 1;
  return values[std::min(idx, values.size() - 1)];
}

std::vector<SolverBenchRow> run_solver_bench(const SolverBenchOptions& o,
                                             const std::function<void(int, int)>& progress) {
  o.check();
  const int extra_threads = o.threads == 1 ? 0 : resolve_threads(o.threads);
  const int total = static_cast<int>(o.outlier_ratios.size()) * o.frames;
  int done = 0;
  std::vector<SolverBenchRow> rows;
  const PinholeCamera camera = PinholeCamera::seven_scenes_color();
  cv::setNumThreads(1);
  for (size_t ri = 0; ri < o.outlier_ratios.size(); ++ri) {
    const double ratio = o.outlier_ratios[ri];
    std::vector<Sample> ours, ours_mt, cv_adaptive, cv_fixed, cv_plain;
    for (int f = 0; f < o.frames; ++f) {
      SyntheticProblemOptions po;
      po.camera = camera;
      po.noise_px = o.noise_px;
      po.outlier_ratio = ratio;
      const uint64_t seed = Rng::derive(Rng::derive(o.seed, ri), static_cast<uint64_t>(f));
      SyntheticProblem p = make_synthetic_problem(po, seed);

      auto run_ours = [&](int threads) {
        SolverOptions so = o.solver;
        so.ransac.threads = threads;
        Sample s;
        auto t0 = Clock::now();
        SolverResult r = solve_pose(p.correspondences, camera, so, seed);
        s.ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        if (r.success) {
          PoseError e = pose_error(r.world_from_cam, p.world_from_cam);
          s.rot_deg = e.rotation_deg;
          s.trans_m = e.translation_m;
        }
        return s;
      };
      auto run_cv = [&](double confidence, bool refine_lm) {
        Sample s;
        Rigid3 world_from_cam;
        auto t0 = Clock::now();
        bool ok = opencv_solve(p.correspondences, camera, confidence, refine_lm, o.solver, &world_from_cam);
        s.ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        if (ok) {
          PoseError e = pose_error(world_from_cam, p.world_from_cam);
          s.rot_deg = e.rotation_deg;
          s.trans_m = e.translation_m;
        }
        return s;
      };
      ours.push_back(run_ours(1));
      if (extra_threads) ours_mt.push_back(run_ours(extra_threads));
      if (o.with_opencv) {
        cv_adaptive.push_back(run_cv(kOpenCvConfidence, true));
        cv_fixed.push_back(run_cv(kOpenCvFixedConfidence, true));
        cv_plain.push_back(run_cv(kOpenCvConfidence, false));
      }
      if (progress) progress(++done, total);
    }
    rows.push_back(summarise("ours", ratio, 1, ours, o));
    if (extra_threads) rows.push_back(summarise("ours", ratio, extra_threads, ours_mt, o));
    if (o.with_opencv) {
      rows.push_back(summarise("opencv", ratio, 1, cv_adaptive, o));
      rows.push_back(summarise("opencv-k256", ratio, 1, cv_fixed, o));
      rows.push_back(summarise("opencv-ransac", ratio, 1, cv_plain, o));
    }
  }
  return rows;
}

}  // namespace scr
