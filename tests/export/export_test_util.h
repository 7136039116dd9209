// Readers of the export tests (and the Studio's): PLY, TUM and COLMAP files parsed by code of their own,
// independent of the writers in engine/export, and the path of the `scr` binary.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/test_support.h"
#include "export/point_cloud.h"
#include "geometry/rigid.h"

namespace scr::export_test {

inline std::string scr_command() { return (test::build_dir() / "bin" / "scr").string(); }

// A PLY reader of its own (not the writer's code): the header's lines checked one by one, then the
// vertices decoded byte by byte as little-endian floats and bytes.
struct ParsedPly {
  std::vector<std::string> comments;
  std::vector<std::array<float, 3>> xyz;
  std::vector<std::array<int, 3>> rgb;
};

inline ParsedPly parse_ply(const std::string& bytes) {
  ParsedPly out;
  size_t pos = 0;
  auto line = [&] {
    const size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) {
      ADD_FAILURE() << "PLY header line without a newline";
      pos = bytes.size();
      return std::string();
    }
    std::string l = bytes.substr(pos, end - pos);
    pos = end + 1;
    return l;
  };
  EXPECT_EQ(line(), "ply");
  EXPECT_EQ(line(), "format binary_little_endian 1.0");
  std::string l = line();
  while (l.rfind("comment ", 0) == 0) {
    out.comments.push_back(l.substr(8));
    l = line();
  }
  size_t n = 0;
  EXPECT_EQ(std::sscanf(l.c_str(), "element vertex %zu", &n), 1) << l;
  for (const char* want : {"property float x", "property float y", "property float z", "property uchar red",
                           "property uchar green", "property uchar blue", "end_header"})
    EXPECT_EQ(line(), want);
  EXPECT_EQ(bytes.size() - pos, 15 * n) << "15 bytes per vertex";
  if (bytes.size() - pos != 15 * n) return out;
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data() + pos);
  for (size_t i = 0; i < n; ++i, p += 15) {
    std::array<float, 3> x;
    for (int c = 0; c < 3; ++c) {
      const uint32_t bits = p[4 * c] | (p[4 * c + 1] << 8) | (p[4 * c + 2] << 16) | (uint32_t{p[4 * c + 3]} << 24);
      std::memcpy(&x[c], &bits, 4);
    }
    out.xyz.push_back(x);
    out.rgb.push_back({p[12], p[13], p[14]});
  }
  return out;
}

inline PointCloud read_ply_points(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in.good()) << path;
  const ParsedPly p = parse_ply(std::string(std::istreambuf_iterator<char>(in), {}));
  PointCloud c;
  for (size_t i = 0; i < p.xyz.size(); ++i) {
    const uint8_t rgb[3] = {static_cast<uint8_t>(p.rgb[i][0]), static_cast<uint8_t>(p.rgb[i][1]),
                            static_cast<uint8_t>(p.rgb[i][2])};
    c.add(p.xyz[i].data(), rgb);
  }
  return c;
}

// A rotation from a unit quaternion (w, x, y, z), written out here (not the engine's conversion).
inline Eigen::Matrix3d rotation_of(double w, double x, double y, double z) {
  Eigen::Matrix3d r;
  r << 1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),  //
      2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),   //
      2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y);
  return r;
}

struct TumPose {
  double timestamp = 0;
  Rigid3 world_from_cam;
};

// "timestamp tx ty tz qx qy qz qw" lines ('#' comments skipped).
inline std::vector<TumPose> read_tum(const fs::path& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::vector<TumPose> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    double v[8];
    for (double& x : v) ls >> x;
    EXPECT_TRUE(ls) << path << ": " << line;
    out.push_back({v[0], Rigid3(rotation_of(v[7], v[4], v[5], v[6]), Eigen::Vector3d(v[1], v[2], v[3]))});
  }
  return out;
}

struct ColmapImage {
  int id = 0, camera = 0;
  std::string name;
  Rigid3 cam_from_world;
};

// images.txt: "IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME", each followed by its (here empty) 2D points line.
inline std::vector<ColmapImage> read_colmap_images(const fs::path& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::vector<ColmapImage> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    ColmapImage im;
    double q[4], t[3];
    ls >> im.id;
    for (double& x : q) ls >> x;
    for (double& x : t) ls >> x;
    ls >> im.camera >> im.name;
    EXPECT_TRUE(ls) << path << ": " << line;
    im.cam_from_world = Rigid3(rotation_of(q[0], q[1], q[2], q[3]), Eigen::Vector3d(t[0], t[1], t[2]));
    out.push_back(im);
    std::string points;
    EXPECT_TRUE(std::getline(in, points)) << path << ": no 2D points line after image " << im.id;
    EXPECT_EQ(points, "") << path;
  }
  return out;
}

}  // namespace scr::export_test
