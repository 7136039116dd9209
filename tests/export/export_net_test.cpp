// With a model: `scr export cloud --source predicted` writes the model's prediction of the frame, and the pose
// files of `scr eval` and `scr localize --model --out` (read back by the parsers of export_test_util.h).
#include <gtest/gtest.h>

#include <fstream>

#include "common/test_support.h"
#include "eval/report.h"
#include "export/point_cloud.h"
#include "export_test_util.h"
#include "net/model.h"

namespace scr {
namespace {

using export_test::read_colmap_images;
using export_test::read_ply_points;
using export_test::read_tum;
using export_test::scr_command;

// A small untrained network (seeded): its predictions are arbitrary but fixed, which is all these files need.
fs::path small_model(const test::TempDir& tmp) {
  ModelConfig c;
  c.width = 0.25;
  c.levels = 3;
  c.input_width = 64;
  c.input_height = 48;
  c.centre = Eigen::Vector3d(0.5, -0.2, 1.5);
  Model::create(c, "cpu", 5).save(tmp.path() / "model");
  return tmp.path() / "model";
}

std::string text_of(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(export, cli_predicted_points_are_the_models_prediction) {
  test::TempDir tmp;
  const fs::path dir = test::small_synthetic_scene(), model = small_model(tmp);
  const Scene scene = Scene::open(dir, test::no_cache());
  const FrameId id = scene.frames(Split::kTrain)[2];
  auto [rc, out] = test::run_capture(
      scr_command() + " export cloud --scene " + dir.string() + " --no-cache --source predicted --frame " + id.name() +
      " --model " + model.string() + " --device cpu --out " + (tmp.path() / "p.ply").string() + " 2>&1");
  ASSERT_EQ(rc, 0) << out;
  const Frame f = scene.load(id);
  const PointCloud want = image_points(Model::load(model, "cpu").predict(f.color), f.color);
  const PointCloud back = read_ply_points(tmp.path() / "p.ply");
  ASSERT_EQ(back.size(), 64u * 48u) << "every pixel of the network's output";
  ASSERT_EQ(want.size(), back.size());
  EXPECT_EQ(back.rgb, want.rgb);
  double worst = 0;
  for (size_t i = 0; i < back.xyz.size(); ++i) worst = std::max(worst, double(std::abs(back.xyz[i] - want.xyz[i])));
  EXPECT_LT(worst, 1e-5) << "metres";
}

TEST(export, eval_and_localize_write_the_pose_files_asked_for) {
  test::TempDir tmp;
  const fs::path dir = test::small_synthetic_scene(), model = small_model(tmp);
  const Scene scene = Scene::open(dir, test::no_cache());
  const std::string eval = scr_command() + " eval --scene " + dir.string() + " --model " + model.string() +
                           " --device cpu --no-cache --out ";
  auto [rc, out] = test::run_capture(eval + (tmp.path() / "plain").string() + " 2>&1");
  ASSERT_EQ(rc, 0) << out;
  EXPECT_FALSE(fs::exists(tmp.path() / "plain" / "tum"));
  const fs::path d = tmp.path() / "all";
  std::tie(rc, out) = test::run_capture(eval + d.string() + " --poses-format all 2>&1");
  ASSERT_EQ(rc, 0) << out;
  EXPECT_EQ(text_of(d / "poses.txt"), text_of(tmp.path() / "plain" / "poses.txt"));
  const std::vector<PoseEstimate> visloc = read_pose_estimates(d / "poses.txt");
  const std::vector<export_test::ColmapImage> colmap = read_colmap_images(d / "colmap" / "images.txt");
  ASSERT_EQ(colmap.size(), visloc.size());
  for (size_t k = 0; k < visloc.size(); ++k) {
    EXPECT_EQ(colmap[k].name, visloc[k].image);
    EXPECT_LT((colmap[k].cam_from_world.translation - visloc[k].cam_from_world.translation).norm(), 1e-7);
  }
  // The ground-truth trajectory holds every test frame, the estimate's file the solved ones.
  const std::string seq = scene.frames(Split::kTest)[0].sequence;
  const std::vector<export_test::TumPose> gt = read_tum(d / "tum" / (seq + ".gt.txt"));
  ASSERT_EQ(gt.size(), scene.frames(Split::kTest).size());
  for (size_t k = 0; k < gt.size(); ++k) {
    const Rigid3 truth = scene.load_world_from_cam(scene.frames(Split::kTest)[k]);
    EXPECT_LT((gt[k].world_from_cam.translation - truth.translation).norm(), 1e-8);
  }
  if (!visloc.empty()) {
    EXPECT_EQ(read_tum(d / "tum" / (seq + ".txt")).size(), visloc.size());
  }

  // scr localize --model IMAGE... --out: the lines it prints, as files.
  std::string images;
  for (const FrameId& id : scene.frames(Split::kTest)) images += " " + scene.paths(id).color.string();
  const fs::path l = tmp.path() / "localize";
  std::tie(rc, out) = test::run_capture(scr_command() + " localize --model " + model.string() + " --device cpu" +
                                        images + " --out " + l.string() + " --poses-format visloc,colmap");
  const std::vector<PoseEstimate> printed = parse_pose_estimates(out, "stdout");
  const std::vector<PoseEstimate> written = read_pose_estimates(l / "poses.txt");
  ASSERT_EQ(written.size(), printed.size());
  EXPECT_EQ(read_colmap_images(l / "colmap" / "images.txt").size(), printed.size());
  for (size_t k = 0; k < printed.size(); ++k) {
    EXPECT_EQ(written[k].image, printed[k].image);
    EXPECT_LT((written[k].cam_from_world.translation - printed[k].cam_from_world.translation).norm(), 1e-8);
  }
  EXPECT_FALSE(fs::exists(l / "tum"));
}

}  // namespace
}  // namespace scr
