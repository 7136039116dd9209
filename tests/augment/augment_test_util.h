// Frames and checks shared by the augmentation tests: hand-made planes (exact geometry), a synthetic render
// (exact depth), a real redkitchen-mini frame, and the invariants the issue asks for.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <optional>
#include <vector>

#include "augment/augment.h"
#include "common/test_support.h"
#include "data/scene.h"
#include "data/synth.h"

namespace scr::test {

// A deterministic texture colour for a point (so colours follow the geometry).
inline cv::Vec3b texture_color(const Eigen::Vector3d& p) {
  auto wave = [](double a) { return static_cast<uint8_t>(127.5 + 127.0 * std::sin(a)); };
  return {wave(17.0 * p.x() + 3.0 * p.y()), wave(13.0 * p.y() - 5.0 * p.z()), wave(11.0 * p.z() + 7.0 * p.x())};
}

// A frame seeing, at pixel (u, v), the point at depth depth_of(u, v) on its ray (metres; <= 0 or NaN:
// invalid). world_from_cam is a fixed, non-trivial pose.
inline Frame frame_from_depth_fn(int width, int height, const std::function<double(int, int)>& depth_of) {
  Frame f;
  f.id = FrameId::parse("seq-01/frame-000000");
  f.camera = PinholeCamera::seven_scenes_color().scaled_to(width, height);
  f.world_from_cam = Rigid3(rotation_from_axis_angle(Eigen::Vector3d(0.2, -0.4, 0.1)), Eigen::Vector3d(0.5, -1.0, 2.0));
  f.color.create(height, width, CV_8UC3);
  f.coords.create(height, width, CV_32FC3);
  f.mask.create(height, width, CV_8UC1);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      double z = depth_of(u, v);
      if (!(z > 0)) {
        f.color.at<cv::Vec3b>(v, u) = {0, 0, 0};
        f.coords.at<cv::Vec3f>(v, u) = {nan, nan, nan};
        f.mask.at<uint8_t>(v, u) = 0;
        continue;
      }
      Eigen::Vector3d p = f.world_from_cam * f.camera.backproject(u, v, z);
      f.color.at<cv::Vec3b>(v, u) = texture_color(p);
      f.coords.at<cv::Vec3f>(v, u) = {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
      f.mask.at<uint8_t>(v, u) = 255;
    }
  return f;
}

// A plane through (0, 0, z0) in camera coordinates, tilted by tilt_deg about the camera's y axis.
inline Frame plane_frame(int width, int height, double z0, double tilt_deg = 0.0) {
  PinholeCamera cam = PinholeCamera::seven_scenes_color().scaled_to(width, height);
  const double t = std::tan(tilt_deg * M_PI / 180.0);
  // Plane z = z0 + t * x; the ray (a, b, 1) * z meets it at z = z0 / (1 - t * a).
  return frame_from_depth_fn(width, height, [=](int u, int v) {
    double a = (u - cam.cx) / cam.fx;
    return z0 / (1.0 - t * a);
  });
}

// A synthetic render (SynthWorld, exact float depth) as a Frame: coordinates on each pixel's ray. `index`
// (0-11) picks a pose of a 12-pose camera path.
inline Frame synth_frame(const std::string& preset, int width, int height, int index = 0, uint64_t seed = 3) {
  SynthWorld world = SynthWorld::make(preset, seed);
  PinholeCamera cam = PinholeCamera::seven_scenes_color().scaled_to(width, height);
  Rigid3 world_from_cam = world.camera_path(1, 12).at(index);
  SynthView view = world.render(cam, world_from_cam);
  Frame f;
  f.id = FrameId::parse("seq-01/frame-" + std::to_string(index));
  f.camera = cam;
  f.world_from_cam = world_from_cam;
  f.color = view.color;
  f.coords.create(height, width, CV_32FC3);
  f.mask.create(height, width, CV_8UC1);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      float z = view.depth_m.at<float>(v, u);
      if (!std::isfinite(z) || z <= 0 || z > 5.0f) {
        f.coords.at<cv::Vec3f>(v, u) = {nan, nan, nan};
        f.mask.at<uint8_t>(v, u) = 0;
        continue;
      }
      Eigen::Vector3d p = world_from_cam * cam.backproject(u, v, z);
      f.coords.at<cv::Vec3f>(v, u) = {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
      f.mask.at<uint8_t>(v, u) = 255;
    }
  return f;
}

// A frame of a scene read through the data layer (Scene::open + load), no cache.
inline Frame scene_frame(const fs::path& dir, const std::string& id, int width, int height) {
  SceneOptions so;
  so.width = width;
  so.height = height;
  so.use_cache = false;
  return Scene::open(dir, so).load(FrameId::parse(id));
}

// mask 255 <=> all three coordinates finite, everywhere. Returns the number of pixels violating it.
inline int inconsistent_pixels(const Frame& f) {
  int bad = 0;
  for (int v = 0; v < f.height(); ++v)
    for (int u = 0; u < f.width(); ++u) {
      const cv::Vec3f& p = f.coords.at<cv::Vec3f>(v, u);
      bool finite = std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
      bool nan = std::isnan(p[0]) && std::isnan(p[1]) && std::isnan(p[2]);
      uint8_t m = f.mask.at<uint8_t>(v, u);
      if (!((m == 255 && finite) || (m == 0 && nan))) ++bad;
    }
  return bad;
}

// Invalid pixels whose four neighbours are all valid (pinholes).
inline int isolated_invalid_pixels(const cv::Mat& mask) {
  int n = 0;
  for (int v = 1; v + 1 < mask.rows; ++v)
    for (int u = 1; u + 1 < mask.cols; ++u)
      if (!mask.at<uint8_t>(v, u) && mask.at<uint8_t>(v - 1, u) && mask.at<uint8_t>(v + 1, u) &&
          mask.at<uint8_t>(v, u - 1) && mask.at<uint8_t>(v, u + 1))
        ++n;
  return n;
}

// Pinholes inside a surface: isolated invalid pixels whose four neighbours' depths in the frame's camera
// agree within `ratio` (at a depth edge a one-pixel sliver of newly revealed background is not a pinhole:
// nothing in the source saw it).
inline int pinholes_in_surfaces(const Frame& f, double ratio = 0.05) {
  const Rigid3 cam_from_world = f.world_from_cam.inverse();
  auto depth = [&](int u, int v) {
    const cv::Vec3f& p = f.coords.at<cv::Vec3f>(v, u);
    return (cam_from_world * Eigen::Vector3d(p[0], p[1], p[2])).z();
  };
  int n = 0;
  for (int v = 1; v + 1 < f.height(); ++v)
    for (int u = 1; u + 1 < f.width(); ++u) {
      const cv::Mat& m = f.mask;
      if (m.at<uint8_t>(v, u) || !m.at<uint8_t>(v - 1, u) || !m.at<uint8_t>(v + 1, u) || !m.at<uint8_t>(v, u - 1) ||
          !m.at<uint8_t>(v, u + 1))
        continue;
      double z[4] = {depth(u - 1, v), depth(u + 1, v), depth(u, v - 1), depth(u, v + 1)};
      double lo = *std::min_element(z, z + 4), hi = *std::max_element(z, z + 4);
      n += hi <= lo * (1 + ratio);
    }
  return n;
}

struct ReprojectionCheck {
  int valid = 0;
  int off_pixel = 0;  // valid pixels whose coordinate projects more than 0.5 px (+ tolerance) away in u or v
  int behind = 0;     // valid pixels whose coordinate has depth <= 0 in the frame's camera
  double max_error_px = 0;
};

// Projects every valid coordinate with the frame's own pose and intrinsics (double precision).
inline ReprojectionCheck check_reprojection(const Frame& f, double tolerance_px = 1e-3) {
  ReprojectionCheck r;
  const Rigid3 cam_from_world = f.world_from_cam.inverse();
  for (int v = 0; v < f.height(); ++v)
    for (int u = 0; u < f.width(); ++u) {
      if (!f.mask.at<uint8_t>(v, u)) continue;
      ++r.valid;
      const cv::Vec3f& p = f.coords.at<cv::Vec3f>(v, u);
      Eigen::Vector3d p_cam = cam_from_world * Eigen::Vector3d(p[0], p[1], p[2]);
      if (!(p_cam.z() > 0)) {
        ++r.behind;
        continue;
      }
      Eigen::Vector2d q = f.camera.project(p_cam);
      double e = std::max(std::abs(q.x() - u), std::abs(q.y() - v));
      r.max_error_px = std::max(r.max_error_px, e);
      if (e > 0.5 + tolerance_px) ++r.off_pixel;
    }
  return r;
}

inline bool same_bytes(const cv::Mat& a, const cv::Mat& b) {
  if (a.type() != b.type() || a.size() != b.size()) return false;
  for (int r = 0; r < a.rows; ++r)
    if (std::memcmp(a.ptr(r), b.ptr(r), a.cols * a.elemSize()) != 0) return false;
  return true;
}

inline bool same_frame_bytes(const Frame& a, const Frame& b) {
  return same_bytes(a.color, b.color) && same_bytes(a.coords, b.coords) && same_bytes(a.mask, b.mask) &&
         a.world_from_cam.rotation == b.world_from_cam.rotation &&
         a.world_from_cam.translation == b.world_from_cam.translation;
}

// The redkitchen-mini frame the tests use, at 320 x 240, or nullopt when SCR_TEST_DATA is not set.
inline std::optional<Frame> redkitchen_frame(const std::string& id = "seq-01/frame-000150") {
  auto dir = test_data_dir();
  if (!dir) return std::nullopt;
  return scene_frame(*dir / "redkitchen-mini", id, 320, 240);
}

}  // namespace scr::test
