// 2D-3D correspondences, the solver's input: a pixel of the original colour image and the scene coordinate
// (p_world) predicted for it, plus how to take the paper's N = 40 x 40 grid of them from a coordinate image
// that may have been computed at a lower (network) resolution.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "geometry/camera.h"

namespace scr {

struct Correspondence {
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();    // original image pixel units; integers are pixel centres
  Eigen::Vector3d p_world = Eigen::Vector3d::Zero();  // scene coordinate in metres, world frame
  bool valid = true;  // false: ignored by the solver (non-finite values are ignored too)
};

// True if `c.valid` and all five numbers are finite.
bool is_usable(const Correspondence& c);

struct GridOptions {
  int cols = 40;       // grid columns; N = cols * rows (the paper: 40 x 40 = 1600)
  int rows = 40;       // grid rows
  void check() const;  // both in [1, 100000]
};

// The paper's N correspondences from a scene coordinate image `coords` (CV_32FC3, p_world in metres, NaN where
// invalid) of size coords_camera.width x coords_camera.height (e.g. the network's output resolution).
// `image_camera` is the colour camera of the original image; coords_camera must be image_camera.scaled_to(W, H)
// (checked, scr::Error otherwise). Grid cell (i, j) takes coordinate pixel u = floor((i + 0.5) W / cols),
// v = floor((j + 0.5) H / rows); cols and rows are clamped to W and H so no pixel is taken twice. The returned
// pixel is in original image units, u_orig = (u + 0.5) / s - 0.5 with s = W / image_camera.width (the
// convention of geometry/camera.h), so the inlier threshold tau keeps its meaning at any resolution.
// Order: row-major over the grid; invalid coordinates give entries with valid = false (N stays fixed).
std::vector<Correspondence> grid_correspondences(const cv::Mat& coords, const PinholeCamera& coords_camera,
                                                 const PinholeCamera& image_camera, const GridOptions& options = {});

// The grid pixel index (0-based, in the coordinate image) of cell `i` of `cells` along an axis of `size` pixels.
inline int grid_pixel_index(int i, int cells, int size) {
  return static_cast<int>((static_cast<long long>(2 * i + 1) * size) / (2LL * cells));
}

}  // namespace scr
