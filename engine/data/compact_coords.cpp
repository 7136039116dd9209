#include "data/compact_coords.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/LU>

namespace scr {
namespace {

// A pixel's offset from its centre, in 1/14 px, into 4 bits (two's complement, [-7, 7]: [-0.5, 0.5] px, 0 exact).
uint8_t offset_nibble(double offset_px, int& clamped) {
  long q = std::lround(offset_px / kCompactOffsetUnitPx);
  if (q < -7 || q > 7) {
    ++clamped;
    q = std::clamp(q, -7L, 7L);
  }
  return static_cast<uint8_t>(q & 0xF);
}

double nibble_offset(uint8_t nibble) {
  const int q = (nibble & 0x8) ? static_cast<int>(nibble) - 16 : static_cast<int>(nibble);
  return q * kCompactOffsetUnitPx;  // -8 (never written) reads as -8/14
}

}  // namespace

CompactCoords compact_coords(const cv::Mat& coords, const Rigid3& world_from_cam, const PinholeCamera& camera,
                             CompactLoss* loss) {
  CV_Assert(coords.type() == CV_32FC3);
  CompactCoords c;
  c.width = coords.cols;
  c.height = coords.rows;
  c.depth.assign(static_cast<size_t>(c.width) * c.height, 0);
  c.offset.assign(c.depth.size(), 0);
  const Eigen::Matrix3d cam_from_world_r = world_from_cam.rotation.inverse();
  const Eigen::Vector3d t = world_from_cam.translation;
  CompactLoss l;
  const double max_z = std::numeric_limits<uint16_t>::max() * kCompactDepthUnitM;
  for (int v = 0; v < c.height; ++v) {
    const cv::Vec3f* row = coords.ptr<cv::Vec3f>(v);
    for (int u = 0; u < c.width; ++u) {
      const cv::Vec3f& w = row[u];
      if (std::isnan(w[0])) continue;
      const Eigen::Vector3d p = cam_from_world_r * (Eigen::Vector3d(w[0], w[1], w[2]) - t);
      const long z = std::lround(p.z() / kCompactDepthUnitM);
      if (z < 1 || p.z() > max_z) {
        ++l.dropped;
        continue;
      }
      const size_t i = static_cast<size_t>(v) * c.width + u;
      c.depth[i] = static_cast<uint16_t>(z);
      const Eigen::Vector2d px = camera.project(p);
      c.offset[i] =
          static_cast<uint8_t>(offset_nibble(px.x() - u, l.clamped) | (offset_nibble(px.y() - v, l.clamped) << 4));
    }
  }
  if (loss) *loss = l;
  return c;
}

void expand_coords(const CompactCoords& c, const Rigid3& world_from_cam, const PinholeCamera& camera, cv::Mat& coords,
                   cv::Mat& mask) {
  coords.create(c.height, c.width, CV_32FC3);
  mask.create(c.height, c.width, CV_8UC1);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const Eigen::Matrix3d& r = world_from_cam.rotation;
  const Eigen::Vector3d& t = world_from_cam.translation;
  for (int v = 0; v < c.height; ++v) {
    cv::Vec3f* out = coords.ptr<cv::Vec3f>(v);
    uint8_t* m = mask.ptr<uint8_t>(v);
    for (int u = 0; u < c.width; ++u) {
      const size_t i = static_cast<size_t>(v) * c.width + u;
      if (c.depth[i] == 0) {
        out[u] = cv::Vec3f(nan, nan, nan);
        m[u] = 0;
        continue;
      }
      const double z = c.depth[i] * kCompactDepthUnitM;
      const uint8_t o = c.offset[i];
      const Eigen::Vector3d w = r * camera.backproject(u + nibble_offset(o & 0xF), v + nibble_offset(o >> 4), z) + t;
      out[u] = cv::Vec3f(static_cast<float>(w.x()), static_cast<float>(w.y()), static_cast<float>(w.z()));
      m[u] = 255;
    }
  }
}

Frame expand(const CompactFrame& f) {
  Frame out;
  out.id = f.id;
  out.color = f.color.clone();  // a copy: callers may change it in place
  out.camera = f.camera;
  out.world_from_cam = f.world_from_cam;
  expand_coords(f.coords, f.world_from_cam, f.camera, out.coords, out.mask);
  return out;
}

}  // namespace scr
