// scr-studio's composition: it owns the background workers (scene geometry, frame loading, prediction,
// model loading, thumbnails) and the training session, drains their results once a frame on the GUI thread,
// uploads textures and buffers, and hands each panel the plain data it draws. The panels themselves live in
// ui/; this file only wires them to the engine.
#pragma once

#include <chrono>
#include <future>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "app_shell.h"
#include "browse_jobs.h"
#include "images_panel.h"
#include "latest_worker.h"
#include "layout.h"
#include "scene_browser.h"
#include "scene_geometry.h"
#include "status_bar.h"
#include "train/training_session.h"
#include "training_panel.h"
#include "view3d_panel.h"

namespace scr::studio {

struct StudioOptions {
  std::string scene_dir;          // --scene
  std::string model_dir;          // --model
  std::string panel = "all";      // --panel: what the window shows (all | scene | images | 3d | training)
  bool screenshot = false;        // a screenshot or bench run: no ini file, wait for everything
  bool train = false;             // --train: start training at once
  fs::path train_config;          // --train-config F.json, merged into the cpu preset
  int train_steps = 0;            // --train-steps N (max_steps)
  fs::path train_out;             // --train-out DIR (default: <cache>/studio/<scene>-model)
  int64_t point_budget = 300000;  // --points N
  std::string device = "auto";    // --device for models
  fs::path recent_file;           // default: $XDG_CONFIG_HOME/scr/recent.json
};

struct GeometryRequest {
  fs::path dir;
  SceneOptions options;
  ui::GeometryOptions geometry;
};

class StudioApp {
 public:
  explicit StudioApp(StudioOptions options);
  ~StudioApp();

  // One GUI frame: take what the workers published, upload it, draw every panel.
  void frame(const ui::FrameTiming& timing);
  // Everything asked for has arrived (scene, point cloud, frame, prediction, thumbnails; with --train the
  // run has ended and its last snapshot is shown). Screenshot runs wait for this.
  // (As of the current frame's start, i.e. what the frame draws.)
  bool ready() const { return ready_; }
  std::string waiting_for() const;
  // Something moves without input (the 3D view refining, frames playing): keep the full frame rate.
  bool animating() const { return !renderer_.complete() || browser_.playing; }

  // For the bench.
  ui::View3DState& view3d_state() { return view3d_; }
  const ui::TrainingHistory& training_history() const { return history_; }
  bool training_running() const { return session_ && session_->running(); }
  void start_training();
  TrainOptions& training_options() { return training_state_.options; }  // the training panel's copy
  void stop_training();
  size_t cloud_points() const { return renderer_.point_count(ui::PointSlot::kCloud); }
  bool cloud_image_complete() const { return renderer_.complete(); }

 private:
  bool compute_ready() const;
  void notify(const std::string& text, bool error);
  void open_scene(const std::string& dir);
  void on_frame_selected();
  void take_worker_results();
  void drain_training();
  void show_frame(std::shared_ptr<const ui::LoadedFrame> f);
  void show_prediction(std::shared_ptr<const ui::PredictedFrame> p, const std::string& label);
  void refresh_coordinate_images();
  void refresh_frame_points();
  void refresh_lines();
  void request_thumbnails();
  void copy_checkpoint(const std::string& to);
  ui::Bounds3 coordinate_bounds() const;
  bool use_snapshot_prediction() const;
  void draw_panels();

  StudioOptions options_;
  std::vector<std::string> recent_;
  // Scene (listing only: cheap, on the GUI thread) and what the browser shows.
  std::optional<Scene> scene_;
  ui::SceneSummary summary_;
  std::string open_error_;
  ui::SceneBrowserState browser_;
  // Workers; each reads the scene through its own Scene object.
  ui::SnapshotSlot<ui::SceneGeometry> geometry_partial_;
  ui::LatestWorker<GeometryRequest, ui::SceneGeometry> geometry_worker_;
  ui::LatestWorker<ui::FrameRequest, ui::LoadedFrame> frame_worker_;
  ui::LatestWorker<ui::PredictRequest, ui::PredictedFrame> predict_worker_;
  ui::LatestWorker<std::shared_ptr<const TrainSnapshot>, ui::PredictedFrame> snapshot_worker_;
  ui::LatestWorker<ui::ModelRequest, ui::LoadedModel> model_worker_;
  ui::LatestWorker<ui::ThumbnailRequest, std::vector<ui::Thumbnail>> thumb_worker_;
  uint64_t geometry_version_ = 0, partial_version_ = 0, frame_version_ = 0, predict_version_ = 0,
           snapshot_pose_version_ = 0, model_version_ = 0, thumb_version_ = 0, session_snapshot_step_ = -1;
  bool geometry_requested_ = false;
  // What is on screen.
  std::shared_ptr<const ui::SceneGeometry> geometry_;
  std::shared_ptr<const ui::LoadedFrame> frame_;
  std::optional<FrameId> requested_frame_;
  std::shared_ptr<const ui::PredictedFrame> prediction_;  // the one shown (model or snapshot)
  std::string prediction_label_;
  bool prediction_from_snapshot_ = false;
  std::optional<FrameId> requested_prediction_;
  cv::Mat error_m_;
  ui::GlTexture color_tex_, depth_tex_, gt_tex_, pred_tex_, error_tex_;
  float depth_lo_ = 0, depth_hi_ = 1;
  ui::ImagesPanelState images_state_;
  std::map<std::string, std::unique_ptr<ui::GlTexture>> thumbnails_;
  std::vector<FrameId> filmstrip_ids_;
  bool thumbs_requested_ = false;
  ui::View3DRenderer renderer_;
  ui::View3DState view3d_;
  // Model and training.
  std::shared_ptr<const Model> model_;
  fs::path model_dir_;
  std::string model_error_;
  bool model_requested_ = false;
  std::unique_ptr<TrainingSession> session_;
  ui::TrainingHistory history_;
  ui::TrainingPanelState training_state_;
  std::shared_ptr<const TrainSnapshot> snapshot_;
  std::chrono::steady_clock::time_point last_snapshot_request_;
  bool browsed_since_training_ = false;
  bool training_started_ = false;
  std::string training_device_;
  std::string notice_;  // the last notice for the status bar and the training panel
  bool notice_error_ = false;
  std::future<std::string> copy_job_;
  // Timing for the status bar.
  double frame_ms_avg_ = 0;
  long frames_ = 0;
  int play_wait_ = 0;
  bool cuda_ = false;
  bool ready_ = false;
};

}  // namespace scr::studio
