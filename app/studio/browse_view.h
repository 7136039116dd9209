// The browse view: what the scene browser, the images panel and the 3D view show of the open scene and the
// browsed frame, beside the five tools (tools/). It owns the workers that make it (the scene's point cloud and
// trajectories, the browsed frame, the model's prediction of it, the filmstrip's thumbnails), what they
// published last, the textures and the 3D view's renderer. It reads the shared StudioContext (scene, model,
// options) and writes the frame on screen into it (ctx.frame, ctx.requested_frame, ctx.coordinate_bounds);
// the tools hear of a new frame or box through their hooks. The panels themselves live in ui/panels.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "panels/images_panel.h"
#include "panels/scene_browser.h"
#include "panels/view3d_panel.h"
#include "studio_context.h"
#include "tools/studio_tool.h"
#include "tools/training_tool.h"
#include "vis/scene_geometry.h"
#include "work/browse_jobs.h"
#include "work/latest_worker.h"

namespace scr::studio {

struct GeometryRequest {
  fs::path dir;
  SceneOptions options;
  ui::GeometryOptions geometry;
};

class BrowseView {
 public:
  // `tools` (with `training` among them) hear of each new frame and box, and add their lines to the 3D view.
  BrowseView(StudioContext& ctx, const std::vector<std::unique_ptr<StudioTool>>& tools, TrainingTool& training);
  BrowseView(const BrowseView&) = delete;
  BrowseView& operator=(const BrowseView&) = delete;

  // A new scene is open (ctx.scene, ctx.summary, ctx.browser): drops what belongs to the old one, asks for the
  // new one's cloud and its first frame.
  void on_scene_opened();
  // --frame: browse that frame first (once, after --scene opened).
  void browse_start_frame();
  // The browser's selection changed (ctx.browser): load that frame, its prediction and the filmstrip.
  void on_frame_selected();
  // A model arrived (ctx.model): its prediction of the browsed frame.
  void on_model_loaded();

  // Once a GUI frame, before the tools' update: what the workers and the training snapshots published.
  void take_results();
  // After the tools' update: back to the model's prediction once training has ended (`was_snapshot`: the
  // snapshots were shown at the frame's start), and the next frame while playing.
  void advance(bool was_snapshot);
  // --export-ply: presses "export PLY" once, the first time it is called; false when there is nothing to press.
  bool press_start_export();

  // The training snapshots, not the model, predict the browsed frame (training runs, or ran with no model).
  bool use_snapshot_prediction() const;
  // The browse view's part of StudioApp::ready(): its cloud, frame, thumbnails, 3D view and prediction.
  bool ready() const;
  std::string waiting_for() const;  // " point-cloud", " frame"
  bool animating() const;           // the 3D view refining, frames playing

  // Rebuilds the 3D view's lines: trajectories, the frame's frustums, the tools' lines, axes.
  void refresh_lines();
  void step_frame(int delta);  // the previous / next frame of the browsed sequence (arrow keys)
  void toggle_play();          // space

  // The panels. The scene browser's open and browse actions are the app's (it opens scenes and the picker).
  ui::SceneBrowserAction draw_scene_panel(const ui::PanelRect& rect, bool fixed, int flags,
                                          const std::vector<std::string>& recent_scenes, const std::string& open_error);
  void draw_images_panel(const ui::PanelRect& rect, bool fixed, int flags);
  void draw_view3d(const ui::PanelRect& rect, bool fixed, int flags);

  void write_state(Json& j) const;  // frame, frame_size, images_panel, export_ply (--state-json)

  // For the bench.
  ui::View3DState& view3d_state() { return view3d_; }
  size_t cloud_points() const { return renderer_.point_count(ui::PointSlot::kCloud); }
  bool cloud_image_complete() const { return renderer_.complete(); }

 private:
  void take_geometry();
  void show_frame(std::shared_ptr<const ui::LoadedFrame> f);
  void show_prediction(std::shared_ptr<const ui::PredictedFrame> p, const std::string& label);
  void predict_browsed_frame();
  void refresh_coordinate_images();
  void refresh_frame_points();
  void request_thumbnails();
  ui::Bounds3 coordinate_bounds() const;
  bool view3d_shown() const;
  // "export PLY": the scene's cloud as shown, the browsed frame's ground-truth points and the model's predicted
  // points of that frame (every valid pixel), as binary PLY files in `dir`; returns the files written.
  std::vector<fs::path> export_ply(const fs::path& dir);
  std::string export_ply_note() const;      // what export_ply writes now
  void export_ply_to(const fs::path& dir);  // export_ply, its outcome (or error) as the notice

  StudioContext& ctx_;
  const std::vector<std::unique_ptr<StudioTool>>& tools_;
  TrainingTool& training_;

  // Workers; each reads the scene through its own Scene object.
  ui::SnapshotSlot<ui::SceneGeometry> geometry_partial_;
  ui::LatestWorker<GeometryRequest, ui::SceneGeometry> geometry_worker_;
  ui::LatestWorker<ui::FrameRequest, ui::LoadedFrame> frame_worker_;
  ui::LatestWorker<ui::PredictRequest, ui::PredictedFrame> predict_worker_;
  ui::LatestWorker<ui::ThumbnailRequest, std::vector<ui::Thumbnail>> thumb_worker_;
  struct Versions {  // of the workers' results taken so far
    uint64_t geometry = 0, partial = 0, frame = 0, predict = 0, thumbs = 0;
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

  int play_wait_ = 0;          // GUI frames the shown frame has been up while playing
  bool ply_exported_ = false;  // --export-ply done
  std::string export_outcome_;
};

}  // namespace scr::studio
