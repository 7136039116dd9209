// A scene task's record, OUT/scenes/<name>/status.json: what the task is doing or how it ended, written by the
// task itself (locally or in a Slurm array task) and read by the collector. Torch-free.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>

#include "core/fs.h"
#include "core/json_io.h"

namespace scr {

struct SceneStatus {
  std::string scene;
  std::string state = "running";  // running | done | failed | stopped (Ctrl-C / SIGTERM: resumable)
  std::string message;            // failed / stopped: why (the error, naming the file)
  double train_s = std::numeric_limits<double>::quiet_NaN();  // wall time of this task's training and
  double eval_s = std::numeric_limits<double>::quiet_NaN();   // evaluation (NaN: not run by it)
  std::string host;                                           // where the task ran
  int64_t pid = 0;
  std::string slurm_task;  // "<array job>_<task>" when a Slurm array task ran it, else ""
  std::string started;     // UTC, ISO 8601
  std::string finished;    // "" while running

  Json to_json() const;
  static SceneStatus from_json(const Json& json, const std::string& where);
  bool ended() const { return state != "running"; }
};

void write_scene_status(const fs::path& path, const SceneStatus& status);
// nullopt when the file does not exist; scr::Error naming it when it does not parse.
std::optional<SceneStatus> read_scene_status(const fs::path& path);

std::string utc_now_iso();     // "2024-05-01T12:34:56Z"
std::string this_host_name();  // gethostname, "" when unknown

}  // namespace scr
