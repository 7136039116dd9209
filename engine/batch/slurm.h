// The Slurm path of a scenes bench (issue 20): an sbatch job-array script with one task per scene of the
// plan, each running the very command a local run runs for that scene (`scr bench scenes --out OUT
// --task-index I`), its submission with sbatch, and the tasks' states from squeue while a caller waits.
// The collect step (batch/collect.h) then builds the table from the tasks' outputs. Torch-free.
#pragma once

#include <string>
#include <vector>

#include "core/fs.h"
#include "core/json_io.h"
#include "core/option_fields.h"

namespace scr {

struct SlurmOptions {
  std::string partition;                 // #SBATCH --partition; "" = the cluster's default
  std::string time;                      // time limit per task: minutes, MM:SS, HH:MM:SS, D-HH[:MM[:SS]]; "" = the
                                         // partition's default
  int cpus_per_task = 2;                 // #SBATCH --cpus-per-task (the cpu preset trains on 2)
  std::string mem;                       // memory per task, e.g. 8G (#SBATCH --mem); "" = the cluster's default
  int gpus = 0;                          // GPUs per task (#SBATCH --gres=gpu:N); 0 = none
  int max_parallel = 0;                  // at most this many tasks at once (--array=0-N%M); 0 = no limit
  std::string job_name = "scr-bench";    // #SBATCH --job-name
  std::string scr_binary;                // the scr the tasks run; "" = the scr that writes the script
  std::vector<std::string> sbatch_args;  // more options, one #SBATCH line each ("--account=proj"); not a field
  double poll_s = 10;                    // waiting: seconds between two squeue calls

  void check() const;  // throws scr::Error naming the field (a value that cannot go on an #SBATCH line)
  Json to_json() const;
  // Keys of slurm_option_fields() and "sbatch_args" (a list of text); unknown keys are errors naming `where`.
  void merge_json(const Json& json, const std::string& where);
};
// Every field but sbatch_args: config key, flag, range, help (scr bench scenes --slurm's flags and
// --slurm-config's keys).
const std::vector<OptionField<SlurmOptions>>& slurm_option_fields();

// The command an array task runs for scene `index_expr` of OUT's plan: 'BIN' bench scenes --out 'OUT'
// --task-index I (quoted for /bin/sh; index_expr is put in as it is, e.g. "$SLURM_ARRAY_TASK_ID").
std::string scene_task_command(const fs::path& scr_binary, const fs::path& out, const std::string& index_expr);

// The sbatch script for the plan's `scene_names` (task I = scene I): #SBATCH lines from the options
// (--array=0-(N-1), --output=OUT/slurm/logs/task-%A_%a.log), a comment naming each task's scene, and the
// task command. `out` must be absolute, without white space, quotes or '%' (an #SBATCH line cannot quote
// it): otherwise a scr::Error naming it.
std::string slurm_array_script(const SlurmOptions& options, const fs::path& out,
                               const std::vector<std::string>& scene_names, const fs::path& scr_binary);

// sbatch --parsable's output ("123" or "123;cluster") -> "123"; scr::Error when it is not that.
std::string parse_sbatch_output(const std::string& output);
// Runs `sbatch --parsable SCRIPT`; returns the job id. Errors carry sbatch's own message.
std::string submit_slurm_script(const fs::path& script);

struct SlurmTaskState {
  std::string task;    // "123_4" (squeue -r: one line per array task; a pending range may show as "123_[5-9]")
  std::string state;   // PENDING, RUNNING, COMPLETING, ...
  std::string reason;  // the node list, or why it waits ("(Priority)")
};
// Lines "ID|STATE|REASON" (squeue -h -r -o '%i|%T|%R'); blank lines skipped; scr::Error naming the line
// otherwise.
std::vector<SlurmTaskState> parse_squeue_output(const std::string& output);
// The job's tasks still in the queue (none once all have ended). scr::Error with squeue's message when it fails.
std::vector<SlurmTaskState> query_slurm_job(const std::string& job_id);
// "1 RUNNING, 2 PENDING" (in order of first appearance); "none in the queue" for no task.
std::string describe_task_states(const std::vector<SlurmTaskState>& tasks);

}  // namespace scr
