// The refinement of Algorithm 1: Levenberg-Marquardt on SE(3) minimising the squared reprojection error (in
// original image pixels) of a set of inliers, started at the current pose. No robust loss: the set is the
// current pose's inliers (at most P of them).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/option_fields.h"

#include "geometry/camera.h"
#include "geometry/rigid.h"

namespace scr {

struct RefineOptions {
  int max_iterations = 10;               // LM iterations (accepted or rejected steps)
  double initial_damping = 1e-4;         // lambda of the first iteration, relative to diag(J^T J)
  double min_step = 1e-10;               // stop when |delta| (radians and metres) is below this
  double min_relative_decrease = 1e-10;  // stop when an accepted step lowers the cost by less than this share

  void check() const;  // each field's range (refine_option_fields())
};
// RefineOptions' fields (core/option_fields.h), keyed refine_* as SolverOptions (which holds one) lists them.
const std::vector<OptionField<RefineOptions>>& refine_option_fields();

struct RefineReport {
  int iterations = 0;         // iterations run
  int points = 0;             // points used (in front of the camera at the start)
  double initial_rms_px = 0;  // RMS reprojection error before, over the points used
  double final_rms_px = 0;    // and after
  bool improved = false;      // the pose changed (at least one step was accepted)
};

// Refines `cam_from_world` in place from the correspondences `pixels[indices[k]]` <-> `p_world[indices[k]]`
// for k < count (all of 0..count-1 when indices is null). Update: cam_from_world <- exp(delta) * cam_from_world
// with delta = (omega, v) in so(3) x R^3. Points behind the camera at the start are left out; a step that puts
// a used point behind the camera is rejected. Needs at least 3 points; with fewer the pose is unchanged.
RefineReport refine_pose_lm(const PinholeCamera& camera, const Eigen::Vector2d* pixels, const Eigen::Vector3d* p_world,
                            const int* indices, int count, Rigid3* cam_from_world, const RefineOptions& options = {});

}  // namespace scr
