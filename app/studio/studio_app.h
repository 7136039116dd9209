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
#include "augment_lab.h"
#include "augment_panel.h"
#include "browse_jobs.h"
#include "images_panel.h"
#include "inspector_panel.h"
#include "latest_worker.h"
#include "layout.h"
#include "live_panel.h"
#include "live_session.h"
#include "ransac_panel.h"
#include "scene_browser.h"
#include "scene_geometry.h"
#include "status_bar.h"
#include "tool_jobs.h"
#include "train/training_session.h"
#include "training_panel.h"
#include "view3d_panel.h"

namespace scr::studio {

using Clock = std::chrono::steady_clock;

struct StudioOptions {
  std::string scene_dir;          // --scene
  std::string model_dir;          // --model
  ui::PanelChoice panel;          // --panel: what the window shows (all | scene | images | 3d | a tool)
  bool screenshot = false;        // a screenshot or bench run: no ini file, wait for everything
  bool train = false;             // --train: start training at once
  fs::path train_config;          // --train-config F.json, merged into the cpu preset
  int train_steps = 0;            // --train-steps N (max_steps)
  fs::path train_out;             // --train-out DIR (default: <cache>/studio/<scene>-model)
  int64_t point_budget = 300000;  // --points N
  std::string device = "auto";    // --device for models
  fs::path recent_file;           // default: $XDG_CONFIG_HOME/scr/recent.json
  // Studio II: start-up state of the tools (the screenshot tests set it; the user sets it in the panels).
  ui::Tool tool = ui::Tool::kTraining;  // --tool: the Tools window's tab in the full layout (--panel TOOL implies it)
  std::string frame;                    // --frame ID: browse this frame first
  // --aug KEY=VALUE, in order: applied over the training tab's ranges (the cpu preset's, or --train-config's),
  // which the augmentation lab starts from, so "Use for training" keeps what they do not change (the
  // sliders' ticks mark the paper's values).
  std::vector<std::string> aug_settings;
  uint64_t aug_seed = 1;        // --aug-seed
  int aug_count = 8;            // --aug-count
  int aug_mode = 0;             // --aug-mode mix|2d|3d
  bool aug_mask = false;        // --aug-mask
  fs::path aug_save;            // --aug-save F: press "Save" with F once the lab is shown
  bool aug_use = false;         // --aug-use: press "Use for training" at start
  SolverOptions solver;         // --solver KEY=VALUE: the RANSAC player's (and inspector's, live's) options
  uint64_t solver_seed = 1;     // --solver seed=N
  ui::CoordinateSource source;  // --oracle NOISE_PX[,OUTLIERS]: ground truth instead of the model
  int ransac_step = -1;         // --ransac-step N (-1: the first)
  bool evaluate = false;        // --evaluate: evaluate the test split at once
  int inspect_row = -1;         // --inspect-row N: sort worst first, open row N
  fs::path export_figures;      // --export-figures DIR: write Figure 3/4 once evaluated
  std::string live;             // --live fast|realtime: play the live localisation at once
  std::string live_sequence;    // --live-sequence NAME (default the first test sequence)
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
  bool animating() const {
    return !renderer_.complete() || browser_.playing || ransac_state_.playing || (live_ && live_->running());
  }

  // For the bench.
  ui::View3DState& view3d_state() { return view3d_; }
  const ui::TrainingHistory& training_history() const { return history_; }
  bool training_running() const { return session_ && session_->running(); }
  void start_training();
  TrainOptions& training_options() { return training_state_.options; }  // the training panel's copy
  void stop_training();
  size_t cloud_points() const { return renderer_.point_count(ui::PointSlot::kCloud); }
  bool cloud_image_complete() const { return renderer_.complete(); }

  // What the panels show (frame, the tools' state, where the overlays were drawn), for --state-json.
  Json state_json() const;
  // Lines for stdout at exit (the live localisation's frame rate after --live).
  std::string exit_report() const;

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

  // Studio II tools (studio_tools.cpp).
  bool tool_shown(ui::Tool tool) const;
  bool view3d_shown() const;
  void init_tools();
  void reset_tools();  // a new scene: the tools' results belong to the old one
  void on_tool_frame_changed();
  void update_tools();  // requests what the shown tools need, starts what the flags asked for
  void take_tool_results();
  void upload_augment_tiles();
  void request_augment_preview();
  void request_ransac();
  void start_evaluation();
  void open_inspector_row(int row);
  void start_live(int start);
  void drain_live();
  void add_tool_lines(ui::LineSet& lines, float depth) const;
  bool tools_ready() const;
  std::string tools_waiting_for() const;
  void draw_tool(ui::Tool tool);
  void draw_training_tool();
  void draw_augment_tool();
  void draw_ransac_tool();
  void draw_inspector_tool();
  void draw_live_tool();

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
  cv::Mat error_m_;           // per-pixel coordinate error of the prediction shown, metres
  cv::Mat prediction_truth_;  // the ground truth at the prediction's size (what error_m_ compares against)
  double median_error_m_ = 0;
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
  double last_dt_s_ = 0;

  // Studio II tools.
  ui::Tool active_tool_ = ui::Tool::kTraining;
  ui::CoordinateSource source_;
  // Augmentation lab.
  ui::AugmentLabState aug_state_;
  ui::LatestWorker<ui::AugmentPreviewRequest, ui::AugmentPreview> aug_worker_;
  uint64_t aug_version_ = 0, aug_request_id_ = 0;
  bool aug_dirty_ = true;
  std::shared_ptr<const ui::AugmentPreview> aug_preview_;
  std::vector<std::unique_ptr<ui::GlTexture>> aug_color_tex_, aug_coords_tex_;
  std::vector<ui::AugmentTileRects> aug_drawn_;
  std::string aug_notice_;
  bool aug_saved_ = false;
  // RANSAC player.
  ui::RansacPlayerState ransac_state_;
  ui::LatestWorker<ui::RansacRequest, ui::RansacRun> ransac_worker_;
  uint64_t ransac_version_ = 0, ransac_request_id_ = 0;
  bool ransac_dirty_ = true, ransac_step_applied_ = false;
  std::shared_ptr<const ui::RansacRun> ransac_run_;
  std::string ransac_source_;  // the source label of the last request
  // Results of requests up to these ids belong to a scene closed since (reset_tools) and are dropped.
  uint64_t aug_floor_ = 0, ransac_floor_ = 0, eval_floor_ = 0;
  ui::GlTexture ransac_tex_;
  ui::RansacDrawn ransac_drawn_;
  // Failure inspector.
  ui::InspectorState inspector_state_;
  ui::LatestWorker<ui::EvaluationRequest, ui::InspectorRun> eval_worker_;
  std::shared_ptr<ui::JobProgress> eval_progress_;
  uint64_t eval_version_ = 0, eval_request_id_ = 0;
  bool eval_started_ = false, inspect_row_done_ = false, export_done_ = false;
  std::shared_ptr<const ui::InspectorRun> eval_run_;
  std::vector<ui::InspectorRow> inspector_rows_;
  ui::GlTexture fig_translation_, fig_rotation_, fig_coordinates_;
  ui::InspectorDrawn inspector_drawn_;
  std::string inspector_notice_;
  // Live localisation.
  ui::LivePanelState live_state_;
  std::unique_ptr<ui::LiveSession> live_;
  std::vector<std::optional<ui::LiveFrame>> live_results_;
  std::vector<std::string> test_sequences_;
  int live_frame_count_ = 0;
  std::string live_error_;
  ui::GlTexture live_tex_;
  int live_tex_position_ = -1;
  bool live_started_ = false;
  bool live_done_ = false;  // the session ended and all its results were taken
  Clock::time_point live_lines_at_{};
};

}  // namespace scr::studio
