// The paper's Table 1 over many scenes (issue 20): per scene the share of test frames within 5 cm / 5 deg,
// the median rotation and translation errors and the share of scene coordinates within 5 / 10 cm (Table 4);
// then the mean over the scenes ("Average") and all their frames pooled ("Complete", each frame weighing the
// same), with the paper's own figures beside ours where a scene is one of the paper's. Torch-free: the rows
// come from the scenes' evaluation folders (read_scene_evaluation: what `scr eval --out` writes) or from
// memory. Markdown, CSV and JSON.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/fs.h"
#include "core/json_io.h"
#include "eval/coordinate_metrics.h"
#include "eval/pose_metrics.h"

namespace scr {

// kDone: evaluated; kFailed: its training or evaluation failed, or its output is corrupt; kMissing: no
// result (its task did not run, or is still running, or was killed).
enum class SceneState { kDone, kFailed, kMissing };
std::string to_string(SceneState state);  // "done" | "failed" | "missing"

struct SceneTableRow {
  std::string name;
  SceneState state = SceneState::kMissing;
  std::string message;                  // kFailed / kMissing: why, naming the scene's file or task
  std::vector<FrameEvaluation> frames;  // kDone: every evaluated test frame
  PoseSummary summary;                  // kDone: summarize_poses over `frames` (make_scenes_table fills it)
  CoordinateAccuracy coordinates;       // kDone: over the scene's evaluated pixels
  double train_s = std::numeric_limits<double>::quiet_NaN();  // wall time of training and of evaluation,
  double eval_s = std::numeric_limits<double>::quiet_NaN();   // seconds (NaN: not known, e.g. done earlier)
  std::string figure3_rotation;  // Figure 3's files, relative to the table's folder ("" = none)
  std::string figure3_translation;
};

// A done row from a folder `scr eval --out DIR --report DIR` wrote: summary.json (thresholds, frame count,
// coordinate accuracy) and frames.csv (every frame). The summary is recomputed from the frames; a file that
// is missing, does not parse, or disagrees with the other (frame counts) is a scr::Error naming the file.
SceneTableRow read_scene_evaluation(const std::string& name, const fs::path& eval_dir);

// The paper's share of test frames within 5 cm / 5 deg for a 7-Scenes scene of its Table 1 (the name compared
// without case); nullopt for a scene whose figure this project does not hold (docs/scenes.md says which).
std::optional<double> paper_within_share(const std::string& scene);
// The paper's "Average" and "Complete", which hold only for its seven scenes: given when the names are
// exactly chess, fire, heads, office, pumpkin, redkitchen, stairs (any order and case).
struct PaperTotals {
  double average = 0;
  double complete = 0;
};
std::optional<PaperTotals> paper_totals(const std::vector<std::string>& scene_names);

struct ScenesTable {
  std::vector<SceneTableRow> rows;  // in the given order; failed and missing rows stay in the table
  PoseThresholds thresholds;
  int done = 0;  // rows with results: the average and the complete figures are over these
  // "Average": the mean over the done scenes of each scene's figure (NaN when none is done).
  double average_within_share = std::numeric_limits<double>::quiet_NaN();
  double average_median_rotation_deg = std::numeric_limits<double>::quiet_NaN();
  double average_median_translation_m = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> average_coordinate_share;  // per coordinate threshold
  // "Complete": the done scenes' frames pooled (summarize_complete) and their pixels pooled.
  PoseSummary complete;
  CoordinateAccuracy complete_coordinates;
  std::optional<PaperTotals> paper;  // paper_totals of the rows' names
};

// Fills each done row's summary (from its frames, with `thresholds`) and the totals. Rows whose coordinate
// thresholds differ from the first done row's are a scr::Error naming the scene.
ScenesTable make_scenes_table(std::vector<SceneTableRow> rows, const PoseThresholds& thresholds = {});

// Markdown: the table (one row per scene, then Average and Complete; the paper's figures in their own
// column), then a line for each failed or missing scene with its message.
std::string format_scenes_markdown(const ScenesTable& table);
// CSV with a header: scene,state,frames,within,within_share,paper_within_share,median_rotation_deg,
// median_translation_m, coord_within_<d>m per threshold, train_s,eval_s,message; the rows, then "Average" and
// "Complete" (empty cells where a value does not apply; the message quoted).
std::string format_scenes_csv(const ScenesTable& table);
// The same as JSON: {"thresholds", "scenes": [...], "average", "complete"}; non-finite numbers are null.
Json scenes_table_to_json(const ScenesTable& table);

}  // namespace scr
