// The work the Studio does off the GUI thread while browsing, as plain functions from a request to a result
// (ui/work/latest_worker.h runs them): load one frame with its ground truth, predict a frame with a loaded model
// and localise it, estimate the pose from a training snapshot's prediction, load a model folder. Each
// returns its error as text instead of throwing, so a broken frame is a message, never a crash.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "data/scene.h"
#include "net/model.h"

namespace scr::ui {

struct FrameRequest {
  fs::path scene_dir;
  SceneOptions options;
  FrameId id;
};

struct LoadedFrame {
  FrameId id;
  std::optional<Frame> frame;  // colour, ground-truth coordinates, mask, camera, pose
  cv::Mat depth_m;             // CV_32FC1 depth of each pixel's coordinate, NaN invalid
  std::string error;           // why the frame could not be read
  double load_ms = 0;
};

// Reads one frame through `scene` (opened by the caller's worker and reused while the folder is the same).
LoadedFrame load_frame(std::optional<Scene>& scene, const FrameRequest& request);

struct PredictRequest {
  std::shared_ptr<const Model> model;
  fs::path scene_dir;
  SceneOptions options;
  FrameId id;
  uint64_t seed = 1;
};

struct PredictedFrame {
  FrameId id;
  int64_t step = -1;     // training step of a snapshot; -1 for a loaded model
  cv::Mat coords;        // CV_32FC3 p_world at the network's resolution
  cv::Mat ground_truth;  // the snapshot's ground truth (empty for a loaded model: the frame's is used)
  bool pose_found = false;
  Rigid3 world_from_cam;       // the estimate (valid if pose_found)
  PinholeCamera image_camera;  // the colour camera the pose refers to
  int inliers = 0;
  int correspondences = 0;  // those the solver could use: with inliers, the pose's verdict (pose_confidence)
  std::string solver_status;
  double network_ms = 0, solver_ms = 0;
  std::string error;
};

// Network + solver on the frame's full-resolution colour image (engine/reloc localize_image).
PredictedFrame predict_frame(std::optional<Scene>& scene, const PredictRequest& request);

// The solver (the paper's grid, RANSAC, refinement) on an already predicted coordinate image whose pixels
// cover `image_camera`'s image (a training snapshot).
PredictedFrame localize_coords(const cv::Mat& coords, const PinholeCamera& image_camera, uint64_t seed);

struct ModelRequest {
  fs::path dir;
  std::string device = "auto";
};
struct LoadedModel {
  fs::path dir;
  std::shared_ptr<const Model> model;
  std::string error;
  double load_ms = 0;
};
LoadedModel load_model(const ModelRequest& request);

// Filmstrip thumbnails: colour files read and shrunk to `width` px (unreadable ones are skipped).
struct ThumbnailRequest {
  std::vector<std::pair<FrameId, fs::path>> frames;
  int width = 96;
};
struct Thumbnail {
  FrameId id;
  cv::Mat color;  // CV_8UC3
};
std::vector<Thumbnail> load_thumbnails(const ThumbnailRequest& request, const std::function<bool()>& cancelled);

}  // namespace scr::ui
