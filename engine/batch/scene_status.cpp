#include "batch/scene_status.h"

#include <unistd.h>

#include <cmath>
#include <ctime>

#include "core/error.h"

namespace scr {
namespace {

Json seconds_json(double s) { return std::isfinite(s) ? Json(s) : Json(nullptr); }

}  // namespace

Json SceneStatus::to_json() const {
  return Json{{"scene", scene},
              {"state", state},
              {"message", message},
              {"train_s", seconds_json(train_s)},
              {"eval_s", seconds_json(eval_s)},
              {"host", host},
              {"pid", pid},
              {"slurm_task", slurm_task},
              {"started", started},
              {"finished", finished}};
}

SceneStatus SceneStatus::from_json(const Json& j, const std::string& where) {
  if (!j.is_object()) fail(where, "not a JSON object");
  SceneStatus s;
  json_get(j, "scene", s.scene, where);
  json_get(j, "state", s.state, where);
  json_get(j, "message", s.message, where);
  json_get(j, "train_s", s.train_s, where);
  json_get(j, "eval_s", s.eval_s, where);
  json_get(j, "host", s.host, where);
  json_get(j, "pid", s.pid, where);
  json_get(j, "slurm_task", s.slurm_task, where);
  json_get(j, "started", s.started, where);
  json_get(j, "finished", s.finished, where);
  if (s.state != "running" && s.state != "done" && s.state != "failed" && s.state != "stopped")
    fail(where, "key 'state': '" + s.state + "' is not one of running, done, failed, stopped");
  return s;
}

void write_scene_status(const fs::path& path, const SceneStatus& status) { save_json_file(path, status.to_json()); }

std::optional<SceneStatus> read_scene_status(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return std::nullopt;
  return SceneStatus::from_json(load_json_file(path), path.string());
}

std::string utc_now_iso() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string this_host_name() {
  char buf[256] = {0};
  if (gethostname(buf, sizeof buf - 1) != 0) return "";
  return buf;
}

}  // namespace scr
