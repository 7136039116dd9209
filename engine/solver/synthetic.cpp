#include "solver/synthetic.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/options.h"
#include "core/rng.h"

namespace scr {

void SyntheticProblemOptions::check() const {
  check_range("cols", cols, 1, 10000);
  check_range("rows", rows, 1, 10000);
  check_range("min_depth_m", min_depth_m, 1e-3, 1e3);
  check_range("max_depth_m", max_depth_m, min_depth_m, 1e3);
  check_range("noise_px", noise_px, 0.0, 1e3);
  check_range("outlier_ratio", outlier_ratio, 0.0, 1.0);
}

SyntheticProblem make_synthetic_problem(const SyntheticProblemOptions& o, uint64_t seed) {
  o.check();
  Rng rng(seed);
  SyntheticProblem p;
  Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  q.normalize();
  p.world_from_cam.rotation = q.toRotationMatrix();
  p.world_from_cam.translation = {rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2)};
  p.cam_from_world = p.world_from_cam.inverse();
  const PinholeCamera& cam = o.camera;
  const int n = o.cols * o.rows;
  p.correspondences.resize(n);
  p.is_outlier.assign(n, false);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (int j = 0; j < o.rows; ++j)
    for (int i = 0; i < o.cols; ++i) {
      double u = grid_pixel_index(i, o.cols, cam.width), v = grid_pixel_index(j, o.rows, cam.height);
      double z = rng.uniform(o.min_depth_m, o.max_depth_m);
      Correspondence& c = p.correspondences[j * o.cols + i];
      c.p_world = p.world_from_cam * cam.backproject(u, v, z);
      c.pixel = {u + o.noise_px * rng.normal(), v + o.noise_px * rng.normal()};
      lo = lo.cwiseMin(c.p_world);
      hi = hi.cwiseMax(c.p_world);
    }
  // Exactly round(ratio * N) outliers at random positions (partial Fisher-Yates).
  const int outliers = static_cast<int>(std::lround(o.outlier_ratio * n));
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  for (int k = 0; k < outliers; ++k) {
    std::swap(order[k], order[k + rng.below(static_cast<uint64_t>(n - k))]);
    Correspondence& c = p.correspondences[order[k]];
    c.p_world = {rng.uniform(lo.x(), hi.x()), rng.uniform(lo.y(), hi.y()), rng.uniform(lo.z(), hi.z())};
    p.is_outlier[order[k]] = true;
  }
  return p;
}

}  // namespace scr
