#include "batch/scene_task.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>

#include "batch/scene_status.h"
#include "core/error.h"
#include "eval/scenes_table.h"
#include "net/model.h"
#include "reloc/evaluation_files.h"
#include "reloc/relocalizer.h"
#include "train/checkpoint_set.h"
#include "train/run_training.h"

namespace scr {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

bool evaluation_is_valid(const std::string& name, const fs::path& eval_dir) {
  try {
    read_scene_evaluation(name, eval_dir);
    return true;
  } catch (const Error&) {
    return false;
  }
}

// Trains `entry` into model_dir under the plan's options (continuing a checkpoint unless options.force),
// passing the run's steps, validations and messages on as task events. The run's last event.
TrainEvent train_scene(const ScenesPlan& plan, const SceneEntry& entry, const TrainOptions& train,
                       const fs::path& model_dir, const SceneTaskOptions& options,
                       const std::function<bool()>& stop_asked) {
  TrainRequest req;
  req.scene_dir = entry.dir;
  req.scene = plan.scene;
  req.options = train;
  req.out_dir = model_dir;
  req.resume = !options.force;  // continues a checkpoint; a fresh run where there is none
  req.force = options.force;
  TrainingSession session(req);
  return run_training_to_end(
      session,
      [&](const TrainEvent& ev) {
        if (!options.on_event) return;
        SceneTaskEvent se;
        if (ev.kind == TrainEvent::Kind::kStep || ev.kind == TrainEvent::Kind::kValidation) {
          se.kind =
              ev.kind == TrainEvent::Kind::kStep ? SceneTaskEvent::Kind::kTrainStep : SceneTaskEvent::Kind::kValidation;
          se.train = ev;
          options.on_event(se);
        } else if (ev.kind == TrainEvent::Kind::kMessage) {
          se.message = ev.message;
          options.on_event(se);
        }
      },
      stop_asked);
}

// The model in model_dir on the scene's test split (the plan's frames and seed), with a task event as it
// starts (0 of its frames done) and after each frame.
EvaluationRun evaluate_scene(const ScenesPlan& plan, const Scene& scene, const fs::path& model_dir,
                             const std::string& device, const SceneTaskOptions& options,
                             const std::function<bool()>& stop_asked) {
  const Model model = Model::load(model_dir, device, "model");
  EvaluationOptions eo;
  eo.max_frames = plan.eval_frames;
  eo.seed = plan.eval_seed;
  if (options.on_event) {
    SceneTaskEvent se;
    se.kind = SceneTaskEvent::Kind::kEvalFrame;
    const int test = static_cast<int>(scene.frames(Split::kTest).size());
    se.total = eo.max_frames > 0 ? std::min(eo.max_frames, test) : test;
    options.on_event(se);
  }
  return evaluate_model(
      scene, model, eo,
      [&](int done, int total) {
        if (!options.on_event) return;
        SceneTaskEvent se;
        se.kind = SceneTaskEvent::Kind::kEvalFrame;
        se.done = done;
        se.total = total;
        options.on_event(se);
      },
      stop_asked);
}

// The evaluation's files and figures into a fresh folder beside eval_dir, renamed into place: a kill leaves no
// half-written evaluation that reads as done.
void put_evaluation_in_place(const fs::path& scene_out, const fs::path& eval_dir, const Scene& scene,
                             const EvaluationRun& run) {
  std::error_code ec;
  const fs::path partial = scene_out / ("eval.partial-" + std::to_string(::getpid()));
  fs::remove_all(partial, ec);
  write_evaluation_files(partial, scene, run);
  write_evaluation_figures(partial, scene, run);
  fs::rename(partial, eval_dir, ec);
  if (ec) fail(eval_dir.string(), "cannot put the evaluation in place (" + ec.message() + ")");
}

}  // namespace

TrainOptions plan_train_options(const ScenesPlan& plan) {
  TrainOptions o;
  o.merge_json(plan.train, "plan.json: train");
  o.check();
  return o;
}

bool model_is_complete(const fs::path& model_dir) {
  try {
    const std::optional<training::CheckpointManifest> m = training::read_checkpoint_manifest(model_dir);
    if (!m) return false;
    training::verify_checkpoint_set(model_dir, *m);
    // train_state.json says whether anything is left (a head phase after the steps, a time budget).
    return training::read_train_state(model_dir / m->set / "train_state.json").complete;
  } catch (const Error&) {
    return false;
  }
}

SceneTaskResult run_scene_task(const ScenesPlan& plan, const fs::path& out, size_t index,
                               const SceneTaskOptions& options) {
  if (index >= plan.scenes.size())
    fail(plan_file(out).string(), "task index " + std::to_string(index) + " is outside the plan's " +
                                      std::to_string(plan.scenes.size()) + " scenes (0 to " +
                                      std::to_string(plan.scenes.size() - 1) + ")");
  const SceneEntry& entry = plan.scenes[index];
  const SceneOutputs o = scene_outputs(out, entry.name);
  auto say = [&](const std::string& text) {
    if (!options.on_event) return;
    SceneTaskEvent ev;
    ev.message = text;
    options.on_event(ev);
  };
  auto stop_asked = [&] { return options.should_stop && options.should_stop(); };

  SceneStatus prior;  // a previous task's record: its wall times stay when nothing is redone
  try {
    if (auto p = read_scene_status(o.status)) prior = *p;
  } catch (const Error&) {
  }
  SceneStatus status;
  status.scene = entry.name;
  status.host = this_host_name();
  status.pid = static_cast<int64_t>(::getpid());
  status.slurm_task = options.slurm_task;
  status.started = utc_now_iso();
  SceneTaskResult result;
  auto finish = [&](const std::string& state, const std::string& message) {
    result.state = state;
    result.message = message;
    status.state = state;
    status.message = message;
    status.finished = utc_now_iso();
    try {
      write_scene_status(o.status, status);
    } catch (const Error& e) {
      if (result.state == "done") result.state = "failed";
      result.message = (message.empty() ? "" : message + "; ") + e.what();
    }
    return result;
  };

  try {
    std::error_code ec;
    fs::create_directories(o.dir, ec);
    if (ec) fail(o.dir.string(), "cannot create the scene's output folder (" + ec.message() + ")");
    write_scene_status(o.status, status);
    if (!fs::is_directory(entry.dir, ec)) fail(entry.dir.string(), "no such scene folder");
    const TrainOptions train = plan_train_options(plan);

    const bool complete = !options.force && model_is_complete(o.model);
    const bool evaluated = complete && evaluation_is_valid(entry.name, o.eval);
    if (evaluated) {
      status.train_s = prior.train_s;
      status.eval_s = prior.eval_s;
      result.summary = read_scene_evaluation(entry.name, o.eval).summary;
      return finish("done", "already done (its model and evaluation exist)");
    }
    // A new evaluation replaces the old one; none stays beside a model it does not belong to.
    fs::remove_all(o.eval, ec);
    if (ec) fail(o.eval.string(), "cannot remove the earlier evaluation (" + ec.message() + ")");

    if (complete) {
      say("model already trained (" + o.model.string() + ")");
      status.train_s = prior.train_s;
    } else {
      say(std::string(options.force ? "training (replacing the model)" : "training") + " into " + o.model.string());
      const auto t0 = Clock::now();
      const TrainEvent last = train_scene(plan, entry, train, o.model, options, stop_asked);
      result.trained = true;
      result.train_s = status.train_s = seconds_since(t0);
      if (last.kind == TrainEvent::Kind::kStopped)
        return finish("stopped", "stopped at step " + std::to_string(last.step) + " of " +
                                     std::to_string(last.total_steps) + "; the next run resumes its checkpoint");
      if (last.kind != TrainEvent::Kind::kFinished) fail("", last.message);
    }

    say("evaluating the test split into " + o.eval.string());
    const auto t0 = Clock::now();
    const Scene scene = Scene::open(entry.dir, plan.scene);
    const EvaluationRun run = evaluate_scene(plan, scene, o.model, train.device, options, stop_asked);
    if (stop_asked()) return finish("stopped", "stopped while evaluating; the next run evaluates again");
    if (run.frames.empty()) fail(entry.dir.string(), "no test frame could be evaluated (TestSplit.txt)");
    put_evaluation_in_place(o.dir, o.eval, scene, run);
    result.evaluated = true;
    result.eval_s = status.eval_s = seconds_since(t0);
    result.summary = run.summary;
    return finish("done", complete ? "evaluated (its model existed)" : "");
  } catch (const std::exception& e) {
    return finish("failed", e.what());
  }
}

}  // namespace scr
