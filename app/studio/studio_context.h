// scr-studio's shared context: what every tool reads (the open scene, the shown frame, the model, where scene
// coordinates come from, the solver options), the few things a tool may ask of the app (StudioHost), and the
// start-up options (StudioOptions). StudioApp owns one context; each tool (tools/) holds a reference to it.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "panels/layout.h"
#include "panels/scene_browser.h"
#include "train/train_options.h"
#include "vis/image_vis.h"
#include "vis/ransac_trace.h"
#include "work/browse_jobs.h"

namespace scr::studio {

struct StudioOptions {
  std::string scene_dir;                    // --scene
  std::string model_dir;                    // --model
  std::vector<fs::path> poses;              // --poses FILE (repeatable): the --scene's ground truth (SceneOptions)
  std::string scene_config;                 // --scene-config FILE: the --scene's config, as scr's (SceneOptions)
  std::string cache_dir;                    // --cache DIR: the scene-coordinate cache of every scene ("": default)
  int width = 0, height = 0;                // --resolution WxH: every scene read at that size, as scr's (0: native)
  ui::PanelChoice panel;                    // --panel: what the window shows (all | scene | images | 3d | a tool)
  bool screenshot = false;                  // a screenshot or bench run: no ini file, wait for everything
  bool train = false;                       // --train: start training at once
  fs::path train_config;                    // --train-config F.json, merged into the cpu preset
  int train_steps = 0;                      // --train-steps N (max_steps; 0: the preset's)
  std::vector<std::string> train_settings;  // --train-set KEY=VALUE, in order, over the preset and --train-config
  fs::path train_out;                       // --train-out DIR (default: <cache>/studio/<scene>-model)
  bool train_force = false;                 // --train-force: the run may replace the model its folder holds
  int64_t point_budget = 300000;            // --points N
  fs::path export_ply;                      // --export-ply DIR: press the 3D view's "export PLY" once all is shown
  std::string device = "auto";              // --device for models
  fs::path recent_file;                     // default: $XDG_CONFIG_HOME/scr/recent.json
  fs::path output_dir;                      // --output-dir: Ctrl+S screenshots, saved plots (default
                                            // <cache>/studio/output)
  // Start-up state of the tools (the screenshot tests set it; the user sets it in the panels).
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
  SolverOptions solver;         // --solver KEY=VALUE: every tool's solver options
  uint64_t solver_seed = 1;     // --solver seed=N
  ui::CoordinateSource source;  // --oracle NOISE_PX[,OUTLIERS]: ground truth instead of the model
  int ransac_step = 0;          // --ransac-step N
  bool evaluate = false;        // --evaluate: evaluate the test split at once
  int inspect_row = -1;         // --inspect-row N: sort worst first, open row N
  fs::path export_figures;      // --export-figures DIR: write Figure 3/4 once evaluated
  std::string live;             // --live fast|realtime: play the live localisation at once
  std::string live_sequence;    // --live-sequence NAME (default the first test sequence)
};

// What a tool may ask of the app, which owns the browser, the frame loader and the 3D view.
class StudioHost {
 public:
  virtual ~StudioHost() = default;
  // Opens `id` in every panel. `by_user` (a tool opened it on the user's behalf, as browsing does) stops the
  // training snapshots from moving the browser.
  virtual void browse_to(const FrameId& id, bool by_user) = 0;
  // Rebuilds the 3D view's lines (the tools' add_lines included).
  virtual void refresh_lines() = 0;
  // Loads a model folder on the model worker; it becomes StudioContext::model when it arrives.
  virtual void load_model(const fs::path& dir) = 0;
};

// Plain data, written by the app (scene, frame, model) and by the tools' editors (source, solver, training
// options, notice); read by all. GUI thread only: workers get copies in their requests.
struct StudioContext {
  StudioOptions options;  // the command line
  StudioHost* host = nullptr;

  // The scene (listing only) and what the browser shows of it.
  std::optional<Scene> scene;
  ui::SceneSummary summary;
  ui::SceneBrowserState browser;
  std::optional<FrameId> requested_frame;        // the browsed frame (it may still be loading)
  std::shared_ptr<const ui::LoadedFrame> frame;  // the frame on screen
  ui::Bounds3 coordinate_bounds;                 // the box coordinate images are coloured over

  // The model (null: none loaded).
  std::shared_ptr<const Model> model;
  fs::path model_dir;
  std::string model_error;  // the last load's error
  bool model_loading = false;

  // Every tool's inputs, edited in the tools' panels.
  ui::Tool active_tool = ui::Tool::kTraining;  // the Tools window's tab
  ui::CoordinateSource source;                 // scene coordinates from the model or from planted ground truth
  SolverOptions solver;                        // the RANSAC player edits them; the inspector and live use them
  uint64_t solver_seed = 1;                    // the base seed (a frame's seeds: eval/frame_pipeline.h)
  TrainOptions train_options = TrainOptions::preset_options("cpu");  // the training tab's; Start uses them

  bool browsed_since_training = false;  // the user moved the browser since training started
  double dt_s = 0;                      // since the previous GUI frame, at most 0.25 s
  std::string notice;                   // the last notice, for the status bar and the training tab
  bool notice_error = false;

  void notify(const std::string& text, bool error);
  // The tool is on screen: its tab in the full layout, or the whole window with --panel TOOL.
  bool tool_shown(ui::Tool tool) const;
  bool source_ready() const { return source.oracle || model != nullptr; }
  // --model was given and has neither arrived nor failed.
  bool model_pending() const { return !options.model_dir.empty() && !model && model_error.empty(); }
};

}  // namespace scr::studio
