// The collect step of a scenes bench: the paper's Table 1 from what the scenes' tasks left in the bench folder,
// whether they ran here one after another or as Slurm array tasks. Torch-free.
#pragma once

#include <vector>

#include "batch/scenes_plan.h"
#include "eval/scenes_table.h"

namespace scr {

// One row per scene of the plan, in its order:
//   done     its evaluation folder reads back (read_scene_evaluation);
//   failed   its status.json says failed (the message names the problem), or its evaluation output is
//            corrupt (the message names the file);
//   missing  no result: "no output" when its task never started; "stopped before it finished" when it was
//            interrupted (Ctrl-C, SIGTERM: the next run resumes it); or, when status.json says running, that
//            it started (host, time, Slurm task) and left no result: still running, or killed (its log says).
// A scene's problem never hides another scene's result. Wall times from status.json; Figure 3 paths relative
// to `out`.
ScenesTable collect_scenes(const ScenesPlan& plan, const fs::path& out);

// Writes OUT/table.md, table.csv and table.json (each atomically); returns their paths.
std::vector<fs::path> write_scenes_table(const fs::path& out, const ScenesTable& table);

}  // namespace scr
