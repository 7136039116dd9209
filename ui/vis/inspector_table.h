// The failure inspector's plain data (no OpenGL): one row per evaluated test frame, made from the engine's own
// evaluation (engine/reloc evaluate_model for a model, engine/eval localize_oracle for ground truth with noise),
// sorting by any column, and "worst first": failed frames, then by how far outside the 5 cm / 5 degree box.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include "data/frame.h"

#include "core/fs.h"
#include "eval/pose_metrics.h"

namespace scr::ui {

struct InspectorRow {
  FrameId id;
  int index = -1;  // position in the test split
  bool success = false;
  bool within = false;
  double rotation_deg = std::numeric_limits<double>::infinity();
  double translation_m = std::numeric_limits<double>::infinity();
  int inliers = 0;
  double time_ms = 0;                                                // solver (+ network) wall time
  double coord_median_m = std::numeric_limits<double>::quiet_NaN();  // model only: median coordinate error
  Rigid3 world_from_cam_est, world_from_cam_gt;
};

enum class InspectorColumn { kFrame = 0, kRotation, kTranslation, kInliers, kTime, kCoordinates };

// One evaluation of the test split as the inspector shows it.
struct InspectorRun {
  std::string scene_name;
  std::string source_label;        // "model" or the oracle's noise and outliers
  std::vector<InspectorRow> rows;  // in the engine's order (the test split's)
  PoseSummary summary;
  ErrorHistograms histograms;               // error_histograms() of the rows (Figure 3)
  std::vector<double> coordinate_errors_m;  // model only: subsample of per-pixel errors (Figure 4)
  bool has_coordinates = false;             // false for the oracle (no network, no coordinate errors)
  bool complete = false;                    // false when cancelled part-way
  double elapsed_s = 0;
  uint64_t request_id = 0;
  std::string error;
};

// The figures exactly as `scr eval --report` draws them (engine/eval/plots.h): Figure 3's cumulative
// translation and rotation error curves, Figure 4's coordinate error histogram (empty without coordinates).
struct InspectorFigures {
  cv::Mat translation, rotation, coordinates;  // CV_8UC3 RGB
};
// Figure 3 and 4 at `width` x `height` pixels (drawn at the size they are shown, their text stays readable).
InspectorFigures inspector_figures(const InspectorRun& run, int width = 640, int height = 400);
// Writes figure3_translation.png, figure3_rotation.png and (with coordinates) figure4_coordinate_error.png, the
// file names of `scr eval --report`; returns the files written.
std::vector<fs::path> export_figures(const fs::path& dir, const InspectorRun& run);

// Rows of the engine's evaluations, in their order. `test_frames` is the scene's test split (for the index).
std::vector<InspectorRow> rows_from_evaluations(const std::vector<FrameEvaluation>& frames,
                                                const std::vector<FrameId>& test_frames);

// How bad a frame is: +inf when the solver failed, else max(rotation / thresholds.rotation_deg,
// translation / thresholds.translation_m) (> 1: outside the box).
double badness(const InspectorRow& row, const PoseThresholds& thresholds = {});
// Worst first: badness descending, ties by frame name ascending.
void sort_worst_first(std::vector<InspectorRow>& rows, const PoseThresholds& thresholds = {});
// By one column (non-finite values sort as the largest), ties by frame name ascending.
void sort_rows(std::vector<InspectorRow>& rows, InspectorColumn column, bool descending);

}  // namespace scr::ui
