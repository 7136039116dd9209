// scr-studio's composition: the shared context (studio_context.h), one unit per tool (tools/), and what the
// tools share on screen - the scene browser, the images panel, the 3D view - with their workers (scene
// geometry, frame loading, prediction, model loading, thumbnails). Once a GUI frame it takes what the workers
// published, uploads textures and buffers, lets each tool update, and draws every panel. The panels
// themselves live in ui/; this file only wires them to the engine.
#pragma once

#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "panels/app_shell.h"
#include "panels/images_panel.h"
#include "panels/plot.h"
#include "panels/view3d_panel.h"
#include "studio_context.h"
#include "tools/studio_tool.h"
#include "tools/training_tool.h"
#include "vis/folder_listing.h"
#include "vis/recent_scenes.h"
#include "vis/scene_geometry.h"
#include "work/browse_jobs.h"
#include "work/latest_worker.h"

namespace scr::studio {

struct GeometryRequest {
  fs::path dir;
  SceneOptions options;
  ui::GeometryOptions geometry;
};

class StudioApp final : private StudioHost {
 public:
  explicit StudioApp(StudioOptions options);
  ~StudioApp() override;

  // One GUI frame: take what the workers published, upload it, let the tools update, draw every panel.
  void frame(const ui::FrameTiming& timing);
  // Everything asked for has arrived (scene, point cloud, frame, prediction, thumbnails, each tool's part;
  // with --train the run has ended and its last snapshot is shown). Screenshot runs wait for this.
  // (As of the current frame's start, i.e. what the frame draws.)
  bool ready() const { return ready_; }
  std::string waiting_for() const;
  // Something moves without input (the 3D view refining, frames playing, a tool's animation): full frame rate.
  bool animating() const;

  // For the bench.
  ui::View3DState& view3d_state() { return view3d_; }
  const ui::TrainingHistory& training_history() const { return training_->history(); }
  bool training_running() const { return training_->running(); }
  void start_training() { training_->start_training(); }
  TrainOptions& training_options() { return ctx_.train_options; }  // the training tab's copy
  void stop_training() { training_->stop_training(); }
  size_t cloud_points() const { return renderer_.point_count(ui::PointSlot::kCloud); }
  bool cloud_image_complete() const { return renderer_.complete(); }

  // The window it draws in: folders dropped on it open (handle_drop), Ctrl+S and the plots' "save PNG" write
  // its pixels. Without a window (none attached) those captures are refused with a notice.
  void attach(ui::AppShell& shell);
  // Dropped paths: a scene folder opens, a model folder loads (a file stands for its folder); another folder
  // opens the folder picker there. Taken at the start of the next frame.
  void handle_drop(const std::vector<std::string>& paths);
  // Opens the folder picker for a scene or a model (kScene / kModel) at `start` (File > Open ..., Ctrl+O).
  void open_picker(ui::FolderKind purpose, const fs::path& start);
  // An action for the picker, applied as its widgets' are in the next frame it is drawn (the input script).
  void post_picker_action(const ui::PickerAction& action) { scripted_picker_.push_back(action); }
  bool picker_open() const { return picker_.open; }
  // Where screenshots and saved plots go (--output-dir, default <cache>/studio/output).
  fs::path output_dir() const;
  // The window closes after this frame (File > Quit).
  bool quit_requested() const { return quit_; }

  // What the panels show (frame, each tool's state, where the overlays were drawn), for --state-json.
  Json state_json() const;
  // Lines for stdout at exit (the live localisation's frame rate after --live).
  std::string exit_report() const;

 private:
  // StudioHost: what the tools ask of the app.
  void browse_to(const FrameId& id, bool by_user) override;
  void refresh_lines() override;
  void load_model(const fs::path& dir) override;

  bool compute_ready() const;
  void open_scene(const std::string& dir);
  void on_frame_selected();
  void take_worker_results();
  void take_geometry();
  void take_model();
  void show_frame(std::shared_ptr<const ui::LoadedFrame> f);
  void show_prediction(std::shared_ptr<const ui::PredictedFrame> p, const std::string& label);
  void predict_browsed_frame();
  void refresh_coordinate_images();
  void refresh_frame_points();
  // "export PLY": the scene's cloud as shown, the browsed frame's ground-truth points and the model's predicted
  // points of that frame (every valid pixel), as binary PLY files in `dir`; returns the files written.
  std::vector<fs::path> export_ply(const fs::path& dir);
  std::string export_ply_note() const;      // what export_ply writes now
  void export_ply_to(const fs::path& dir);  // export_ply, its outcome (or error) as the notice
  void request_thumbnails();
  ui::Bounds3 coordinate_bounds() const;
  bool use_snapshot_prediction() const;
  bool view3d_shown() const;
  void draw_panels();
  void draw_scene_panel(const ui::PanelRect& rect, bool fixed, int flags);
  void draw_images_panel(const ui::PanelRect& rect, bool fixed, int flags);
  void draw_view3d(const ui::PanelRect& rect, bool fixed, int flags);
  void draw_tools(const ui::PanelRect& rect, bool fixed, int flags);
  void draw_status();
  void draw_menu_and_picker();
  void handle_shortcuts();
  void take_drops();
  void take_plot_saves();
  void save_screenshot();
  void step_frame(int delta);
  fs::path picker_start(ui::FolderKind purpose) const;
  fs::path free_output_path(const std::string& stem, const std::string& ext) const;
  void write_desktop_state(Json& j) const;

  StudioContext ctx_;
  std::vector<std::unique_ptr<StudioTool>> tools_;  // one per ui::tool_list() entry, in its order
  TrainingTool* training_ = nullptr;                // tools_'s training unit (the snapshots, the bench)
  ui::RecentItems recent_;                          // scenes and models, newest first
  std::string open_error_;

  // The desktop: the window, the folder picker, dropped paths waiting, what was saved.
  ui::AppShell* shell_ = nullptr;
  ui::FolderPickerState picker_;
  std::vector<ui::PickerAction> scripted_picker_;
  std::vector<std::string> dropped_;
  std::vector<std::string> saved_;  // files written by Ctrl+S and the plots' menus, in order
  bool quit_ = false;
  struct UiMeasure {  // as drawn in the last frame (--state-json)
    float font_px = 0, frame_height = 0, menu_bar_height = 0;
  } ui_measure_;
  std::vector<ui::PlotRecord> plots_;  // the plots drawn in the last frame

  // Workers; each reads the scene through its own Scene object.
  ui::SnapshotSlot<ui::SceneGeometry> geometry_partial_;
  ui::LatestWorker<GeometryRequest, ui::SceneGeometry> geometry_worker_;
  ui::LatestWorker<ui::FrameRequest, ui::LoadedFrame> frame_worker_;
  ui::LatestWorker<ui::PredictRequest, ui::PredictedFrame> predict_worker_;
  ui::LatestWorker<ui::ModelRequest, ui::LoadedModel> model_worker_;
  ui::LatestWorker<ui::ThumbnailRequest, std::vector<ui::Thumbnail>> thumb_worker_;
  struct Versions {  // of the workers' results taken so far
    uint64_t geometry = 0, partial = 0, frame = 0, predict = 0, model = 0, thumbs = 0;
  } versions_;

  // What the scene browser, the images panel and the 3D view show.
  std::shared_ptr<const ui::SceneGeometry> geometry_;
  struct ShownPrediction {
    std::shared_ptr<const ui::PredictedFrame> frame;  // the model's or the training snapshot's
    std::string label;
    bool from_snapshot = false;
    std::optional<FrameId> requested;  // the model's prediction asked for
    cv::Mat error_m;                   // per-pixel coordinate error, metres
    cv::Mat truth;                     // the ground truth at the prediction's size (what error_m compares against)
    double median_error_m = 0;
  } prediction_;
  struct FrameTextures {
    ui::GlTexture color, depth, ground_truth, predicted, error;
    float depth_lo = 0, depth_hi = 1;  // the depth colour map's range, metres
  } tex_;
  ui::ImagesPanelState images_state_;
  std::map<std::string, std::unique_ptr<ui::GlTexture>> thumbnails_;
  std::vector<FrameId> filmstrip_ids_;
  ui::View3DRenderer renderer_;
  ui::View3DState view3d_;

  // Timing for the status bar, frame playing.
  double frame_ms_avg_ = 0;
  long frames_ = 0;
  int play_wait_ = 0;
  bool cuda_ = false;
  bool ready_ = false;
  bool ply_exported_ = false;  // --export-ply done
  std::string export_outcome_;
};

}  // namespace scr::studio
