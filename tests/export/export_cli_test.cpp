// `scr export cloud` writes the engine's clouds; `scr localize --oracle --poses-format` writes pose files that
// agree with each other and with the scene (each read back by a parser of this file).
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>

#include "common/test_support.h"
#include "eval/report.h"
#include "export/ply.h"
#include "export/point_cloud.h"
#include "export_test_util.h"

namespace scr {
namespace {

using export_test::read_colmap_images;
using export_test::read_ply_points;
using export_test::read_tum;
using export_test::scr_command;

TEST(export, cli_cloud_is_the_engines_scene_cloud_and_frame_points) {
  test::TempDir tmp;
  const fs::path dir = test::small_synthetic_scene();
  const Scene scene = Scene::open(dir, test::no_cache());
  auto [rc, out] = test::run_capture(scr_command() + " export cloud --scene " + dir.string() + " --no-cache --out " +
                                     (tmp.path() / "c.ply").string() + " --points 2000 2>&1");
  ASSERT_EQ(rc, 0) << out;
  SceneCloudOptions o;
  o.point_budget = 2000;
  const SceneCloud c = scene_point_cloud(scene, o);
  PointCloud back = read_ply_points(tmp.path() / "c.ply");
  EXPECT_EQ(back.xyz, c.points.xyz);
  EXPECT_EQ(back.rgb, c.points.rgb);
  EXPECT_NE(out.find("wrote 2000 points"), std::string::npos) << out;

  // --voxel: fewer points.
  std::tie(rc, out) = test::run_capture(scr_command() + " export cloud --scene " + dir.string() + " --no-cache --out " +
                                        (tmp.path() / "v.ply").string() + " --points 2000 --voxel 0.2 2>&1");
  ASSERT_EQ(rc, 0) << out;
  o.voxel_m = 0.2;
  EXPECT_EQ(read_ply_points(tmp.path() / "v.ply").xyz, scene_point_cloud(scene, o).points.xyz);
  EXPECT_LT(read_ply_points(tmp.path() / "v.ply").size(), 2000u);

  // A test frame's ground truth: its valid pixels, all of them.
  const FrameId id = scene.frames(Split::kTest)[1];
  std::tie(rc, out) =
      test::run_capture(scr_command() + " export cloud --scene " + dir.string() + " --no-cache --source gt --frame " +
                        id.name() + " --out " + (tmp.path() / "gt.ply").string() + " 2>&1");
  ASSERT_EQ(rc, 0) << out;
  const Frame f = scene.load(id);
  back = read_ply_points(tmp.path() / "gt.ply");
  EXPECT_EQ(static_cast<int>(back.size()), f.valid_count());
  EXPECT_EQ(back.xyz, image_points(f.coords, f.color).xyz);
  EXPECT_EQ(back.rgb, image_points(f.coords, f.color).rgb);
}

TEST(export, cli_cloud_names_what_is_wrong) {
  test::TempDir tmp;
  const fs::path dir = test::small_synthetic_scene();
  const std::string base =
      scr_command() + " export cloud --scene " + dir.string() + " --no-cache --out " + (tmp.path() / "x.ply").string();
  auto [rc, out] = test::run_capture(base + " --source predicted --frame seq-01/frame-000000 2>&1");
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("--model"), std::string::npos) << out;
  std::tie(rc, out) = test::run_capture(base + " --source gt 2>&1");
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("--frame"), std::string::npos) << out;
  std::tie(rc, out) = test::run_capture(base + " --source gt --frame seq-09/frame-000001 2>&1");
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find("no frame seq-09/frame-000001"), std::string::npos) << out;
  EXPECT_NE(out.find(dir.string()), std::string::npos) << out;
  std::tie(rc, out) = test::run_capture(base + " --source mesh 2>&1");
  EXPECT_EQ(rc, 2) << out;
  EXPECT_FALSE(fs::exists(tmp.path() / "x.ply"));
}

TEST(export, oracle_pose_files_agree_with_each_other_and_the_scene) {
  test::TempDir tmp;
  const fs::path dir = test::small_synthetic_scene();
  const Scene scene = Scene::open(dir, test::no_cache());
  const std::string base = scr_command() + " localize --oracle --scene " + dir.string() + " --no-cache --noise-px 1";
  // Without --poses-format: poses.txt only, as before.
  auto [rc, out] = test::run_capture(base + " --out " + (tmp.path() / "plain").string() + " 2>&1");
  ASSERT_EQ(rc, 0) << out;
  EXPECT_TRUE(fs::exists(tmp.path() / "plain" / "poses.txt"));
  EXPECT_FALSE(fs::exists(tmp.path() / "plain" / "tum"));
  EXPECT_FALSE(fs::exists(tmp.path() / "plain" / "colmap"));

  const fs::path d = tmp.path() / "all";
  std::tie(rc, out) = test::run_capture(base + " --out " + d.string() + " --poses-format all 2>&1");
  ASSERT_EQ(rc, 0) << out;
  const std::string seq = scene.frames(Split::kTest)[0].sequence;
  const std::vector<PoseEstimate> visloc = read_pose_estimates(d / "poses.txt");
  const std::vector<export_test::TumPose> tum = read_tum(d / "tum" / (seq + ".txt"));
  const std::vector<export_test::TumPose> gt = read_tum(d / "tum" / (seq + ".gt.txt"));
  const std::vector<export_test::ColmapImage> colmap = read_colmap_images(d / "colmap" / "images.txt");
  ASSERT_EQ(visloc.size(), scene.frames(Split::kTest).size()) << "every frame solved with 1 px noise";
  ASSERT_EQ(tum.size(), visloc.size());
  ASSERT_EQ(colmap.size(), visloc.size());
  ASSERT_EQ(gt.size(), scene.frames(Split::kTest).size());
  EXPECT_TRUE(fs::exists(d / "colmap" / "cameras.txt"));
  EXPECT_TRUE(fs::exists(d / "colmap" / "points3D.txt"));
  // poses.txt is what it was without --poses-format.
  {
    std::ifstream a(tmp.path() / "plain" / "poses.txt"), b(d / "poses.txt");
    EXPECT_EQ(std::string(std::istreambuf_iterator<char>(a), {}), std::string(std::istreambuf_iterator<char>(b), {}));
  }
  for (size_t k = 0; k < visloc.size(); ++k) {
    const FrameId id = scene.frames(Split::kTest)[k];
    const Rigid3 world_from_cam = visloc[k].cam_from_world.inverse();
    EXPECT_EQ(tum[k].timestamp, id.number);
    EXPECT_LT((tum[k].world_from_cam.translation - world_from_cam.translation).norm(), 1e-7) << k;
    EXPECT_LT((tum[k].world_from_cam.rotation - world_from_cam.rotation).norm(), 1e-7) << k;
    EXPECT_EQ(colmap[k].name, visloc[k].image);
    EXPECT_LT((colmap[k].cam_from_world.translation - visloc[k].cam_from_world.translation).norm(), 1e-7) << k;
    EXPECT_LT((colmap[k].cam_from_world.rotation - visloc[k].cam_from_world.rotation).norm(), 1e-7) << k;
    // The ground-truth trajectory is the scene's.
    const Rigid3 truth = scene.load_world_from_cam(id);
    EXPECT_EQ(gt[k].timestamp, id.number);
    EXPECT_LT((gt[k].world_from_cam.translation - truth.translation).norm(), 1e-8) << k;
    EXPECT_LT((gt[k].world_from_cam.rotation - truth.rotation).norm(), 1e-7) << k;
  }
  std::tie(rc, out) = test::run_capture(base + " --out " + d.string() + " --poses-format tum,kml 2>&1");
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("'kml'"), std::string::npos) << out;
}

}  // namespace
}  // namespace scr
