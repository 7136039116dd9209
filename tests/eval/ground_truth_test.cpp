// Scoring against the field's pseudo ground truth (the real frames' pgt/ files): a perfect estimate written as
// `scr eval` writes poses.txt scores 0 against the DSLAM file; the SfM file changes the scored figures; a run says
// which ground truth it scored against.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>

#include "common/test_support.h"
#include "data/pose_list.h"
#include "eval/oracle.h"
#include "eval/report.h"

namespace scr {
namespace {

SceneOptions with_poses(const fs::path& file) {
  SceneOptions o = test::no_cache();
  if (!file.empty()) o.pose_files = {file};
  return o;
}

}  // namespace

// A perfect estimate against a pose file's ground truth: the scene opened with --poses dslam.txt takes its poses
// from the file; an estimate equal to them, written as `scr eval` writes poses.txt, scores 0 against the file
// read on its own. The dataset's own colour-camera poses as the estimate score 0.01 cm against it (the
// nearest-rotation step of data.real_colour_ground_truth_equals_the_dslam_pseudo_ground_truth), and millimetres
// to centimetres against sfm.txt: the SfM file changes the scored figures.
TEST(eval, a_perfect_estimate_in_poses_txt_scores_zero_against_dslam_and_not_against_sfm) {
  SCR_REQUIRE_TEST_DATA(root);
  for (const char* name : {"redkitchen-mini", "stairs-sample"}) {
    SCOPED_TRACE(name);
    const fs::path dslam_file = root / "pgt" / name / "dslam.txt", sfm_file = root / "pgt" / name / "sfm.txt";
    const Scene own = Scene::open(root / name, with_poses(""));
    const Scene dslam = Scene::open(root / name, with_poses(dslam_file));
    std::map<std::string, Rigid3> dslam_gt, sfm_gt;  // the files read on their own: world_from_cam by key
    for (const PoseListEntry& e : read_pose_list(dslam_file))
      dslam_gt[pose_list_key(e.image)] = e.cam_from_world.inverse();
    for (const PoseListEntry& e : read_pose_list(sfm_file)) sfm_gt[pose_list_key(e.image)] = e.cam_from_world.inverse();
    const std::vector<FrameId>& test = own.frames(Split::kTest);
    // Two estimates through poses.txt's format: the pose file's ground truth and the dataset's own.
    std::vector<PoseEstimate> perfect, dataset;
    for (const FrameId& id : test) {
      perfect.push_back({dslam.image_name(id), dslam.load_world_from_cam(id).inverse()});
      dataset.push_back({own.image_name(id), own.load_world_from_cam(id).inverse()});
    }
    const std::vector<PoseEstimate> read_perfect = parse_pose_estimates(format_pose_estimates(perfect), "poses.txt");
    const std::vector<PoseEstimate> read_dataset = parse_pose_estimates(format_pose_estimates(dataset), "poses.txt");
    ASSERT_EQ(read_perfect.size(), test.size());
    std::vector<FrameEvaluation> perfect_vs_dslam, dataset_vs_dslam, dataset_vs_sfm;
    for (size_t i = 0; i < test.size(); ++i) {
      // poses.txt's names are the pose file's (stairs-sample's colour images are .jpg, the file says .png).
      const std::string key = pose_list_key(read_perfect[i].image);
      ASSERT_TRUE(dslam_gt.count(key) && sfm_gt.count(key)) << read_perfect[i].image;
      auto score = [&](const PoseEstimate& e, const Rigid3& gt) {
        return evaluate_frame(test[i].name(), true, e.cam_from_world.inverse(), gt, 0, 0);
      };
      perfect_vs_dslam.push_back(score(read_perfect[i], dslam_gt[key]));
      dataset_vs_dslam.push_back(score(read_dataset[i], dslam_gt[key]));
      dataset_vs_sfm.push_back(score(read_dataset[i], sfm_gt[key]));
    }
    auto worst = [](const std::vector<FrameEvaluation>& v, double FrameEvaluation::*m) {
      double w = 0;
      for (const FrameEvaluation& e : v) w = std::max(w, e.*m);
      return w;
    };
    const PoseSummary s = summarize_poses(name, dataset_vs_sfm);
    std::printf(
        "%s, %zu test frames: perfect estimate vs dslam.txt max %.2g m / %.2g deg; the dataset's poses vs dslam.txt "
        "max "
        "%.2g m / %.2g deg, vs sfm.txt median %.2f cm / %.3f deg (%d of %d within 5 cm, 5 deg)\n",
        name, test.size(), worst(perfect_vs_dslam, &FrameEvaluation::translation_m),
        worst(perfect_vs_dslam, &FrameEvaluation::rotation_deg),
        worst(dataset_vs_dslam, &FrameEvaluation::translation_m),
        worst(dataset_vs_dslam, &FrameEvaluation::rotation_deg), 100 * s.median_translation_m, s.median_rotation_deg,
        s.within, s.frames);
    EXPECT_LT(worst(perfect_vs_dslam, &FrameEvaluation::translation_m), 1e-7);  // poses.txt's 9 decimals
    EXPECT_LT(worst(perfect_vs_dslam, &FrameEvaluation::rotation_deg), 1e-5);
    EXPECT_LT(worst(dataset_vs_dslam, &FrameEvaluation::translation_m), 3e-5);  // was 8.4e-5 keeping the file's t
    EXPECT_LT(worst(dataset_vs_dslam, &FrameEvaluation::rotation_deg), 2e-3);
    EXPECT_GT(s.median_translation_m, 1e-3);  // another reconstruction: millimetres to centimetres off
  }
  // redkitchen-mini's colour images are named as the pose files name them.
  const Scene own = Scene::open(root / "redkitchen-mini", with_poses(""));
  const std::vector<PoseListEntry> dslam = read_pose_list(root / "pgt" / "redkitchen-mini" / "dslam.txt");
  EXPECT_EQ(own.image_name(own.frames(Split::kTest)[0]), "seq-02/frame-000190.color.png");
  EXPECT_EQ(dslam.at(40).image, "seq-02/frame-000190.color.png");
}

TEST(eval, the_oracle_run_says_which_ground_truth_it_scored_against) {
  SCR_REQUIRE_TEST_DATA(root);
  const fs::path dir = root / "redkitchen-mini", sfm_file = root / "pgt" / "redkitchen-mini" / "sfm.txt";
  OracleOptions o;
  o.noise_px = 2;
  o.outlier_ratio = 0.3;
  const OracleRun own = localize_oracle(Scene::open(dir, with_poses("")), o);
  const OracleRun dslam =
      localize_oracle(Scene::open(dir, with_poses(root / "pgt" / "redkitchen-mini" / "dslam.txt")), o);
  const OracleRun sfm = localize_oracle(Scene::open(dir, with_poses(sfm_file)), o);
  EXPECT_TRUE(own.ground_truth.pose_files.empty());
  ASSERT_EQ(sfm.ground_truth.pose_files.size(), 1u);
  EXPECT_EQ(sfm.ground_truth.pose_files[0], sfm_file);
  // DSLAM is the dataset's ground truth (to 1e-6): the same figures; SfM's poses change them.
  ASSERT_EQ(own.frames.size(), sfm.frames.size());
  double same = 0, changed = 0;
  for (size_t i = 0; i < own.frames.size(); ++i) {
    same = std::max(same, std::abs(own.frames[i].evaluation.translation_m - dslam.frames[i].evaluation.translation_m));
    changed =
        std::max(changed, std::abs(own.frames[i].evaluation.translation_m - sfm.frames[i].evaluation.translation_m));
  }
  std::printf("oracle (2 px, 30 %% outliers): median %.3f cm (dataset), %.3f cm (dslam.txt), %.3f cm (sfm.txt)\n",
              100 * own.summary.median_translation_m, 100 * dslam.summary.median_translation_m,
              100 * sfm.summary.median_translation_m);
  EXPECT_LT(same, 1e-4);
  EXPECT_GT(changed, 1e-4);
  test::TempDir tmp;
  write_oracle_report(tmp.path(), sfm, o);
  const Json j = load_json_file(tmp.path() / "summary.json");
  EXPECT_EQ(j.at("ground_truth").at("source"), "pose_files");
  EXPECT_EQ(j.at("ground_truth").at("files").at(0), sfm_file.string());
  write_oracle_report(tmp.path(), own, o);
  EXPECT_EQ(load_json_file(tmp.path() / "summary.json").at("ground_truth").at("source"), "dataset");
}

}  // namespace scr
