// Real 7-Scenes frames from $SCR_TEST_DATA (../shared/data in CI): redkitchen-mini and stairs-sample, and the
// field's pseudo ground truth of them (pgt/: DSLAM and SfM).
#include <gtest/gtest.h>

#include <map>
#include <sstream>

#include "common/test_support.h"
#include "core/error.h"
#include "data/consistency.h"
#include "data/image_io.h"
#include "data/pose_list.h"
#include "data/registration.h"
#include "data/scene.h"

namespace scr {
namespace {

SceneOptions with(const std::string& registration) {
  SceneOptions o;
  o.registration = registration;
  o.use_cache = false;
  return o;
}

}  // namespace

TEST(data, real_redkitchen_lists_and_loads) {
  SCR_REQUIRE_TEST_DATA(root);
  Scene scene = Scene::open(root / "redkitchen-mini", with(""));
  EXPECT_EQ(scene.config().registration, Registration::kCalibrated);
  ASSERT_EQ(scene.frames(Split::kTrain).size(), 40u);
  ASSERT_EQ(scene.frames(Split::kTest).size(), 10u);
  EXPECT_EQ(scene.frames(Split::kTrain)[0].number, 150);
  EXPECT_EQ(scene.frames(Split::kTest)[0].name(), "seq-02/frame-000190");
  Frame f = scene.load(scene.frames(Split::kTrain)[0]);
  EXPECT_DOUBLE_EQ(f.camera.fx, 525);
  // The depth camera's narrower field of view leaves the colour image's border without coordinates.
  double share = static_cast<double>(f.valid_count()) / f.mask.total();
  EXPECT_GT(share, 0.5);
  EXPECT_LT(share, 0.95);
  EXPECT_EQ(f.mask.at<uint8_t>(240, 2), 0);
}

TEST(data, real_redkitchen_cross_frame_geometry_and_colour) {
  SCR_REQUIRE_TEST_DATA(root);
  Scene calibrated = Scene::open(root / "redkitchen-mini", with("calibrated"));
  Scene none = Scene::open(root / "redkitchen-mini", with("none"));
  const auto& frames = calibrated.frames(Split::kTrain);
  Frame a_cal = calibrated.load(frames[0]), a_none = none.load(frames[0]);
  double sum_cal = 0, sum_none = 0;
  for (int gap : {3, 10, 20, 39}) {
    CrossFrameStats c = cross_frame_consistency(a_cal, calibrated.load(frames[gap]));
    CrossFrameStats n = cross_frame_consistency(a_none, none.load(frames[gap]));
    std::printf(
        "frames %s -> +%d: median 3D %.2f cm (calibrated) %.2f cm (none); grey |diff| %.1f (calibrated) %.1f (none)\n",
        frames[0].name().c_str(), gap, 100 * c.median_3d_m, 100 * n.median_3d_m, c.mean_abs_grey, n.mean_abs_grey);
    ASSERT_GT(c.pixels, 50000);
    // (1) Geometry: a few cm at most, in both modes (both use consistent depth geometry).
    EXPECT_LT(c.median_3d_m, 0.03);
    EXPECT_LT(n.median_3d_m, 0.03);
    // (2) Colour: the registration is right only in calibrated mode, and the gap widens with the motion.
    if (gap >= 10) {
      EXPECT_LT(c.mean_abs_grey, n.mean_abs_grey) << gap;
      sum_cal += c.mean_abs_grey;
      sum_none += n.mean_abs_grey;
    }
  }
  EXPECT_LT(sum_cal, 0.85 * sum_none);
}

TEST(data, real_stairs_sample_reads_jpg_colour) {
  SCR_REQUIRE_TEST_DATA(root);
  Scene scene = Scene::open(root / "stairs-sample", with(""));
  EXPECT_EQ(scene.paths(scene.frames(Split::kTrain)[0]).color.extension(), ".jpg");
  EXPECT_EQ(scene.frames(Split::kTrain).size(), 6u);  // sequence2, sequence3: 3 frames each
  EXPECT_EQ(scene.frames(Split::kTest).size(), 6u);   // sequence1, sequence4
  Frame f = scene.load(scene.frames(Split::kTest)[0]);
  EXPECT_EQ(f.width(), 640);
  EXPECT_EQ(f.color.type(), CV_8UC3);
  EXPECT_GT(f.valid_count(), 1000);
}

TEST(data, real_frame_png_written_exactly) {
  // A real colour frame and its 16-bit depth (0 = invalid) written by encode_png come back bit for bit at the
  // default level and scr synth's; the figures of `scr bench data` are docs/benchmarks.md's.
  SCR_REQUIRE_TEST_DATA(root);
  const fs::path dir = root / "redkitchen-mini" / "seq-01";
  const cv::Mat color = read_color_image(dir / "frame-000150.color.png");
  const cv::Mat depth = read_depth_image(dir / "frame-000150.depth.png");
  for (int level : {-1, 1}) {
    std::vector<uint8_t> png = encode_png(color, level);
    EXPECT_EQ(cv::norm(decode_color_image(png.data(), png.size(), "color"), color, cv::NORM_INF), 0) << level;
    png = encode_png(depth, level);
    EXPECT_EQ(cv::norm(decode_depth_image(png.data(), png.size(), "depth"), depth, cv::NORM_INF), 0) << level;
  }
}

namespace {

// A pseudo-ground-truth file of the shared data (pgt/<scene>/<kind>.txt), by pose_list_key.
std::map<std::string, PoseListEntry> pgt_by_key(const fs::path& root, const std::string& scene, const char* kind) {
  std::map<std::string, PoseListEntry> out;
  for (PoseListEntry& e : read_pose_list(root / "pgt" / scene / (std::string(kind) + ".txt")))
    out[pose_list_key(e.image)] = e;
  return out;
}

}  // namespace

// The project's colour-camera ground truth is the dataset's depth-camera pose times the inverse of the Kinect's
// colour-from-depth extrinsic, as the field's DSLAM pseudo ground truth is. The two differ only in where the
// dataset's rotations (off orthonormal by ~2e-4) are made rotations. DSLAM inverts the raw product matrix: its
// world-to-camera translations are the same product of the raw files to the file's six decimals (1e-6 m), and
// its quaternions are that raw rotation made a rotation in some way of its own (within 1e-3 deg of the nearest
// rotation). The project takes each pose file's rotation to the nearest rotation and keeps the raw inverse's
// translation (seven_scenes_files.h), so its world-to-camera translations are DSLAM's to the same 1e-6 m (they
// were up to 8.9e-5 m off while the file's translation was kept instead). Every frame of both sets.
TEST(data, real_colour_ground_truth_equals_the_dslam_pseudo_ground_truth) {
  SCR_REQUIRE_TEST_DATA(root);
  const Eigen::Matrix4d color_from_depth = kinect_color_from_depth().matrix();
  for (const char* name : {"redkitchen-mini", "stairs-sample"}) {
    SCOPED_TRACE(name);
    Scene scene = Scene::open(root / name, with(""));
    const std::map<std::string, PoseListEntry> dslam = pgt_by_key(root, name, "dslam");
    double raw_m = 0, raw_deg = 0, ours_m = 0, ours_deg = 0;
    size_t n = 0;
    for (Split split : {Split::kTrain, Split::kTest})
      for (const FrameId& id : scene.frames(split)) {
        auto it = dslam.find(pose_list_key(scene.image_name(id)));
        ASSERT_NE(it, dslam.end()) << scene.image_name(id);
        const Rigid3& theirs = it->second.cam_from_world;
        // The raw route: the pose file's 16 numbers as they are.
        std::istringstream in(read_file_text(scene.paths(id).pose));
        Eigen::Matrix4d world_from_depth;
        for (int k = 0; k < 16; ++k) in >> world_from_depth(k / 4, k % 4);
        const Eigen::Matrix4d raw = (world_from_depth * color_from_depth.inverse()).inverse();
        raw_m = std::max(raw_m, (raw.topRightCorner<3, 1>() - theirs.translation).cwiseAbs().maxCoeff());
        raw_deg = std::max(raw_deg, rotation_angle_between_deg(raw.topLeftCorner<3, 3>(), theirs.rotation));
        // The project's.
        const Rigid3 ours = scene.load_world_from_cam(id).inverse();  // cam_from_world, as the file
        ours_m = std::max(ours_m, (ours.translation - theirs.translation).cwiseAbs().maxCoeff());
        ours_deg = std::max(ours_deg, rotation_angle_between_deg(ours.rotation, theirs.rotation));
        EXPECT_DOUBLE_EQ(it->second.focal_px, 525.0);
        ++n;
      }
    std::printf(
        "%s: %zu frames vs dslam.txt: raw matrices max |t| %.2g m, rotation %.2g deg; the project's colour-camera "
        "ground truth max |t| %.2g m, rotation %.2g deg\n",
        name, n, raw_m, raw_deg, ours_m, ours_deg);
    EXPECT_EQ(n, dslam.size());
    EXPECT_LT(raw_m, 1.5e-6);   // the file's translations: 6 decimals
    EXPECT_LT(raw_deg, 2e-3);   // two ways of making a rotation of a matrix ~2e-4 off orthonormal
    EXPECT_LT(ours_m, 1.5e-6);  // as the raw matrices: the file's six decimals
    EXPECT_LT(ours_deg, 2e-3);
  }
}

// A pose file's colour-camera pose gives the depth camera's as world_from_color * color_from_depth, from which
// the scene coordinates are made. On the real frames: DSLAM's poses (the dataset's, turned into colour-camera
// poses) give back the dataset's own coordinates (to the nearest-rotation step above); with SfM's poses (another
// reconstruction, another focal length) the coordinates pass the cross-frame test of issue 2 under this mapping
// and fail it under the two others one might write: world_from_color * inverse(color_from_depth), and
// world_from_color itself.
TEST(data, real_pose_files_map_colour_poses_to_the_depth_camera) {
  SCR_REQUIRE_TEST_DATA(root);
  const fs::path dir = root / "redkitchen-mini";
  Scene own = Scene::open(dir, with("calibrated"));
  SceneOptions o = with("calibrated");
  o.pose_files = {root / "pgt" / "redkitchen-mini" / "dslam.txt"};
  Scene dslam = Scene::open(dir, o);
  for (const FrameId& id : {own.frames(Split::kTrain)[0], own.frames(Split::kTest)[5]}) {
    const Frame a = own.load(id), b = dslam.load(id);
    int differ = 0;
    double worst = 0;
    for (int v = 0; v < a.height(); ++v)
      for (int u = 0; u < a.width(); ++u) {
        if (!a.mask.at<uint8_t>(v, u) || !b.mask.at<uint8_t>(v, u)) {
          differ += a.mask.at<uint8_t>(v, u) != b.mask.at<uint8_t>(v, u);
          continue;
        }
        worst = std::max(worst, cv::norm(a.coords.at<cv::Vec3f>(v, u) - b.coords.at<cv::Vec3f>(v, u)));
      }
    std::printf("%s: dataset poses vs dslam.txt: max coordinate difference %.2g m, %d pixels valid in one only\n",
                id.name().c_str(), worst, differ);
    EXPECT_LT(worst, 5e-4);  // a wrong mapping is 2.5 to 5 cm off (the extrinsic's translation, once or twice)
    EXPECT_LT(differ, 50);   // a depth point on a pixel boundary may round the other way
  }
  o.pose_files = {root / "pgt" / "redkitchen-mini" / "sfm.txt"};
  Scene sfm = Scene::open(dir, o);
  EXPECT_DOUBLE_EQ(sfm.full_camera(sfm.frames(Split::kTrain)[0]).fx, 525.505);  // its f
  const Rigid3 color_from_depth = sfm.config().color_from_depth;
  // A frame with its coordinates made under mapping m (0: ours, 1: inverse extrinsic, 2: none).
  auto frame = [&](const FrameId& id, int m) {
    Frame f = sfm.load(id);
    if (m == 0) return f;
    const Rigid3 world_from_color = sfm.load_world_from_cam(id);
    const Rigid3 world_from_depth = m == 1 ? world_from_color * color_from_depth.inverse() : world_from_color;
    const PinholeCamera camera = sfm.full_camera(id);
    CoordinateImage ci = compute_scene_coordinates(sfm.load_depth(id), world_from_depth, sfm.config(), camera, camera);
    f.coords = ci.coords;
    f.mask = ci.mask;
    return f;
  };
  const auto& frames = sfm.frames(Split::kTrain);
  const Frame a[3] = {frame(frames[0], 0), frame(frames[0], 1), frame(frames[0], 2)};
  for (int gap : {3, 10, 20, 39}) {
    CrossFrameStats c[3];
    for (int m = 0; m < 3; ++m) c[m] = cross_frame_consistency(a[m], frame(frames[gap], m));
    std::printf(
        "sfm.txt, %s -> +%d: median 3D %.2f cm, grey |diff| %.1f (world_from_color * color_from_depth); %.2f cm, %.1f "
        "(* inverse); %.2f cm, %.1f (world_from_color)\n",
        frames[0].name().c_str(), gap, 100 * c[0].median_3d_m, c[0].mean_abs_grey, 100 * c[1].median_3d_m,
        c[1].mean_abs_grey, 100 * c[2].median_3d_m, c[2].mean_abs_grey);
    ASSERT_GT(c[0].pixels, 50000);
    EXPECT_LT(c[0].median_3d_m, 0.04);
    for (int m : {1, 2}) {
      EXPECT_LT(c[0].median_3d_m, 0.7 * c[m].median_3d_m) << gap << " " << m;
      EXPECT_LT(c[0].mean_abs_grey, 0.85 * c[m].mean_abs_grey) << gap << " " << m;
    }
  }
}

}  // namespace scr
