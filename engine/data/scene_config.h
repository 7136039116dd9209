// How to read a scene: cameras, depth registration, depth units, which poses are the ground truth. 7-Scenes'
// values are the defaults, another layout gives its own (scene_layout.h); a scene may carry `scr_scene.json`
// (the synthetic renderer writes one), or the user passes a config file from elsewhere (datasets may be
// read-only), merged over the layout's values. A frame may override the colour intrinsics with
// `frame-NNNNNN.intrinsics.txt` ("fx fy cx cy", pixels at the colour image's resolution).
#pragma once

#include <string>
#include <vector>

#include "core/json_io.h"
#include "geometry/camera.h"
#include "geometry/rigid.h"

namespace scr {

enum class Registration {
  // 7-Scenes default: depth and colour are two cameras. Each valid depth pixel is back-projected with the
  // depth intrinsics, moved into the colour camera by color_from_depth, projected with the colour
  // intrinsics into the nearest colour pixel (z-buffer: nearest point wins). The pose file follows the
  // depth camera; the colour camera's pose is world_from_depth * inverse(color_from_depth).
  kCalibrated,
  // Depth is registered to colour: depth pixel (u, v) is colour pixel (u, v). The depth camera is the
  // frame's camera: its intrinsics back-project the depth and are the frame's intrinsics, and the pose file
  // is its pose (synthetic scenes and registered captures, where depth == colour intrinsics; a config that
  // gives only one of `color` / `depth` uses it for both). Forced onto 7-Scenes (`--registration none`) this
  // is the naive pipeline that ignores the registration: geometry stays consistent (585 px, depth pose)
  // but each pixel's colour belongs to a different ray.
  kNone,
};

std::string to_string(Registration r);
Registration registration_from_string(const std::string& s);  // "calibrated" | "none"; throws otherwise

// The Kinect depth-to-colour extrinsic of the LIRIS calibration, used by published 7-Scenes pipelines:
// p_color = color_from_depth * p_depth, metres.
Rigid3 kinect_color_from_depth();

// JSON forms shared with other writers (scr eval --dump): a camera as {width, height, fx, fy, cx, cy}; a
// rigid transform as its 4x4 matrix, an array of 4 rows.
Json camera_to_json(const PinholeCamera& camera);
Json rigid_to_json(const Rigid3& transform);

struct SceneConfig {
  Registration registration = Registration::kCalibrated;
  PinholeCamera color = PinholeCamera::seven_scenes_color();  // colour camera (image size included)
  PinholeCamera depth = PinholeCamera::seven_scenes_depth();  // depth camera (in kNone: the frame's camera)
  Rigid3 color_from_depth = kinect_color_from_depth();        // used in kCalibrated only
  double depth_unit_m = 0.001;                                // metres per depth PNG unit (7-Scenes: millimetres)
  std::string color_extension;                                // ".color.png" or ".color.jpg"; empty = detect per scene
  std::string description;  // free text (the synthetic renderer records its preset and seed)
  // Pose files that replace the dataset's poses as the ground truth (data/pose_list.h; SceneOptions::pose_files,
  // `--poses`, overrides them): file names relative to the config file's folder. Empty: the dataset's own.
  std::vector<std::string> poses;
  int test_every = 10;  // TUM RGB-D layout (no split files): frames 0, N, 2N, ... in time order are the test split

  void check() const;  // throws scr::Error naming the bad field
  // Every key; "poses" and "test_every" only where they differ from their defaults.
  Json to_json() const;
  // Keys over `base` (a layout's cameras, scene_layout.h; missing keys keep its values); `where` names the file in
  // errors.
  static SceneConfig from_json(const Json& json, const std::string& where, const SceneConfig& base);
  static SceneConfig from_json(const Json& json, const std::string& where);  // over SceneConfig's defaults
  static SceneConfig load(const fs::path& path, const SceneConfig& base);
  static SceneConfig load(const fs::path& path);
  void save(const fs::path& path) const;
};

}  // namespace scr
