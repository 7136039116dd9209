// scr-studio's composition: the shared context (studio_context.h), one unit per tool (tools/), the browse view
// that the tools share on screen (browse_view.h: the scene browser, the images panel, the 3D view and their
// workers), and the desktop (menu, folder picker, drops, shortcuts, saves; studio_desktop.cpp). Once a GUI
// frame it takes what the workers published, lets the browse view and each tool update, and draws every
// panel. The panels themselves live in ui/; this file only wires them to the engine.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "browse_view.h"
#include "panels/app_shell.h"
#include "panels/folder_picker.h"
#include "panels/plot.h"
#include "studio_context.h"
#include "tools/studio_tool.h"
#include "tools/training_tool.h"
#include "vis/folder_listing.h"
#include "vis/recent_scenes.h"
#include "work/browse_jobs.h"
#include "work/latest_worker.h"

namespace scr::studio {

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
  ui::View3DState& view3d_state() { return browse_->view3d_state(); }
  const ui::TrainingHistory& training_history() const { return training_->history(); }
  bool training_running() const { return training_->running(); }
  void start_training() { training_->start_training(); }
  TrainOptions& training_options() { return ctx_.train_options; }  // the training tab's copy
  void stop_training() { training_->stop_training(); }
  size_t cloud_points() const { return browse_->cloud_points(); }
  bool cloud_image_complete() const { return browse_->cloud_image_complete(); }

  // The window it draws in: folders dropped on it open (handle_drop), Ctrl+S and the plots' "save PNG" write
  // its pixels. Without a window (none attached) those captures are refused with a notice.
  void attach(ui::AppShell& shell);
  // Dropped paths: a scene folder opens, a model folder loads (a file stands for its folder); another folder
  // opens the folder picker there. Taken at the start of the next frame.
  void handle_drop(const std::vector<std::string>& paths);
  // Opens the folder picker for a scene or a model (kScene / kModel) at `start` (File > Open ..., Ctrl+O).
  void open_picker(ui::FolderKind purpose, const fs::path& start);
  // An action for the picker, applied as its widgets' are in the next frame it is drawn (the input script).
  void post_picker_action(const ui::PickerAction& action) { desktop_.scripted_picker.push_back(action); }
  bool picker_open() const { return desktop_.picker.open; }
  // Where screenshots and saved plots go (--output-dir, default <cache>/studio/output).
  fs::path output_dir() const;
  // The window closes after this frame (File > Quit).
  bool quit_requested() const { return desktop_.quit; }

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
  void take_model();
  void draw_panels();
  void draw_tools(const ui::PanelRect& rect, bool fixed, int flags);
  void draw_status();
  // The desktop (studio_desktop.cpp).
  void draw_menu_and_picker();
  void handle_shortcuts();
  void take_drops();
  void take_plot_saves();
  void save_screenshot();
  fs::path picker_start(ui::FolderKind purpose) const;
  fs::path free_output_path(const std::string& stem, const std::string& ext) const;
  void write_desktop_state(Json& j) const;

  StudioContext ctx_;
  std::vector<std::unique_ptr<StudioTool>> tools_;  // one per ui::tool_list() entry, in its order
  TrainingTool* training_ = nullptr;                // tools_'s training unit (the snapshots, the bench)
  std::unique_ptr<BrowseView> browse_;              // after the tools (it holds them), destroyed before them
  ui::RecentItems recent_;                          // scenes and models, newest first
  std::string open_error_;                          // the last scene that would not open

  // The model worker: --model, a dropped, picked or recent model folder, the training tab's loads.
  ui::LatestWorker<ui::ModelRequest, ui::LoadedModel> model_worker_;
  uint64_t model_version_ = 0;  // of its results taken so far

  // The desktop: the window, the folder picker, dropped paths waiting, what was saved.
  struct Desktop {
    ui::AppShell* shell = nullptr;
    ui::FolderPickerState picker;
    std::vector<ui::PickerAction> scripted_picker;
    std::vector<std::string> dropped;
    std::vector<std::string> saved;  // files written by Ctrl+S and the plots' menus, in order
    bool quit = false;
    float font_px = 0, frame_height = 0, menu_bar_height = 0;  // as drawn in the last frame (--state-json)
    std::vector<ui::PlotRecord> plots;                         // the plots drawn in the last frame
  } desktop_;

  // The status bar's timing and device, the tabs' first frame, readiness.
  double frame_ms_avg_ = 0;
  long frames_ = 0;
  bool cuda_ = false;
  bool ready_ = false;
};

}  // namespace scr::studio
