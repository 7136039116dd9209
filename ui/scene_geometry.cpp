#include "scene_geometry.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.h"
#include "core/rng.h"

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

    const auto& all = scene.frames(Split::kTrain);
    std::vector<FrameId> ids;
    const size_t take = std::min<size_t>(all.size(), static_cast<size_t>(std::max(1, options.max_frames)));
    for (size_t k = 0; k < take; ++k) ids.push_back(all[take > 1 ? k * (all.size() - 1) / (take - 1) : 0]);
    g.frames_total = static_cast<int>(ids.size());
    const int64_t per_frame =
        ids.empty() ? 0
                    : (options.point_budget + static_cast<int64_t>(ids.size()) - 1) / static_cast<int64_t>(ids.size());
    g.xyz.reserve(static_cast<size_t>(options.point_budget) * 3);
    g.rgb.reserve(static_cast<size_t>(options.point_budget) * 3);
    size_t next_report = std::max<size_t>(1, ids.size() / 10);
    std::vector<int> valid;
    for (size_t k = 0; k < ids.size(); ++k) {
      if (should_stop && should_stop()) return g;
      std::optional<Frame> f = scene.load_or_skip(ids[k]);
      if (!f) {
        ++g.frames_skipped;
        continue;
      }
      ++g.frames_used;
      valid.clear();
      const int w = f->coords.cols;
      for (int v = 0; v < f->coords.rows; ++v) {
        const uint8_t* m = f->mask.ptr<uint8_t>(v);
        for (int u = 0; u < w; ++u)
          if (m[u]) valid.push_back(v * w + u);
      }
      // A seeded partial Fisher-Yates shuffle picks `per_frame` of the valid pixels.
      Rng rng(Rng::derive(options.seed, k));
      const size_t want = std::min<size_t>(valid.size(), static_cast<size_t>(per_frame));
      for (size_t i = 0; i < want; ++i) std::swap(valid[i], valid[i + rng.below(valid.size() - i)]);
      for (size_t i = 0; i < want && g.point_count() < static_cast<size_t>(options.point_budget); ++i) {
        int v = valid[i] / w, u = valid[i] % w;
        const cv::Vec3f& p = f->coords.at<cv::Vec3f>(v, u);
        const cv::Vec3b& c = f->color.at<cv::Vec3b>(v, u);
        g.xyz.insert(g.xyz.end(), {p[0], p[1], p[2]});
        g.rgb.insert(g.rgb.end(), {c[0], c[1], c[2]});
      }
      if (progress && (k + 1) % next_report == 0 && k + 1 < ids.size()) {
        g.bounds = quantile_bounds(g.xyz);
        progress(g);
      }
    }
    if (g.frames_used == 0) g.error = scene_dir.string() + ": no training frame could be read";
    // Random order (seeded), so that any prefix is an even subsample: the renderer draws the cloud in chunks.
    Rng order(Rng::derive(options.seed, 0x5C0DE));
    for (size_t i = g.point_count(); i > 1; --i) {
      size_t j = order.below(i);
      for (int c = 0; c < 3; ++c) {
        std::swap(g.xyz[3 * (i - 1) + c], g.xyz[3 * j + c]);
        std::swap(g.rgb[3 * (i - 1) + c], g.rgb[3 * j + c]);
      }
    }
    g.bounds = quantile_bounds(g.xyz);
    g.complete = true;
  } catch (const std::exception& e) {
    g.error = e.what();
  }
  return g;
}

}  // namespace scr::ui
