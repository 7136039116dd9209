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
#include "tools/tool_options.h"
#include "train/train_options.h"
#include "vis/image_vis.h"
#include "vis/ransac_trace.h"
#include "work/browse_jobs.h"

namespace scr::studio {

struct StudioOptions {
  std::string scene_dir;                // --scene
  std::string model_dir;                // --model
  std::vector<fs::path> poses;          // --poses FILE (repeatable): the --scene's ground truth (SceneOptions)
  std::string scene_config;             // --scene-config FILE: the --scene's config, as scr's (SceneOptions)
  std::string cache_dir;                // --cache DIR: the scene-coordinate cache of every scene ("": default)
  int width = 0, height = 0;            // --resolution WxH: every scene read at that size, as scr's (0: native)
  ui::PanelChoice panel;                // --panel: what the window shows (all | scene | images | 3d | a tool)
  bool screenshot = false;              // a screenshot or bench run: no ini file, wait for everything
  std::string device = "auto";          // --device for models
  fs::path recent_file;                 // default: $XDG_CONFIG_HOME/scr/recent.json
  fs::path output_dir;                  // --output-dir: Ctrl+S screenshots, saved plots (default <cache>/studio/output)
  ui::Tool tool = ui::Tool::kTraining;  // --tool: the Tools window's tab in the full layout (--panel TOOL implies it)
  // What every tool uses (the RANSAC player edits them; the inspector and live localisation use them).
  SolverOptions solver;         // --solver KEY=VALUE
  uint64_t solver_seed = 1;     // --solver seed=N
  ui::CoordinateSource source;  // --oracle NOISE_PX[,OUTLIERS]: ground truth instead of the model
  // Each unit's start-up state (tools/tool_options.h).
  BrowseOptions browse;
  TrainingToolOptions training;
  AugmentLabOptions augment;
  RansacToolOptions ransac;
  InspectorToolOptions inspector;
  LiveToolOptions live;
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
