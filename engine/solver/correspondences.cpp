#include "solver/correspondences.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.h"
#include "core/options.h"

namespace scr {

bool is_usable(const Correspondence& c) {
  return c.valid && std::isfinite(c.pixel.x()) && std::isfinite(c.pixel.y()) && c.p_world.allFinite();
}

void GridOptions::check() const {
  check_range("grid.cols", cols, 1, 100000);
  check_range("grid.rows", rows, 1, 100000);
}

std::vector<Correspondence> grid_correspondences(const cv::Mat& coords, const PinholeCamera& coords_camera,
                                                 const PinholeCamera& image_camera, const GridOptions& options) {
  options.check();
  const char* where = "grid_correspondences";
  if (coords.type() != CV_32FC3) fail(where, "coordinate image must be CV_32FC3");
  if (coords.cols != coords_camera.width || coords.rows != coords_camera.height) {
    std::ostringstream os;
    os << "coordinate image is " << coords.cols << "x" << coords.rows << " but its camera is " << coords_camera.width
       << "x" << coords_camera.height;
    fail(where, os.str());
  }
  if (image_camera.width <= 0 || image_camera.height <= 0) fail(where, "image camera has no size");
  PinholeCamera expected = image_camera.scaled_to(coords_camera.width, coords_camera.height);
  double tol = 1e-6 * std::max(1.0, std::abs(expected.fx));
  if (std::abs(expected.fx - coords_camera.fx) > tol || std::abs(expected.fy - coords_camera.fy) > tol ||
      std::abs(expected.cx - coords_camera.cx) > 1e-6 || std::abs(expected.cy - coords_camera.cy) > 1e-6) {
    std::ostringstream os;
    os << "coordinate camera (fx " << coords_camera.fx << ", cx " << coords_camera.cx
       << ") is not the image camera scaled to " << coords_camera.width << "x" << coords_camera.height << " (fx "
       << expected.fx << ", cx " << expected.cx << ")";
    fail(where, os.str());
  }
  const int cols = std::min(options.cols, coords.cols);
  const int rows = std::min(options.rows, coords.rows);
  // Inverse of scale_pixel_coordinate: u_orig = (u + 0.5) / s - 0.5.
  const double inv_sx = static_cast<double>(image_camera.width) / coords.cols;
  const double inv_sy = static_cast<double>(image_camera.height) / coords.rows;
  std::vector<Correspondence> out(static_cast<size_t>(cols) * rows);
  for (int j = 0; j < rows; ++j) {
    int v = grid_pixel_index(j, rows, coords.rows);
    const cv::Vec3f* row = coords.ptr<cv::Vec3f>(v);
    for (int i = 0; i < cols; ++i) {
      int u = grid_pixel_index(i, cols, coords.cols);
      Correspondence& c = out[static_cast<size_t>(j) * cols + i];
      c.pixel = {scale_pixel_coordinate(u, inv_sx), scale_pixel_coordinate(v, inv_sy)};
      const cv::Vec3f& p = row[u];
      c.p_world = {p[0], p[1], p[2]};
      c.valid = std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
    }
  }
  return out;
}

}  // namespace scr
