// The failure inspector: "Evaluate" runs the test split in a background job (progress bar, Cancel); then a
// sortable table of the test frames (rotation error, translation error, inliers, time, coordinate error; click a
// header to sort, "worst first" for failures and then the frames furthest outside 5 cm / 5 degrees), and the
// paper's Figure 3 (cumulative rotation and translation errors) and Figure 4 (scene-coordinate error
// histogram) drawn by the engine's plot functions, exportable as the PNG files of `scr eval --report`. Clicking
// a row asks the app to open that frame in every panel and in the 3D view.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "panels/gl_texture.h"
#include "panels/layout.h"
#include "vis/inspector_table.h"
#include "vis/ransac_trace.h"

namespace scr::ui {

struct InspectorState {
  int max_frames = 0;          // model: evaluate this many test frames, evenly spaced (0 = all)
  char export_dir[1024] = {};  // where Export writes the figures
  std::string selected;        // the frame of the row last opened
  std::string sort_note = "test-split order";
};

struct InspectorView {
  std::vector<InspectorRow>* rows = nullptr;  // the app's rows, sorted in place by the panel
  const InspectorRun* run = nullptr;          // the last evaluation (null: none yet)
  bool busy = false;
  int done = 0, total = 0;
  bool has_scene = false, has_model = false;
  const GlTexture* figure_translation = nullptr;
  const GlTexture* figure_rotation = nullptr;
  const GlTexture* figure_coordinates = nullptr;  // empty texture: no coordinate errors (oracle)
  std::string notice;
};

struct InspectorAction {
  bool evaluate = false, cancel = false;
  bool worst_first = false;
  std::optional<int> open_row;  // index into *rows
  std::optional<std::string> export_dir;
};

// Where the table's first row was drawn (for --state-json).
struct InspectorDrawn {
  ScreenRect first_row;
  int rows_drawn = 0;
  float figure_width = 0;  // each figure's width on screen, pixels (the tool draws the plots at that size)
};

InspectorAction draw_inspector(const InspectorView& view, InspectorState& state, CoordinateSource& source,
                               InspectorDrawn* drawn = nullptr);

}  // namespace scr::ui
