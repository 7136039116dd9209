#include "geometry/pose_error.h"

namespace scr {

PoseError pose_error(const Rigid3& world_from_cam_est, const Rigid3& world_from_cam_gt) {
  PoseError e;
  e.rotation_deg = rotation_angle_between_deg(world_from_cam_est.rotation, world_from_cam_gt.rotation);
  e.translation_m = (world_from_cam_est.translation - world_from_cam_gt.translation).norm();
  return e;
}

}  // namespace scr
