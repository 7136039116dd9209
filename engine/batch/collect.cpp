#include "batch/collect.h"

#include "batch/scene_status.h"
#include "core/error.h"

namespace scr {

ScenesTable collect_scenes(const ScenesPlan& plan, const fs::path& out) {
  std::vector<SceneTableRow> rows;
  for (const SceneEntry& entry : plan.scenes) {
    const SceneOutputs o = scene_outputs(out, entry.name);
    SceneTableRow row;
    row.name = entry.name;
    std::optional<SceneStatus> status;
    std::string status_error;
    try {
      status = read_scene_status(o.status);
    } catch (const Error& e) {
      status_error = e.what();
    }
    std::error_code ec;
    const bool has_eval = fs::exists(o.eval / "summary.json", ec) || fs::exists(o.eval / "frames.csv", ec);
    if (status && status->state == "failed" && !has_eval) {
      row.state = SceneState::kFailed;
      row.message = status->message;
    } else if (status && status->state == "stopped" && !has_eval) {
      row.state = SceneState::kMissing;  // interrupted (Ctrl-C, SIGTERM), not broken
      row.message = "stopped before it finished: " + status->message;
    } else if (has_eval) {
      try {
        SceneTableRow read = read_scene_evaluation(entry.name, o.eval);
        row = std::move(read);
      } catch (const Error& e) {
        row.state = SceneState::kFailed;
        row.message = std::string("corrupt output: ") + e.what();
      }
    } else if (!status_error.empty()) {
      row.state = SceneState::kFailed;
      row.message = "corrupt output: " + status_error;
    } else if (status && status->state == "running") {
      row.state = SceneState::kMissing;
      row.message = "its task started" + (status->host.empty() ? "" : " on " + status->host) +
                    (status->started.empty() ? "" : " at " + status->started) +
                    (status->slurm_task.empty() ? "" : " (Slurm task " + status->slurm_task + ")") +
                    " and left no result: still running, or killed (time limit, memory; see its log)";
    } else {
      row.state = SceneState::kMissing;
      row.message = "no output in " + o.dir.string() + " (its task did not run)";
    }
    if (row.state == SceneState::kDone) {
      if (status) {
        row.train_s = status->train_s;
        row.eval_s = status->eval_s;
      }
      for (const char* which : {"rotation", "translation"}) {
        const fs::path fig = o.eval / (std::string("figure3_") + which + ".png");
        if (!fs::exists(fig, ec)) continue;
        (which[0] == 'r' ? row.figure3_rotation : row.figure3_translation) = fig.lexically_relative(out).string();
      }
      if (row.figure3_rotation.empty() || row.figure3_translation.empty()) row.figure3_rotation.clear();
    }
    rows.push_back(std::move(row));
  }
  // One table needs one set of coordinate thresholds (make_scenes_table): a scene whose file says otherwise
  // is reported, not allowed to fail the others.
  const SceneTableRow* first = nullptr;
  for (SceneTableRow& r : rows) {
    if (r.state != SceneState::kDone) continue;
    if (!first) {
      first = &r;
    } else if (r.coordinates.thresholds_m != first->coordinates.thresholds_m) {
      r.state = SceneState::kFailed;
      r.message = "corrupt output: " + (scene_outputs(out, r.name).eval / "summary.json").string() +
                  ": its coordinate thresholds differ from those of " + first->name;
    }
  }
  return make_scenes_table(std::move(rows));
}

std::vector<fs::path> write_scenes_table(const fs::path& out, const ScenesTable& table) {
  const std::vector<fs::path> files = {out / "table.md", out / "table.csv", out / "table.json"};
  write_file_atomic(files[0], format_scenes_markdown(table));
  write_file_atomic(files[1], format_scenes_csv(table));
  save_json_file(files[2], scenes_table_to_json(table));
  return files;
}

}  // namespace scr
