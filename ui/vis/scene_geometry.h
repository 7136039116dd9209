// What the 3D view shows of a whole scene, as plain data made off the GUI thread: the scene's point cloud
// (the engine's scene_point_cloud, export/point_cloud.h: ground-truth scene coordinates of the training frames,
// subsampled to a point budget; what `scr export cloud` writes), the scene's bounding box (it also scales the
// XYZ -> RGB coordinate images), the camera trajectories of both splits and an estimate of the world's up
// direction.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "data/scene.h"
#include "export/point_cloud.h"
#include "vis/image_vis.h"

namespace scr::ui {

struct GeometryOptions {
  SceneCloudOptions cloud;  // the cloud's point budget (--points; the bench uses 1,000,000), frames, seed
};

struct Trajectory {
  std::string sequence;
  Split split = Split::kTrain;
  std::vector<Eigen::Vector3f> positions;  // camera centres (world_from_cam translation), frame order
};

struct SceneGeometry {
  std::vector<float> xyz;                         // 3 floats per point, world metres; random order once complete
  std::vector<uint8_t> rgb;                       // 3 bytes per point, the pixel's colour
  Bounds3 bounds;                                 // 0.5 / 99.5 percentiles of the cloud per axis
  Eigen::Vector3f up = Eigen::Vector3f::UnitZ();  // mean of the training cameras' -y axes
  std::vector<Trajectory> trajectories;
  int frames_used = 0, frames_skipped = 0, frames_total = 0;
  bool complete = false;  // false in the partial snapshots published while loading
  std::string error;      // set when the scene could not be read at all
  size_t point_count() const { return xyz.size() / 3; }
};

// Reads the scene (opened with `scene_options`, bad frames skipped) and builds its geometry. `progress` is
// called with a partial result every ~10% of the frames; `should_stop` ends early (result incomplete).
// Deterministic for the options. Never throws: errors go to SceneGeometry::error.
SceneGeometry build_scene_geometry(const fs::path& scene_dir, const SceneOptions& scene_options,
                                   const GeometryOptions& options,
                                   const std::function<void(const SceneGeometry&)>& progress = {},
                                   const std::function<bool()>& should_stop = {});

// Bounds of a point set (3 floats per point): per-axis `lo` / `hi` quantiles (0..1), padded by 1 mm.
Bounds3 quantile_bounds(const std::vector<float>& xyz, double lo = 0.005, double hi = 0.995);

}  // namespace scr::ui
