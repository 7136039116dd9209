// Each Studio tool's start-up state, one struct per tool (StudioOptions holds one of each; studio_flags.cpp sets
// them from the command line). The screenshot tests set them; a user sets the same things in the tool's panel.
// A tool reads only its own struct (ctx.options.<tool>) and the shared options of StudioOptions.
#pragma once

#include <string>
#include <vector>

#include "core/fs.h"

namespace scr::studio {

// The training tab (tools/training_tool.cpp).
struct TrainingToolOptions {
  bool start = false;                 // --train: start training at once
  fs::path config;                    // --train-config F.json, merged into the cpu preset
  int steps = 0;                      // --train-steps N (max_steps; 0: the preset's)
  std::vector<std::string> settings;  // --train-set KEY=VALUE, in order, over the preset and --train-config
  fs::path out;                       // --train-out DIR (default: <cache>/studio/<scene>-model)
  bool force = false;                 // --train-force: the run may replace the model its folder holds
};

// The augmentation lab (tools/augment_tool.cpp).
struct AugmentLabOptions {
  // --aug KEY=VALUE, in order: applied over the training tab's ranges (the cpu preset's, or --train-config's),
  // which the lab starts from, so "Use for training" keeps what they do not change (the sliders' ticks mark
  // the paper's values).
  std::vector<std::string> settings;
  uint64_t seed = 1;  // --aug-seed
  int count = 8;      // --aug-count
  int mode = 0;       // --aug-mode mix|2d|3d
  bool mask = false;  // --aug-mask
  fs::path save;      // --aug-save F: press "Save" with F once the lab is shown
  bool use = false;   // --aug-use: press "Use for training" at start
};

// The RANSAC player (tools/ransac_tool.cpp). Its solver options and coordinate source are every tool's
// (StudioOptions::solver, ::source).
struct RansacToolOptions {
  int step = 0;  // --ransac-step N
};

// The failure inspector (tools/inspector_tool.cpp).
struct InspectorToolOptions {
  bool evaluate = false;    // --evaluate: evaluate the test split at once
  int row = -1;             // --inspect-row N: sort worst first, open row N
  fs::path export_figures;  // --export-figures DIR: write Figure 3/4 once evaluated
};

// The live localisation (tools/live_tool.cpp).
struct LiveToolOptions {
  std::string mode;      // --live fast|realtime: play the live localisation at once ("": not at start)
  std::string sequence;  // --live-sequence NAME (default the first test sequence)
};

// The browse view (browse_view.h: the scene browser, the images panel, the 3D view).
struct BrowseOptions {
  std::string frame;              // --frame ID: browse this frame first
  int64_t point_budget = 300000;  // --points N
  fs::path export_ply;            // --export-ply DIR: press the 3D view's "export PLY" once all is shown
};

}  // namespace scr::studio
