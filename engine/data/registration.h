// Ground-truth scene coordinates from depth + pose (see Registration in scene_config.h for the two modes).
#pragma once

#include <opencv2/core.hpp>

#include "data/scene_config.h"

namespace scr {

// True for 7-Scenes' invalid depth values: 0 (no reading) and 65535 (saturated / no return).
inline bool depth_is_valid(uint16_t d) { return d != 0 && d != 65535; }

// The colour camera's world_from_cam, given the pose file's camera (the depth camera in kCalibrated):
// world_from_depth * inverse(color_from_depth); in kNone the same pose.
Rigid3 color_world_from_cam(const Rigid3& world_from_file_cam, const SceneConfig& config);
// The other way, for a pose given for the colour camera (a pseudo ground truth, TUM's groundtruth.txt): the pose
// file camera's world_from_cam, world_from_color * color_from_depth in kCalibrated; in kNone the same pose.
Rigid3 file_world_from_cam(const Rigid3& world_from_color, const SceneConfig& config);

struct CoordinateImage {
  cv::Mat coords;  // CV_32FC3 p_world, NaN where invalid
  cv::Mat mask;    // CV_8UC1 255 / 0
};

// Scene coordinates for the pixels of `out_camera` (the frame's camera, possibly scaled). `depth` is the
// CV_16UC1 depth image; `frame_camera` is the frame's camera at full resolution: the colour camera in
// kCalibrated, the depth camera (registered to colour) in kNone. Every depth point is projected into the
// full-resolution frame camera and rounded to the nearest pixel; where several land on one pixel the nearest
// (smallest z) wins. When out_camera is the frame camera, that is the result (each coordinate projects within
// 0.5 px of its pixel centre). At another resolution each output pixel gets the point on its centre ray,
// from the inverse depth interpolated between the four full-resolution pixels around it, and is invalid at
// depth edges and holes there (see the .cpp): it projects onto its pixel centre.
CoordinateImage compute_scene_coordinates(const cv::Mat& depth, const Rigid3& world_from_file_cam,
                                          const SceneConfig& config, const PinholeCamera& frame_camera,
                                          const PinholeCamera& out_camera);

}  // namespace scr
