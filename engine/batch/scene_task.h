// One scene of a scenes bench (issue 20; the plan and folder layout: batch/scenes_plan.h): train the plan's
// options into OUT/scenes/<name>/model (TrainingSession, as scr train), evaluate the test split into
// .../eval (evaluate_model and the files and figures of scr eval --out --report: reloc/evaluation_files.h),
// and record how it went in .../status.json. The one function a local `scr bench scenes` runs for each scene
// and a Slurm array task runs for its own (`scr bench scenes --out OUT --task-index I`). Resumable: a complete
// model is not trained again and a valid evaluation is not redone; an interrupted training resumes from its
// checkpoint. Torch-free interface.
#pragma once

#include <functional>
#include <limits>
#include <string>

#include "batch/scenes_plan.h"
#include "eval/pose_metrics.h"
#include "train/train_options.h"
#include "train/training_session.h"

namespace scr {

struct SceneTaskEvent {
  enum class Kind {
    kMessage,     // message: a line worth showing (what the task does, the trainer's messages)
    kTrainStep,   // train: a kStep event of the training (step, total, eta, loss)
    kValidation,  // train: a kValidation event
    kEvalFrame,   // done of total test frames evaluated (a first one with done = 0 as the evaluation starts)
  };
  Kind kind = Kind::kMessage;
  std::string message;
  TrainEvent train;
  int done = 0;
  int total = 0;
};

struct SceneTaskOptions {
  bool force = false;      // train and evaluate again, replacing the scene's model and evaluation
  std::string slurm_task;  // "<array job>_<task>", recorded in status.json ("" when not a Slurm task)
  std::function<void(const SceneTaskEvent&)> on_event;
  std::function<bool()> should_stop;  // true: checkpoint the training (or drop a partial evaluation) and end
};

struct SceneTaskResult {
  std::string state;       // done | failed | stopped
  std::string message;     // failed / stopped: why, naming the file; done: what was skipped, if anything
  bool trained = false;    // this call trained (or resumed) the model
  bool evaluated = false;  // this call evaluated it
  double train_s = std::numeric_limits<double>::quiet_NaN();  // this call's wall times
  double eval_s = std::numeric_limits<double>::quiet_NaN();
  PoseSummary summary;  // done: the scene's evaluation
};

// Runs scene `index` of the plan; never throws for a problem of the scene (a missing folder, missing
// splits, a bad frame, a failed training): that is a failed result, also written to status.json. Throws
// scr::Error only for an index outside the plan.
SceneTaskResult run_scene_task(const ScenesPlan& plan, const fs::path& out, size_t index,
                               const SceneTaskOptions& options);

// The plan's training options (plan.train over the struct's defaults, checked); scr::Error naming the key.
TrainOptions plan_train_options(const ScenesPlan& plan);

// True when `model_dir` holds a model whose training ran to its last step (its checkpoint set verifies).
bool model_is_complete(const fs::path& model_dir);

}  // namespace scr
