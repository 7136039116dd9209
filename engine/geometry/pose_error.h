// Pose errors as the paper reports them. Both estimates are world_from_cam (camera-to-world).
#pragma once

#include "geometry/rigid.h"

namespace scr {

struct PoseError {
  double rotation_deg = 0;   // angle of R_est^T R_gt, after projecting both to the nearest rotation (SVD)
  double translation_m = 0;  // distance between the two camera centres
};

// 7-Scenes ground-truth rotations are off orthonormal by ~1e-4; without the SVD projection the trace formula
// reports ~0.8 degrees for a perfect estimate.
PoseError pose_error(const Rigid3& world_from_cam_est, const Rigid3& world_from_cam_gt);

}  // namespace scr
