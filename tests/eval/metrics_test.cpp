// Pose and coordinate metrics on hand-made data.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/error.h"
#include "eval/coordinate_metrics.h"
#include "eval/pose_metrics.h"

namespace scr {
namespace {

const double kInf = std::numeric_limits<double>::infinity();

FrameEvaluation frame(const std::string& name, double rot, double trans, bool success = true) {
  FrameEvaluation f;
  f.frame = name;
  f.success = success;
  f.rotation_deg = success ? rot : kInf;
  f.translation_m = success ? trans : kInf;
  f.within = success && rot <= 5 && trans <= 0.05;
  f.inliers = 100;
  f.time_ms = 2;
  return f;
}

TEST(eval, rotation_error_ignores_slight_non_orthonormality) {
  // A 7-Scenes-like ground truth: a rotation whose singular values are off 1 by ~1e-4.
  Eigen::Matrix3d r = rotation_from_axis_angle(Eigen::Vector3d(0.3, -0.2, 0.5));
  Eigen::Matrix3d skew = r * Eigen::Vector3d(0.9999, 1.0001, 0.99985).asDiagonal();
  Rigid3 gt(skew, Eigen::Vector3d(1, 2, 3));
  Rigid3 est(r, Eigen::Vector3d(1, 2, 3));
  FrameEvaluation e = evaluate_frame("f", true, est, gt, 10, 1.0);
  EXPECT_LT(e.rotation_deg, 1e-6);
  EXPECT_LT(e.translation_m, 1e-12);
  EXPECT_TRUE(e.within);
  // The naive trace formula would report a clearly non-zero angle for the same pair.
  double naive = std::acos(std::clamp(((r.transpose() * skew).trace() - 1) / 2, -1.0, 1.0)) * 180 / M_PI;
  EXPECT_GT(naive, 0.5);
  // A real 2-degree error is measured as such.
  Rigid3 off(rotation_from_axis_angle(Eigen::Vector3d(0, 0, 2 * M_PI / 180)) * r, Eigen::Vector3d(1, 2, 3.1));
  e = evaluate_frame("f", true, off, gt, 10, 1.0);
  EXPECT_NEAR(e.rotation_deg, 2.0, 1e-6);
  EXPECT_NEAR(e.translation_m, 0.1, 1e-12);
}

TEST(eval, failed_frame_counts_as_infinite_error) {
  FrameEvaluation e = evaluate_frame("f", false, Rigid3(), Rigid3(), 0, 1.0);
  EXPECT_TRUE(std::isinf(e.rotation_deg));
  EXPECT_TRUE(std::isinf(e.translation_m));
  EXPECT_FALSE(e.within);
}

TEST(eval, summary_medians_and_shares) {
  std::vector<FrameEvaluation> frames = {frame("a", 1, 0.01), frame("b", 2, 0.02), frame("c", 10, 0.03),
                                         frame("d", 3, 0.2), frame("e", 0, 0, false)};
  PoseSummary s = summarize_poses("scene", frames);
  EXPECT_EQ(s.frames, 5);
  EXPECT_EQ(s.solved, 4);
  EXPECT_EQ(s.within, 2);
  EXPECT_DOUBLE_EQ(s.within_share, 0.4);
  EXPECT_DOUBLE_EQ(s.median_rotation_deg, 3);      // 1 2 [3] 10 inf
  EXPECT_DOUBLE_EQ(s.median_translation_m, 0.03);  // 0.01 0.02 [0.03] 0.2 inf
  EXPECT_DOUBLE_EQ(s.mean_inliers, 100);
  // Thresholds are the summary's, not the frames' flags.
  PoseThresholds loose;
  loose.rotation_deg = 10;
  loose.translation_m = 0.05;
  EXPECT_EQ(summarize_poses("scene", frames, loose).within, 3);
  // Even count: mean of the middle two; infinity when the upper middle is a failure.
  EXPECT_DOUBLE_EQ(median({4, 1, 3, 2}), 2.5);
  EXPECT_TRUE(std::isinf(median({1, kInf, kInf, 2})));
  EXPECT_TRUE(std::isnan(median({})));
}

TEST(eval, complete_is_frame_weighted) {
  std::vector<FrameEvaluation> a = {frame("a1", 1, 0.01), frame("a2", 1, 0.01)};  // 100 %
  std::vector<FrameEvaluation> b = {frame("b1", 9, 0.01), frame("b2", 9, 0.01), frame("b3", 9, 0.01),
                                    frame("b4", 1, 0.01), frame("b5", 1, 0.01), frame("b6", 9, 0.01)};  // 2 of 6
  PoseSummary c = summarize_complete({a, b});
  EXPECT_EQ(c.name, "Complete");
  EXPECT_EQ(c.frames, 8);
  EXPECT_EQ(c.within, 4);
  EXPECT_DOUBLE_EQ(c.within_share, 0.5);       // not the mean of 100 % and 33 %
  EXPECT_DOUBLE_EQ(c.median_rotation_deg, 5);  // 1 1 1 1 | 9 9 9 9
}

TEST(eval, cumulative_histogram_counts_failures_as_never_within) {
  CumulativeHistogram h = cumulative_histogram({0.1, 0.2, kInf, 0.35}, 0.4, 4);
  ASSERT_EQ(h.edges.size(), 4u);
  EXPECT_DOUBLE_EQ(h.edges[0], 0.1);
  EXPECT_DOUBLE_EQ(h.edges[3], 0.4);
  EXPECT_DOUBLE_EQ(h.share[0], 0.25);  // <= edge
  EXPECT_DOUBLE_EQ(h.share[1], 0.5);
  EXPECT_DOUBLE_EQ(h.share[2], 0.5);
  EXPECT_DOUBLE_EQ(h.share[3], 0.75);
  ErrorHistograms eh = error_histograms({frame("a", 1, 0.01), frame("b", 30, 0.6)});
  EXPECT_EQ(eh.rotation_deg.edges.size(), 100u);
  EXPECT_DOUBLE_EQ(eh.rotation_deg.share.back(), 0.5);
  EXPECT_DOUBLE_EQ(eh.translation_m.share.back(), 0.5);
}

TEST(eval, coordinate_accuracy_as_table_4) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cv::Mat gt(1, 5, CV_32FC3, cv::Scalar(1, 2, 3));
  cv::Mat pred = gt.clone();
  pred.at<cv::Vec3f>(0, 0)[0] += 0.01f;  // 1 cm
  pred.at<cv::Vec3f>(0, 1)[1] += 0.07f;  // 7 cm
  pred.at<cv::Vec3f>(0, 2)[2] += 0.2f;   // 20 cm
  pred.at<cv::Vec3f>(0, 3)[0] = nan;     // no prediction
  gt.at<cv::Vec3f>(0, 4)[0] = nan;       // no ground truth
  CoordinateAccuracy a = coordinate_accuracy(pred, gt, {0.05, 0.10});
  EXPECT_EQ(a.compared, 3);
  EXPECT_EQ(a.predicted, 4);
  EXPECT_EQ(a.ground_truth, 4);
  EXPECT_EQ(a.within[0], 1);
  EXPECT_EQ(a.within[1], 2);
  EXPECT_NEAR(a.share_within(0), 1.0 / 3, 1e-12);
  EXPECT_NEAR(a.share_within(1), 2.0 / 3, 1e-12);
  EXPECT_NEAR(a.mean_error_within_m(0), 0.01, 1e-6);
  EXPECT_NEAR(a.mean_error_within_m(1), 0.04, 1e-6);
  EXPECT_NEAR(a.mean_error_m(), 0.28 / 3, 1e-6);
  // Pixel-weighted accumulation over frames.
  CoordinateAccuracy total;
  total.add(a);
  total.add(a);
  EXPECT_EQ(total.compared, 6);
  EXPECT_NEAR(total.share_within(1), 2.0 / 3, 1e-12);
  EXPECT_THROW(total.add(coordinate_accuracy(pred, gt, {0.02})), Error);
  EXPECT_THROW(coordinate_accuracy(pred, gt.colRange(0, 4).clone()), Error);
  EXPECT_THROW(coordinate_accuracy(pred, gt, {-1.0}), Error);
}

}  // namespace
}  // namespace scr
