#include "export/pose_files.h"

#include <cstdio>
#include <map>
#include <regex>
#include <sstream>
#include <tuple>

#include "core/error.h"

namespace scr {
namespace {

// The pose with its rotation taken to the nearest rotation (the translation kept): what the files hold.
Rigid3 orthonormalised(const Rigid3& t) { return Rigid3(nearest_rotation(t.rotation), t.translation); }

std::string print(const char* fmt, double a, double b, double c, double d, double e, double f, double g) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, a, b, c, d, e, f, g);
  return buf;
}

}  // namespace

PosedImage posed_scene_frame(const Scene& scene, const FrameId& id, const Rigid3& world_from_cam) {
  PosedImage p;
  p.name = scene.image_name(id);
  p.trajectory = id.sequence;
  p.timestamp = id.number;
  p.world_from_cam = world_from_cam;
  p.camera = scene.full_camera(id);
  return p;
}

PosedImage posed_image_file(const fs::path& image, int index, const Rigid3& world_from_cam,
                            const PinholeCamera& camera) {
  PosedImage p;
  p.name = image.string();
  p.world_from_cam = world_from_cam;
  p.camera = camera;
  std::smatch m;
  const std::string file = image.filename().string(), folder = image.parent_path().filename().string();
  static const std::regex frame_file(R"(frame-(\d+)\..*)"), sequence_folder(R"(seq-\d+)");
  if (std::regex_match(file, m, frame_file) && std::regex_match(folder, sequence_folder)) {
    p.trajectory = folder;
    p.timestamp = std::stod(m[1]);
  } else {
    p.trajectory = "images";
    p.timestamp = index;
  }
  return p;
}

std::string format_tum_trajectory(const std::vector<PosedImage>& poses) {
  std::string out = "# timestamp tx ty tz qx qy qz qw (world_from_cam: camera centre and orientation in the world)\n";
  for (const PosedImage& p : poses) {
    const Rigid3 wc = orthonormalised(p.world_from_cam);
    const Eigen::Vector4d q = quaternion_wxyz(wc.rotation);
    const Eigen::Vector3d& t = wc.translation;
    char stamp[64];
    std::snprintf(stamp, sizeof stamp, "%.6f", p.timestamp);
    out += stamp + print(" %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", t[0], t[1], t[2], q[1], q[2], q[3], q[0]);
  }
  return out;
}

std::vector<fs::path> write_tum_trajectories(const fs::path& dir, const std::vector<PosedImage>& poses,
                                             const std::string& suffix) {
  std::vector<std::string> order;
  std::map<std::string, std::vector<PosedImage>> by_trajectory;
  for (const PosedImage& p : poses) {
    if (p.trajectory.empty() || p.trajectory.find_first_of("/\\") != std::string::npos || p.trajectory == "." ||
        p.trajectory == "..")
      fail((dir / p.trajectory).string(), "a trajectory name must be a plain file name");
    auto [it, added] = by_trajectory.try_emplace(p.trajectory);
    if (added) order.push_back(p.trajectory);
    it->second.push_back(p);
  }
  std::vector<fs::path> written;  // (write_file_atomic creates the folder)
  for (const std::string& name : order) {
    written.push_back(dir / (name + suffix));
    write_file_atomic(written.back(), format_tum_trajectory(by_trajectory[name]));
  }
  return written;
}

ColmapTextModel format_colmap_model(const std::vector<PosedImage>& poses) {
  ColmapTextModel m;
  using Key = std::tuple<int, int, double, double, double, double>;
  std::map<Key, int> camera_ids;
  std::ostringstream cameras, images;
  cameras << "# Camera list with one line of data per camera:\n"
          << "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n"
          << "# (written by scr; principal point in COLMAP's convention: the first pixel's centre is (0.5, 0.5))\n";
  images << "# Image list with two lines of data per image:\n"
         << "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
         << "#   POINTS2D[] as (X, Y, POINT3D_ID)\n"
         << "# (written by scr: cam_from_world, world-to-camera; no 2D points)\n";
  int image_id = 0;
  for (const PosedImage& p : poses) {
    if (p.name.empty() || p.name.find_first_of(" \t\r\n") != std::string::npos)
      fail("images.txt", "image name '" + p.name +
                             "' is empty or holds white space, which COLMAP's text format "
                             "cannot hold");
    const PinholeCamera& c = p.camera;
    const Key key{c.width, c.height, c.fx, c.fy, c.cx, c.cy};
    auto [it, added] = camera_ids.try_emplace(key, static_cast<int>(camera_ids.size()) + 1);
    if (added) {
      char line[256];
      std::snprintf(line, sizeof line, "%d PINHOLE %d %d %.9g %.9g %.9g %.9g\n", it->second, c.width, c.height, c.fx,
                    c.fy, c.cx + 0.5, c.cy + 0.5);
      cameras << line;
    }
    const Rigid3 cw = orthonormalised(p.world_from_cam).inverse();
    const Eigen::Vector4d q = quaternion_wxyz(cw.rotation);
    const Eigen::Vector3d& t = cw.translation;
    images << ++image_id << print(" %.9f %.9f %.9f %.9f %.9f %.9f %.9f", q[0], q[1], q[2], q[3], t[0], t[1], t[2])
           << ' ' << it->second << ' ' << p.name << "\n\n";
  }
  m.cameras = cameras.str();
  m.images = images.str();
  m.points3d =
      "# 3D point list with one line of data per point:\n"
      "#   POINT3D_ID, X, Y, Z, R, G, B, ERROR, TRACK[] as (IMAGE_ID, POINT2D_IDX)\n"
      "# (written by scr: no points)\n";
  return m;
}

std::vector<fs::path> write_colmap_model(const fs::path& dir, const std::vector<PosedImage>& poses) {
  const ColmapTextModel m = format_colmap_model(poses);
  std::vector<fs::path> written = {dir / "cameras.txt", dir / "images.txt", dir / "points3D.txt"};
  write_file_atomic(written[0], m.cameras);
  write_file_atomic(written[1], m.images);
  write_file_atomic(written[2], m.points3d);
  return written;
}

PoseFormats PoseFormats::parse(const std::string& list) {
  if (list.empty()) throw Error("--poses-format: give visloc, tum, colmap or all (comma-separated)");
  PoseFormats f;
  f.visloc = false;
  size_t start = 0;
  while (true) {
    const size_t comma = list.find(',', start);
    const std::string item = list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (item == "visloc") {
      f.visloc = true;
    } else if (item == "tum") {
      f.tum = true;
    } else if (item == "colmap") {
      f.colmap = true;
    } else if (item == "all") {
      f.visloc = f.tum = f.colmap = true;
    } else {
      throw Error("--poses-format: '" + item + "' is not one of visloc, tum, colmap, all");
    }
    if (comma == std::string::npos) return f;
    start = comma + 1;
  }
}

}  // namespace scr
