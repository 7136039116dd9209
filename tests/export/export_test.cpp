// engine/export: PLY files read back by a parser written here (and by numpy where python3-numpy is
// installed), the points of coordinate images and of a scene, TUM and COLMAP files read back by parsers of
// their own formats.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "common/test_support.h"
#include "core/error.h"
#include "data/npy.h"
#include "export/ply.h"
#include "export/point_cloud.h"
#include "export/pose_files.h"
#include "export_test_util.h"

namespace scr {
namespace {

using export_test::parse_ply;
using export_test::ParsedPly;
using export_test::rotation_of;

std::string file_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

PointCloud sample_cloud() {
  PointCloud c;
  const float pts[][3] = {{0, 0, 0}, {-1.5f, 2.25f, 3.125f}, {1e-7f, -1e6f, 0.1f}, {-0.0f, 7.5f, -3.3f}};
  const uint8_t cols[][3] = {{0, 0, 0}, {255, 128, 1}, {10, 20, 30}, {255, 255, 255}};
  for (int i = 0; i < 4; ++i) c.add(pts[i], cols[i]);
  return c;
}

TEST(export, ply_reads_back_with_an_independent_parser) {
  const PointCloud c = sample_cloud();
  const ParsedPly p = parse_ply(format_ply(c, {"scr: test", "two\nlines"}));
  EXPECT_EQ(p.comments, (std::vector<std::string>{"scr: test", "two lines"}));
  ASSERT_EQ(p.xyz.size(), c.size());
  for (size_t i = 0; i < c.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(p.xyz[i][k], c.xyz[3 * i + k]) << i;  // bit for bit: floats are stored, not printed
      EXPECT_EQ(p.rgb[i][k], c.rgb[3 * i + k]) << i;
    }
  EXPECT_EQ(parse_ply(format_ply(PointCloud{})).xyz.size(), 0u);  // an empty cloud is a valid file
}

TEST(export, ply_reads_back_with_numpy) {
  const std::string python = test::python_with("numpy");
  if (python.empty()) GTEST_SKIP() << "python3 with numpy not installed (apt-get install python3-numpy)";
  test::TempDir dir;
  const PointCloud c = sample_cloud();
  write_ply(dir.path() / "c.ply", c, cloud_comments("room", "test cloud"));
  // numpy reads the header's properties and the binary block with a structured dtype; the points come back
  // as an N x 6 float32 array (x, y, z, red, green, blue).
  const std::string script = R"(
import sys, numpy as np
data = open(sys.argv[1], 'rb').read()
end = data.index(b'end_header\n') + len(b'end_header\n')
header = data[:end].decode('ascii').splitlines()
assert header[0] == 'ply' and header[1] == 'format binary_little_endian 1.0', header
n = int([l for l in header if l.startswith('element vertex')][0].split()[2])
types = {'float': '<f4', 'uchar': 'u1'}
props = [(l.split()[2], types[l.split()[1]]) for l in header if l.startswith('property')]
v = np.frombuffer(data, dtype=np.dtype(props), count=n, offset=end)
assert end + v.nbytes == len(data)
np.save(sys.argv[2], np.stack([v[k].astype(np.float32) for k in ('x', 'y', 'z', 'red', 'green', 'blue')], 1))
)";
  std::ofstream(dir.path() / "read_ply.py") << script;
  const auto [rc, out] =
      test::run_capture(python + " " + (dir.path() / "read_ply.py").string() + " " + (dir.path() / "c.ply").string() +
                        " " + (dir.path() / "c.npy").string() + " 2>&1");
  ASSERT_EQ(rc, 0) << out;
  const cv::Mat back = read_npy(dir.path() / "c.npy");
  ASSERT_EQ(back.rows, 4);
  ASSERT_EQ(back.cols, 6);
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(back.at<float>(i, k), c.xyz[3 * i + k]);
      EXPECT_EQ(back.at<float>(i, 3 + k), c.rgb[3 * i + k]);
    }
}

TEST(export, ply_to_a_folder_that_cannot_be_written_names_the_file) {
  test::TempDir dir;
  std::ofstream(dir.path() / "file") << "x";
  const std::string e = test::error_of([&] { write_ply(dir.path() / "file" / "c.ply", sample_cloud()); });
  EXPECT_NE(e.find((dir.path() / "file").string()), std::string::npos) << e;
}

TEST(export, image_points_keep_the_valid_pixels_with_their_colour) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cv::Mat coords(4, 6, CV_32FC3), color(4, 6, CV_8UC3);
  int valid = 0;
  for (int v = 0; v < 4; ++v)
    for (int u = 0; u < 6; ++u) {
      const bool ok = (u + v) % 3 != 0;
      coords.at<cv::Vec3f>(v, u) = ok ? cv::Vec3f(u, v, 1.0f + u * v) : cv::Vec3f(nan, nan, nan);
      if (v == 3 && u == 5) coords.at<cv::Vec3f>(v, u)[2] = nan;  // one coordinate NaN is enough to be invalid
      valid += ok && !(v == 3 && u == 5);
      color.at<cv::Vec3b>(v, u) = cv::Vec3b(10 * u, 10 * v, 7);
    }
  const PointCloud all = image_points(coords, color);
  ASSERT_EQ(static_cast<int>(all.size()), valid);
  for (size_t i = 0; i < all.size(); ++i) {
    const int u = static_cast<int>(all.xyz[3 * i]), v = static_cast<int>(all.xyz[3 * i + 1]);
    EXPECT_EQ(all.xyz[3 * i + 2], 1.0f + u * v);
    EXPECT_EQ(all.rgb[3 * i], 10 * u);
    EXPECT_EQ(all.rgb[3 * i + 1], 10 * v);
  }
  // Stride 2: pixels (0,0), (2,0), (4,0), (0,2), ...; only the valid ones.
  const PointCloud every2 = image_points(coords, color, 2);
  for (size_t i = 0; i < every2.size(); ++i) {
    EXPECT_EQ(static_cast<int>(every2.xyz[3 * i]) % 2, 0);
    EXPECT_EQ(static_cast<int>(every2.xyz[3 * i + 1]) % 2, 0);
  }
  EXPECT_EQ(every2.size(), 4u);  // (2,0) (4,0) (0,2) (2,2); (0,0) and (4,2) invalid
  // A colour image twice the size: each point takes the mean of its 2 x 2 block (INTER_AREA).
  cv::Mat big(8, 12, CV_8UC3);
  for (int v = 0; v < 8; ++v)
    for (int u = 0; u < 12; ++u) big.at<cv::Vec3b>(v, u) = cv::Vec3b(u % 2 ? 100 : 200, v % 2 ? 0 : 40, 9);
  const PointCloud resized = image_points(coords, big);
  ASSERT_EQ(resized.size(), all.size());
  EXPECT_EQ(resized.rgb[0], 150);
  EXPECT_EQ(resized.rgb[1], 20);
  EXPECT_EQ(resized.rgb[2], 9);
  // No colour image: grey.
  EXPECT_EQ(image_points(coords, cv::Mat()).rgb[0], 200);
}

TEST(export, stride_for_points_stays_within_the_budget) {
  for (const auto& [size, budget] : std::vector<std::pair<cv::Size, int64_t>>{
           {{640, 480}, 20000}, {{640, 480}, 307200}, {{64, 48}, 20000}, {{641, 479}, 1000}, {{100, 1}, 7}}) {
    const int s = stride_for_points(size, budget);
    auto grid = [&](int k) { return int64_t{(size.width + k - 1) / k} * ((size.height + k - 1) / k); };
    EXPECT_LE(grid(s), budget) << size << " " << budget;
    if (s > 1) {
      EXPECT_GT(grid(s - 1), budget) << "the smallest such stride";
    }
  }
  EXPECT_EQ(stride_for_points({640, 480}, 307200), 1);
}

TEST(export, voxel_downsample_averages_each_cube) {
  PointCloud c;
  const float a[3] = {0.01f, 0.02f, 0.03f}, b[3] = {0.03f, 0.04f, 0.05f}, far[3] = {1.0f, -1.0f, 0.5f};
  const float neg[3] = {-0.01f, 0.02f, 0.03f};  // the cube on the other side of x = 0
  const uint8_t ca[3] = {10, 20, 31}, cb[3] = {20, 40, 60}, cf[3] = {1, 2, 3};
  c.add(a, ca);
  c.add(far, cf);
  c.add(b, cb);
  c.add(neg, cf);
  const PointCloud d = voxel_downsample(c, 0.1);
  ASSERT_EQ(d.size(), 3u);
  EXPECT_NEAR(d.xyz[0], 0.02f, 1e-7);  // mean of a and b, in the order of the first point of each cube
  EXPECT_NEAR(d.xyz[1], 0.03f, 1e-7);
  EXPECT_NEAR(d.xyz[2], 0.04f, 1e-7);
  EXPECT_EQ(d.rgb[0], 15);
  EXPECT_EQ(d.rgb[1], 30);
  EXPECT_EQ(d.rgb[2], 46);  // 45.5 rounded
  EXPECT_EQ(d.xyz[3], 1.0f);
  EXPECT_EQ(d.xyz[6], -0.01f);
  EXPECT_NE(test::error_of([&] { voxel_downsample(c, 0); }), "");
}

TEST(export, scene_cloud_is_seeded_ground_truth_within_its_budget) {
  const fs::path dir = test::small_synthetic_scene();
  const Scene scene = Scene::open(dir, test::no_cache());
  SceneCloudOptions o;
  o.point_budget = 3000;
  const SceneCloud a = scene_point_cloud(scene, o), b = scene_point_cloud(scene, o);
  ASSERT_TRUE(a.complete);
  EXPECT_EQ(a.frames_used, static_cast<int>(scene.frames(Split::kTrain).size()));
  EXPECT_EQ(a.points.size(), 3000u);
  EXPECT_EQ(a.points.xyz, b.points.xyz);
  EXPECT_EQ(a.points.rgb, b.points.rgb);
  o.seed = 2;
  EXPECT_NE(scene_point_cloud(scene, o).points.xyz, a.points.xyz);
  // Every point is a valid ground-truth pixel of some training frame, with that pixel's colour.
  std::map<std::tuple<float, float, float>, std::array<uint8_t, 3>> truth;
  for (const FrameId& id : scene.frames(Split::kTrain)) {
    const Frame f = scene.load(id);
    for (int v = 0; v < f.coords.rows; ++v)
      for (int u = 0; u < f.coords.cols; ++u)
        if (f.mask.at<uint8_t>(v, u)) {
          const cv::Vec3f& p = f.coords.at<cv::Vec3f>(v, u);
          const cv::Vec3b& c = f.color.at<cv::Vec3b>(v, u);
          truth[{p[0], p[1], p[2]}] = {c[0], c[1], c[2]};
        }
  }
  for (size_t i = 0; i < a.points.size(); ++i) {
    auto it = truth.find({a.points.xyz[3 * i], a.points.xyz[3 * i + 1], a.points.xyz[3 * i + 2]});
    ASSERT_NE(it, truth.end()) << "point " << i << " is no ground-truth pixel";
    EXPECT_EQ(it->second[0], a.points.rgb[3 * i]);
  }
  // A voxel edge: at most one point per cube, fewer points.
  o.seed = 1;
  o.voxel_m = 0.1;
  const SceneCloud v = scene_point_cloud(scene, o);
  EXPECT_LT(v.points.size(), a.points.size());
  std::set<std::tuple<int, int, int>> cubes;
  for (size_t i = 0; i < v.points.size(); ++i) {
    // The mean of a cube's points lies inside it.
    cubes.insert({static_cast<int>(std::floor(v.points.xyz[3 * i] / 0.1)),
                  static_cast<int>(std::floor(v.points.xyz[3 * i + 1] / 0.1)),
                  static_cast<int>(std::floor(v.points.xyz[3 * i + 2] / 0.1))});
  }
  EXPECT_EQ(cubes.size(), v.points.size());
  o.voxel_m = -1;
  EXPECT_NE(test::error_of([&] { scene_point_cloud(scene, o); }).find("voxel_m"), std::string::npos);
}

// --- pose files -------------------------------------------------------------------------------------------

std::vector<PosedImage> sample_poses() {
  std::vector<PosedImage> poses;
  for (int k = 0; k < 3; ++k) {
    PosedImage p;
    p.name = "seq-0" + std::to_string(1 + k / 2) + "/frame-00000" + std::to_string(k) + ".color.png";
    p.trajectory = "seq-0" + std::to_string(1 + k / 2);
    p.timestamp = 10 * k;
    Eigen::Matrix3d r = rotation_from_axis_angle(Eigen::Vector3d(0.3 * k, -0.5, 0.2 + k));
    if (k == 1) r(0, 1) += 3e-4;  // as off orthonormal as a 7-Scenes pose file
    p.world_from_cam = Rigid3(r, Eigen::Vector3d(1.0 + k, -0.25 * k, 2.5));
    p.camera = k == 2 ? PinholeCamera{160, 120, 131.25, 131.0, 79.5, 59.5} : PinholeCamera::seven_scenes_color();
    poses.push_back(p);
  }
  return poses;
}

TEST(export, tum_trajectory_is_camera_to_world_with_unit_quaternions) {
  const std::vector<PosedImage> poses = sample_poses();
  std::istringstream in(format_tum_trajectory(poses));
  std::string line;
  size_t k = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    double v[8];
    for (double& x : v) ls >> x;
    ASSERT_TRUE(ls) << line;
    std::string extra;
    EXPECT_FALSE(ls >> extra) << "8 columns: " << line;
    ASSERT_LT(k, poses.size());
    EXPECT_EQ(v[0], poses[k].timestamp);
    // tx ty tz: the camera centre; qx qy qz qw: the orthonormalised rotation of world_from_cam.
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(v[1 + c], poses[k].world_from_cam.translation[c], 1e-9);
    EXPECT_NEAR(v[4] * v[4] + v[5] * v[5] + v[6] * v[6] + v[7] * v[7], 1.0, 1e-8);
    const Eigen::Matrix3d r = rotation_of(v[7], v[4], v[5], v[6]);
    EXPECT_LT((r - nearest_rotation(poses[k].world_from_cam.rotation)).norm(), 1e-8);
    EXPECT_LT((r - poses[k].world_from_cam.rotation).norm(), 1e-3);
    ++k;
  }
  EXPECT_EQ(k, poses.size());

  // One file per trajectory; numpy's loadtxt reads them where it is installed.
  test::TempDir dir;
  const std::vector<fs::path> files = write_tum_trajectories(dir.path(), poses);
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[0], dir.path() / "seq-01.txt");
  EXPECT_EQ(files[1], dir.path() / "seq-02.txt");
  const std::string python = test::python_with("numpy");
  if (python.empty()) GTEST_SKIP() << "python3 with numpy not installed: numpy's loadtxt check skipped";
  const auto [rc, out] = test::run_capture(
      python + " -c 'import sys, numpy as np; a = np.loadtxt(sys.argv[1], ndmin=2); print(a.shape[0], a.shape[1], " +
      "\"%.9f\" % a[1, 1])' " + files[0].string() + " 2>&1");
  ASSERT_EQ(rc, 0) << out;
  char want[64];
  std::snprintf(want, sizeof want, "2 8 %.9f\n", poses[1].world_from_cam.translation.x());
  EXPECT_EQ(out, want);
}

TEST(export, colmap_model_is_camera_from_world_with_its_cameras) {
  const std::vector<PosedImage> poses = sample_poses();
  const ColmapTextModel m = format_colmap_model(poses);
  // cameras.txt: two distinct cameras, principal points shifted by half a pixel.
  std::map<int, std::vector<double>> cameras;
  {
    std::istringstream in(m.cameras);
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream ls(line);
      int id, w, h;
      std::string model;
      double fx, fy, cx, cy;
      ls >> id >> model >> w >> h >> fx >> fy >> cx >> cy;
      ASSERT_TRUE(ls) << line;
      EXPECT_EQ(model, "PINHOLE");
      cameras[id] = {double(w), double(h), fx, fy, cx, cy};
    }
  }
  ASSERT_EQ(cameras.size(), 2u);
  EXPECT_EQ(cameras[1], (std::vector<double>{640, 480, 525, 525, 320.5, 240.5}));
  EXPECT_EQ(cameras[2], (std::vector<double>{160, 120, 131.25, 131, 80, 60}));
  // images.txt: two lines per image, the second empty; cam_from_world maps the camera centre to 0.
  std::istringstream in(m.images);
  std::string line;
  size_t k = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    ASSERT_LT(k, poses.size());
    std::istringstream ls(line);
    int id, camera;
    double q[4], t[3];
    std::string name;
    ls >> id;
    for (double& x : q) ls >> x;
    for (double& x : t) ls >> x;
    ls >> camera >> name;
    ASSERT_TRUE(ls) << line;
    EXPECT_EQ(id, static_cast<int>(k) + 1);
    EXPECT_EQ(camera, k == 2 ? 2 : 1);
    EXPECT_EQ(name, poses[k].name);
    EXPECT_GE(q[0], 0);
    const Eigen::Matrix3d r = rotation_of(q[0], q[1], q[2], q[3]);
    const Eigen::Matrix3d r_wc = nearest_rotation(poses[k].world_from_cam.rotation);
    EXPECT_LT((r - r_wc.transpose()).norm(), 1e-8);
    EXPECT_LT((r * poses[k].world_from_cam.translation + Eigen::Vector3d(t[0], t[1], t[2])).norm(), 1e-8);
    std::string points2d;
    ASSERT_TRUE(std::getline(in, points2d));
    EXPECT_EQ(points2d, "") << "the 2D points line of image " << id;
    ++k;
  }
  EXPECT_EQ(k, poses.size());
  std::istringstream p3(m.points3d);
  while (std::getline(p3, line)) EXPECT_TRUE(line.empty() || line[0] == '#') << "no points: " << line;

  test::TempDir dir;
  const std::vector<fs::path> files = write_colmap_model(dir.path() / "model", poses);
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(file_bytes(dir.path() / "model" / "images.txt"), m.images);
  std::vector<PosedImage> spaced = poses;
  spaced[1].name = "my photos/a.png";
  EXPECT_NE(test::error_of([&] { format_colmap_model(spaced); }).find("my photos/a.png"), std::string::npos);
}

TEST(export, posed_images_take_the_frame_number_as_time_stamp) {
  const PosedImage f = posed_image_file("/data/chess/seq-03/frame-000150.color.png", 7, Rigid3(), PinholeCamera());
  EXPECT_EQ(f.trajectory, "seq-03");
  EXPECT_EQ(f.timestamp, 150);
  EXPECT_EQ(f.name, "/data/chess/seq-03/frame-000150.color.png");
  const PosedImage g = posed_image_file("photos/IMG_0001.jpg", 7, Rigid3(), PinholeCamera());
  EXPECT_EQ(g.trajectory, "images");
  EXPECT_EQ(g.timestamp, 7);
  const fs::path dir = test::small_synthetic_scene();
  const Scene scene = Scene::open(dir, test::no_cache());
  const FrameId id = scene.frames(Split::kTest).back();
  const PosedImage s = posed_scene_frame(scene, id, Rigid3());
  EXPECT_EQ(s.name, id.sequence + "/" + id.stem() + ".color.png");
  EXPECT_EQ(s.timestamp, id.number);
  EXPECT_EQ(s.camera.width, scene.full_camera(id).width);
}

TEST(export, pose_formats_parse_lists_and_name_bad_ones) {
  PoseFormats f = PoseFormats::parse("visloc");
  EXPECT_TRUE(f.visloc && !f.tum && !f.colmap);
  f = PoseFormats::parse("tum,colmap");
  EXPECT_TRUE(!f.visloc && f.tum && f.colmap);
  f = PoseFormats::parse("all");
  EXPECT_TRUE(f.visloc && f.tum && f.colmap);
  EXPECT_NE(test::error_of([] { PoseFormats::parse("tum,kitti"); }).find("'kitti'"), std::string::npos);
  EXPECT_NE(test::error_of([] { PoseFormats::parse(""); }), "");
  EXPECT_NE(test::error_of([] { PoseFormats::parse("tum,"); }), "");
}

}  // namespace
}  // namespace scr
