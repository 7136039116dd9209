// The oracle check (scr localize --oracle) on a small synthetic scene and on the real redkitchen frames.
#include <gtest/gtest.h>

#include "common/test_support.h"
#include "eval/oracle.h"

namespace scr {
namespace {

std::vector<Correspondence> grid_of_plane(int n) {
  std::vector<Correspondence> c(n);
  for (int i = 0; i < n; ++i) {
    c[i].pixel = {static_cast<double>(i % 40), static_cast<double>(i / 40)};
    c[i].p_world = {0.01 * (i % 40), 0.02 * (i / 40), 1.0 + 0.001 * i};
  }
  return c;
}

TEST(eval, perturbation_plants_exact_outlier_count) {
  std::vector<Correspondence> base = grid_of_plane(400);
  base[5].valid = false;
  OracleOptions o;
  o.outlier_ratio = 0.25;
  std::vector<Correspondence> c = base;
  int outliers = perturb_correspondences(c, o, 3);
  EXPECT_EQ(outliers, 100);  // round(0.25 * 399)
  int changed = 0;
  for (size_t i = 0; i < c.size(); ++i) {
    EXPECT_EQ(c[i].pixel, base[i].pixel);  // no pixel noise asked for
    if (c[i].p_world != base[i].p_world) {
      ++changed;
      // Box mode: inside the bounding box of the valid points.
      EXPECT_GE(c[i].p_world.x(), 0.0);
      EXPECT_LE(c[i].p_world.x(), 0.39);
      EXPECT_GE(c[i].p_world.z(), 1.0);
      EXPECT_LE(c[i].p_world.z(), 1.0 + 0.001 * 399);
    }
  }
  EXPECT_EQ(changed, 100);
  EXPECT_EQ(c[5].p_world, base[5].p_world);  // invalid entries untouched
  EXPECT_FALSE(c[5].valid);

  // Shuffle mode: each outlier takes another correspondence's point.
  o.outlier_mode = "shuffle";
  c = base;
  perturb_correspondences(c, o, 3);
  for (size_t i = 0; i < c.size(); ++i) {
    if (c[i].p_world == base[i].p_world) continue;
    bool from_set = false;
    for (const Correspondence& b : base) from_set = from_set || (b.valid && b.p_world == c[i].p_world);
    EXPECT_TRUE(from_set);
  }

  // Noise: pixels and points move, with about the asked-for spread.
  o.outlier_ratio = 0;
  o.noise_px = 2.0;
  o.noise_m = 0.01;
  c = base;
  perturb_correspondences(c, o, 4);
  double var_px = 0, var_m = 0;
  for (size_t i = 0; i < c.size(); ++i) {
    var_px += (c[i].pixel - base[i].pixel).squaredNorm();
    var_m += (c[i].p_world - base[i].p_world).squaredNorm();
  }
  EXPECT_NEAR(std::sqrt(var_px / (2 * 399)), 2.0, 0.2);
  EXPECT_NEAR(std::sqrt(var_m / (3 * 399)), 0.01, 0.001);
}

TEST(eval, oracle_localises_synthetic_scene) {
  fs::path dir = test::small_synthetic_scene("room", 160, 120, 4, 6);
  SceneOptions so;
  so.use_cache = false;
  Scene scene = Scene::open(dir, so);
  OracleOptions o;
  o.outlier_ratio = 0.5;
  int calls = 0;
  OracleRun run = localize_oracle(scene, o, [&](int done, int total) {
    ++calls;
    EXPECT_EQ(total, 6);
    EXPECT_EQ(done, calls);
  });
  EXPECT_EQ(calls, 6);
  ASSERT_EQ(run.frames.size(), 6u);
  EXPECT_EQ(run.summary.frames, 6);
  EXPECT_EQ(run.summary.within, 6);
  for (const OracleFrame& f : run.frames) {
    EXPECT_TRUE(f.evaluation.success) << f.reason;
    EXPECT_LT(f.evaluation.translation_m, 0.05);
    EXPECT_NEAR(f.outliers, f.correspondences / 2.0, 1.0);
    EXPECT_NE(f.estimate.image.find(".color.png"), std::string::npos);
  }
  // The same seed gives the same run; the report files are written.
  OracleRun again = localize_oracle(scene, o);
  EXPECT_TRUE(again.frames[0].estimate.cam_from_world.translation == run.frames[0].estimate.cam_from_world.translation);
  test::TempDir out;
  write_oracle_report(out.path(), run, o);
  for (const char* f : {"frames.csv", "summary.txt", "summary.json", "poses.txt"})
    EXPECT_TRUE(fs::exists(out.path() / f)) << f;
  EXPECT_EQ(read_pose_estimates(out.path() / "poses.txt").size(), 6u);
  // A frame the solver gave no pose is left out of the estimates (not written as an identity pose).
  OracleRun one_failed = run;
  one_failed.frames[2].evaluation.success = false;
  std::vector<PoseEstimate> est = one_failed.estimates();
  ASSERT_EQ(est.size(), 5u);
  for (const PoseEstimate& e : est) EXPECT_NE(e.image, run.frames[2].estimate.image);
}

OracleRun run_redkitchen(const fs::path& data, double outliers, int width = 0, int height = 0) {
  SceneOptions so;
  so.use_cache = false;
  so.width = width;
  so.height = height;
  Scene scene = Scene::open(data / "redkitchen-mini", so);
  OracleOptions o;
  o.outlier_ratio = outliers;
  return localize_oracle(scene, o);
}

TEST(eval, oracle_real_frames_exact) {
  SCR_REQUIRE_TEST_DATA(data);
  OracleRun r = run_redkitchen(data, 0.0);
  ASSERT_EQ(r.frames.size(), 10u);
  for (const OracleFrame& f : r.frames) {
    ASSERT_TRUE(f.evaluation.success) << f.evaluation.frame << ": " << f.reason;
    EXPECT_LT(f.evaluation.translation_m, 0.002) << f.evaluation.frame;
    EXPECT_LT(f.evaluation.rotation_deg, 0.1) << f.evaluation.frame;
  }
}

TEST(eval, oracle_real_frames_half_outliers) {
  SCR_REQUIRE_TEST_DATA(data);
  OracleRun r = run_redkitchen(data, 0.5);
  ASSERT_EQ(r.frames.size(), 10u);
  for (const OracleFrame& f : r.frames) {
    ASSERT_TRUE(f.evaluation.success) << f.evaluation.frame << ": " << f.reason;
    EXPECT_LT(f.evaluation.translation_m, 0.05) << f.evaluation.frame;
    EXPECT_LT(f.evaluation.rotation_deg, 5.0) << f.evaluation.frame;
    EXPECT_GT(f.outliers, 500);
  }
  EXPECT_EQ(r.summary.within, 10);
}

TEST(eval, oracle_real_frames_at_network_resolution) {
  SCR_REQUIRE_TEST_DATA(data);
  // Coordinates at 80x60 (the network's output size): pixels are mapped back to 640x480 units.
  OracleRun r = run_redkitchen(data, 0.0, 80, 60);
  ASSERT_EQ(r.frames.size(), 10u);
  for (const OracleFrame& f : r.frames) {
    ASSERT_TRUE(f.evaluation.success) << f.reason;
    EXPECT_LT(f.evaluation.translation_m, 0.05) << f.evaluation.frame;
    EXPECT_LT(f.evaluation.rotation_deg, 2.0) << f.evaluation.frame;
  }
}

}  // namespace
}  // namespace scr
