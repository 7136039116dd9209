// Synthetic PnP problems with planted noise and outliers, for the solver's tests and `scr bench solver`: a
// grid of pixels of a 640x480 camera with the 7-Scenes colour intrinsics, scene points 0.5-4 m in front of it.
#pragma once

#include <cstdint>
#include <vector>

#include "geometry/camera.h"
#include "geometry/rigid.h"
#include "solver/correspondences.h"

namespace scr {

struct SyntheticProblemOptions {
  PinholeCamera camera = PinholeCamera::seven_scenes_color();
  int cols = 40;  // pixel grid (N = cols * rows), like grid_correspondences
  int rows = 40;
  double min_depth_m = 0.5;  // depth along the optical axis, uniform in [min, max]
  double max_depth_m = 4.0;
  double noise_px = 1.0;     // Gaussian noise (sigma, pixels) on the observed pixel of every inlier
  double outlier_ratio = 0;  // this share of the correspondences (rounded) gets a scene point drawn uniformly
                             // from the bounding box of all true points: a gross outlier
  void check() const;
};

struct SyntheticProblem {
  std::vector<Correspondence> correspondences;
  std::vector<bool> is_outlier;
  Rigid3 world_from_cam;  // the true pose: random rotation, camera centre uniform in [-2, 2]^3 m
  Rigid3 cam_from_world;
};

SyntheticProblem make_synthetic_problem(const SyntheticProblemOptions& options, uint64_t seed);

}  // namespace scr
