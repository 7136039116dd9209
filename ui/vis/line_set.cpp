#include "vis/line_set.h"

namespace scr::ui {

void LineSet::add(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Rgb8& color) {
  xyz.insert(xyz.end(), {a.x(), a.y(), a.z(), b.x(), b.y(), b.z()});
  rgb.insert(rgb.end(), {color[0], color[1], color[2], color[0], color[1], color[2]});
}

void add_frustum(LineSet& lines, const Rigid3& world_from_cam, const PinholeCamera& camera, float depth_m,
                 const Rgb8& color) {
  auto world = [&](double u, double v) -> Eigen::Vector3f {
    return (world_from_cam * camera.backproject(u, v, depth_m)).cast<float>();
  };
  const double w = camera.width - 0.5, h = camera.height - 0.5;
  Eigen::Vector3f c = world_from_cam.translation.cast<float>();
  Eigen::Vector3f p00 = world(-0.5, -0.5), p10 = world(w, -0.5), p11 = world(w, h), p01 = world(-0.5, h);
  for (const Eigen::Vector3f& p : {p00, p10, p11, p01}) lines.add(c, p, color);
  lines.add(p00, p10, color);
  lines.add(p10, p11, color);
  lines.add(p11, p01, color);
  lines.add(p01, p00, color);
  // Image "up" (-y in the camera) tick: a small triangle above the top edge.
  Eigen::Vector3f top = world(camera.width * 0.5 - 0.5, -0.5 - camera.height * 0.15);
  Eigen::Vector3f a = world(camera.width * 0.35, -0.5), b = world(camera.width * 0.65, -0.5);
  lines.add(a, top, color);
  lines.add(top, b, color);
}

void add_polyline(LineSet& lines, const std::vector<Eigen::Vector3f>& points, const Rgb8& color) {
  for (size_t i = 1; i < points.size(); ++i) lines.add(points[i - 1], points[i], color);
}

void add_axes(LineSet& lines, float length_m) {
  lines.add(Eigen::Vector3f::Zero(), Eigen::Vector3f(length_m, 0, 0), {230, 60, 60});
  lines.add(Eigen::Vector3f::Zero(), Eigen::Vector3f(0, length_m, 0), {60, 200, 60});
  lines.add(Eigen::Vector3f::Zero(), Eigen::Vector3f(0, 0, length_m), {70, 110, 240});
}

}  // namespace scr::ui
