// Coloured line segments for the 3D view (camera frustums, trajectories, axes) as plain data: the GUI
// builds them from poses and uploads them. No OpenGL here.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "geometry/camera.h"
#include "geometry/rigid.h"

namespace scr::ui {

using Rgb8 = std::array<uint8_t, 3>;

struct LineSet {
  std::vector<float> xyz;    // 3 floats per vertex, 2 vertices per segment
  std::vector<uint8_t> rgb;  // 3 bytes per vertex
  void add(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Rgb8& color);
  size_t vertex_count() const { return xyz.size() / 3; }
  void clear() {
    xyz.clear();
    rgb.clear();
  }
};

// The pyramid of a camera (apex at its centre, base the image rectangle at `depth_m` along its axis) plus a
// short "up" tick on the top edge so the image orientation reads.
void add_frustum(LineSet& lines, const Rigid3& world_from_cam, const PinholeCamera& camera, float depth_m,
                 const Rgb8& color);
// Consecutive points joined.
void add_polyline(LineSet& lines, const std::vector<Eigen::Vector3f>& points, const Rgb8& color);
// World axes at the origin: x red, y green, z blue, `length_m` long.
void add_axes(LineSet& lines, float length_m);

}  // namespace scr::ui
