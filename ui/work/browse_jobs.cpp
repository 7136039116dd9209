#include "work/browse_jobs.h"

#include <chrono>

#include <opencv2/imgproc.hpp>

#include "data/image_io.h"

#include "reloc/relocalizer.h"
#include "solver/correspondences.h"
#include "solver/solver.h"
#include "vis/image_vis.h"

namespace scr::ui {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

Scene& scene_for(std::optional<Scene>& scene, const fs::path& dir, const SceneOptions& options) {
  if (!scene || scene->dir() != dir || scene->options().width != options.width ||
      scene->options().height != options.height)
    scene = Scene::open(dir, options);
  return *scene;
}

}  // namespace

LoadedFrame load_frame(std::optional<Scene>& scene, const FrameRequest& request) {
  LoadedFrame out;
  out.id = request.id;
  auto t0 = Clock::now();
  try {
    Scene& s = scene_for(scene, request.scene_dir, request.options);
    out.frame = s.load(request.id);
    out.depth_m = depth_from_coords(out.frame->coords, out.frame->world_from_cam);
  } catch (const std::exception& e) {
    out.frame.reset();
    out.error = e.what();
  }
  out.load_ms = ms_since(t0);
  return out;
}

PredictedFrame localize_coords(const cv::Mat& coords, const PinholeCamera& image_camera, uint64_t seed) {
  PredictedFrame out;
  out.coords = coords;
  out.image_camera = image_camera;
  try {
    auto t0 = Clock::now();
    PinholeCamera coords_camera = image_camera.scaled_to(coords.cols, coords.rows);
    std::vector<Correspondence> c = grid_correspondences(coords, coords_camera, image_camera, GridOptions{});
    SolverResult r = solve_pose(c, image_camera, SolverOptions{}, seed);
    out.solver_ms = ms_since(t0);
    out.pose_found = r.success;
    out.world_from_cam = r.world_from_cam;
    out.inliers = r.inlier_count;
    out.correspondences = r.usable_correspondences;
    out.solver_status = r.success ? "ok" : r.reason;
  } catch (const std::exception& e) {
    out.error = e.what();
  }
  return out;
}

PredictedFrame predict_frame(std::optional<Scene>& scene, const PredictRequest& request) {
  PredictedFrame out;
  out.id = request.id;
  try {
    if (!request.model || request.model->empty()) throw Error("no model loaded");
    Scene& s = scene_for(scene, request.scene_dir, request.options);
    Frame f = s.load(request.id);
    PinholeCamera camera = f.camera;
    LocalizeResult r = localize_image(*request.model, f.color, camera, SolverOptions{}, GridOptions{}, request.seed,
                                      frame_key(request.id));
    out.coords = r.coords;
    out.image_camera = camera;
    out.pose_found = r.solver.success;
    out.world_from_cam = r.solver.world_from_cam;
    out.inliers = r.solver.inlier_count;
    out.correspondences = r.solver.usable_correspondences;
    out.solver_status = r.solver.success ? "ok" : r.solver.reason;
    out.network_ms = r.network_ms;
    out.solver_ms = r.solver.timings.total_ms;
  } catch (const std::exception& e) {
    out.error = e.what();
  }
  return out;
}

LoadedModel load_model(const ModelRequest& request) {
  LoadedModel out;
  out.dir = request.dir;
  auto t0 = Clock::now();
  try {
    out.model = std::make_shared<const Model>(Model::load(request.dir, request.device));
  } catch (const std::exception& e) {
    out.error = e.what();
  }
  out.load_ms = ms_since(t0);
  return out;
}

std::vector<Thumbnail> load_thumbnails(const ThumbnailRequest& request, const std::function<bool()>& cancelled) {
  std::vector<Thumbnail> out;
  for (const auto& [id, path] : request.frames) {
    if (cancelled()) break;
    try {
      cv::Mat c = read_color_image(path);
      cv::Mat small;
      int h = std::max(1, c.rows * request.width / std::max(1, c.cols));
      cv::resize(c, small, cv::Size(request.width, h), 0, 0, cv::INTER_AREA);
      out.push_back({id, small});
    } catch (const std::exception&) {
      // A broken colour file: no thumbnail (the frame view says what is wrong when it is opened).
    }
  }
  return out;
}

}  // namespace scr::ui
