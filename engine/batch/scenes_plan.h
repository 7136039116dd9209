// A scenes bench's plan and its output folder (issue 20). The plan (OUT/plan.json) is what every scene's task
// reads: the scenes, the resolved training options, how scenes are read and evaluated. A local run and each
// Slurm array task run the same task from it (`scr bench scenes --out OUT --task-index I`), so the two paths
// cannot drift apart. Torch-free: the training options are kept as the JSON TrainOptions::to_json() gives
// (engine/train reads them back).
//
//   OUT/plan.json                    the plan
//   OUT/scenes/<name>/model/         the scene's model (scr train's model folder)
//   OUT/scenes/<name>/eval/          frames.csv, summary.json, ..., Figure 3 and 4 (scr eval --out --report)
//   OUT/scenes/<name>/status.json    running | done | failed | stopped, the message, wall times, host, task
//   OUT/table.md, table.csv, table.json   the paper's Table 1 over the scenes (collect_scenes)
//   OUT/slurm/scenes.sbatch, slurm/job.json, slurm/logs/   the Slurm path (batch/slurm.h)
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "batch/scene_set.h"
#include "core/json_io.h"
#include "data/scene.h"

namespace scr {

struct ScenesPlan {
  fs::path source;                 // the root or list file the scenes were found in (for messages)
  std::vector<SceneEntry> scenes;  // task I is scenes[I]
  Json train = Json::object();     // the training options (TrainOptions::to_json of the preset, config, flags)
  SceneOptions scene;              // how every scene is read (its width / height are not used: the training
                                   // reads at its input size, the evaluation at the model's)
  int eval_frames = 0;             // test frames evaluated per scene, evenly spaced; 0 = all (scr eval --frames)
  uint64_t eval_seed = 1;          // the solver's base seed (scr eval --seed)

  Json to_json() const;
  // Errors name `where` and the key.
  static ScenesPlan from_json(const Json& json, const std::string& where);
  // The index of the scene of this name; nullopt when the plan has none.
  std::optional<size_t> find(const std::string& name) const;
};

fs::path plan_file(const fs::path& out);  // OUT/plan.json
// Reads OUT/plan.json; a folder without one is an error saying how to make it.
ScenesPlan load_plan(const fs::path& out);
// Writes OUT/plan.json. When OUT already holds a plan that differs, that is an error listing what differs
// (e.g. "train.max_steps: 3 here, 12000 in OUT/plan.json"), unless `replace`: a bench folder holds the
// results of one plan, and a Slurm job running from it must not see its plan change.
void save_plan(const fs::path& out, const ScenesPlan& plan, bool replace);
// What differs between two plans' JSON, one "key: A here, B there" line per leaf ("" = nothing).
std::vector<std::string> plan_differences(const Json& here, const Json& there, const std::string& there_name);

struct SceneOutputs {
  fs::path dir;     // OUT/scenes/<name>
  fs::path model;   // .../model
  fs::path eval;    // .../eval
  fs::path status;  // .../status.json
};
SceneOutputs scene_outputs(const fs::path& out, const std::string& scene);

// The overall time left of a run over several scenes, for the progress line: what is left of the current
// scene, plus for each scene still to come the mean wall time of the scenes this run has done (or, before
// one is done, the current scene's projected total: its elapsed time plus what is left). Seconds; NaN when the
// current scene's remaining time is not known yet.
double scenes_eta_s(int scenes_after_current, double current_elapsed_s, double current_remaining_s,
                    const std::vector<double>& done_scene_s);

}  // namespace scr
