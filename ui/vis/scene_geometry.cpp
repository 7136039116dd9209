#include "vis/scene_geometry.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.h"

namespace scr::ui {

Bounds3 quantile_bounds(const std::vector<float>& xyz, double lo, double hi) {
  Bounds3 b;
  const size_t n = xyz.size() / 3;
  if (n == 0) return b;
  std::vector<float> axis(n);
  for (int c = 0; c < 3; ++c) {
    for (size_t i = 0; i < n; ++i) axis[i] = xyz[3 * i + c];
    size_t ilo = static_cast<size_t>(std::floor(lo * (n - 1))), ihi = static_cast<size_t>(std::ceil(hi * (n - 1)));
    std::nth_element(axis.begin(), axis.begin() + ilo, axis.end());
    b.min[c] = axis[ilo] - 1e-3f;
    std::nth_element(axis.begin(), axis.begin() + ihi, axis.end());
    b.max[c] = axis[ihi] + 1e-3f;
  }
  return b;
}

SceneGeometry build_scene_geometry(const fs::path& scene_dir, const SceneOptions& scene_options,
                                   const GeometryOptions& options,
                                   const std::function<void(const SceneGeometry&)>& progress,
                                   const std::function<bool()>& should_stop) {
  SceneGeometry g;
  try {
    SceneOptions so = scene_options;
    so.skip_bad_frames = true;
    Scene scene = Scene::open(scene_dir, so);
    // Trajectories of both splits, from the pose files only (cheap).
    Eigen::Vector3d up_sum = Eigen::Vector3d::Zero();
    for (Split split : {Split::kTrain, Split::kTest}) {
      for (const FrameId& id : scene.frames(split)) {
        if (g.trajectories.empty() || g.trajectories.back().sequence != id.sequence ||
            g.trajectories.back().split != split)
          g.trajectories.push_back({id.sequence, split, {}});
        try {
          Rigid3 world_from_cam = scene.load_world_from_cam(id);
          g.trajectories.back().positions.push_back(world_from_cam.translation.cast<float>());
          if (split == Split::kTrain) up_sum -= world_from_cam.rotation.col(1);
        } catch (const Error&) {
          // A broken pose file: the trajectory just skips the frame (the browser reports it when opened).
        }
      }
    }
    if (up_sum.norm() > 1e-9) g.up = up_sum.normalized().cast<float>();

    // The cloud: the engine's scene_point_cloud (what `scr export cloud` writes for the same options).
    SceneCloud cloud = scene_point_cloud(
        scene, options.cloud,
        [&](const SceneCloud& partial) {
          if (!progress) return;
          SceneGeometry p = g;  // the trajectories so far, with the partial cloud
          p.xyz = partial.points.xyz;
          p.rgb = partial.points.rgb;
          p.frames_used = partial.frames_used;
          p.frames_skipped = partial.frames_skipped;
          p.frames_total = partial.frames_total;
          p.bounds = quantile_bounds(p.xyz);
          progress(p);
        },
        should_stop);
    g.frames_used = cloud.frames_used;
    g.frames_skipped = cloud.frames_skipped;
    g.frames_total = cloud.frames_total;
    g.xyz = std::move(cloud.points.xyz);
    g.rgb = std::move(cloud.points.rgb);
    if (!cloud.complete) return g;
    if (g.frames_used == 0) g.error = scene_dir.string() + ": no training frame could be read";
    g.bounds = quantile_bounds(g.xyz);
    g.complete = true;
  } catch (const std::exception& e) {
    g.error = e.what();
  }
  return g;
}

}  // namespace scr::ui
