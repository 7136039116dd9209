// scr bench scenes: train and evaluate every scene of a root (or a list), then the paper's Table 1 over them;
// locally one scene after another, or as a Slurm job array (--slurm). Built only with LibTorch. The work is the
// engine's: the plan and folder (batch/scenes_plan.h), one scene's task (batch/scene_task.h), the table
// (batch/collect.h, eval/scenes_table.h), the Slurm script and squeue (batch/slurm.h); this file parses the
// flags and prints progress.
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <thread>

#include "batch/collect.h"
#include "batch/process.h"
#include "batch/scene_status.h"
#include "batch/scene_task.h"
#include "batch/scenes_plan.h"
#include "batch/slurm.h"
#include "cli.h"
#include "core/error.h"
#include "core/progress.h"
#include "train/run_training.h"
#include "train_args.h"

namespace scr::cli {
namespace {

std::atomic<int> g_signal{0};
void on_stop_signal(int signal) { g_signal = signal; }
bool stop_signalled() { return g_signal != 0; }

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string pct(double share) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f %%", 100 * share);
  return b;
}

// "4.5 % within 5 cm / 5 deg, median 3.40 deg, 17.0 cm (200 frames)"
std::string describe_summary(const PoseSummary& s) {
  char b[200];
  std::snprintf(b, sizeof b, "%s within %g cm / %g deg, median %.2f deg, %.1f cm (%d frames)",
                pct(s.within_share).c_str(), 100 * s.thresholds.translation_m, s.thresholds.rotation_deg,
                s.median_rotation_deg, 100 * s.median_translation_m, s.frames);
  return b;
}

// Prints one scene task's events: its messages, a progress bar for training and one for the evaluation, each
// with the whole run's ETA (scenes_eta_s) when `scenes_after` scenes follow it.
class SceneProgress {
 public:
  SceneProgress(std::string label, int scenes_after, std::vector<double> done_s, double eval_guess_s)
      : label_(std::move(label)),
        scenes_after_(scenes_after),
        done_s_(std::move(done_s)),
        eval_guess_s_(eval_guess_s),
        t0_(Clock::now()) {}

  void operator()(const SceneTaskEvent& ev) {
    switch (ev.kind) {
      case SceneTaskEvent::Kind::kMessage:
        end_bar();
        std::fprintf(stderr, "%s: %s\n", label_.c_str(), ev.message.c_str());
        break;
      case SceneTaskEvent::Kind::kTrainStep: {
        if (!train_bar_) train_bar_ = std::make_unique<ProgressBar>(label_ + " train", ev.train.total_steps);
        char extra[160];
        std::snprintf(extra, sizeof extra, "loss %.4f m%s", ev.train.loss,
                      overall(ev.train.eta_s + eval_guess_s_).c_str());
        train_bar_->set_rate(ev.train.steps_per_s);
        train_bar_->set_elapsed(ev.train.elapsed_s);
        train_bar_->update(ev.train.step, extra);
        break;
      }
      case SceneTaskEvent::Kind::kValidation:
        end_bar();
        std::fprintf(stderr, "%s: %s\n", label_.c_str(), describe_validation(ev.train).c_str());
        break;
      case SceneTaskEvent::Kind::kEvalFrame: {
        if (train_bar_) end_bar();
        if (!eval_bar_) {
          eval_bar_ = std::make_unique<ProgressBar>(label_ + " eval", ev.total);
          eval_t0_ = Clock::now();
        }
        if (ev.done == 0) break;
        const double per_frame = seconds_since(eval_t0_) / std::max(1, ev.done);
        eval_bar_->update(ev.done, overall((ev.total - ev.done) * per_frame));
        break;
      }
    }
  }
  void end_bar() {
    if (train_bar_) train_bar_->finish();
    train_bar_.reset();
    if (eval_bar_) eval_bar_->finish();
    eval_bar_.reset();
  }

 private:
  // "  all scenes: ETA 1:23:00", or "" for the last scene (its own ETA is the bar's).
  std::string overall(double current_remaining_s) const {
    if (scenes_after_ <= 0) return "";
    const double eta = scenes_eta_s(scenes_after_, seconds_since(t0_), current_remaining_s, done_s_);
    return "  all scenes: ETA " + format_duration(eta);
  }
  std::string label_;
  int scenes_after_;
  std::vector<double> done_s_;
  double eval_guess_s_;
  Clock::time_point t0_, eval_t0_;
  std::unique_ptr<ProgressBar> train_bar_, eval_bar_;
};

// Prints the table and where it was written; 0 when every scene is done, 1 otherwise (naming the others).
int report_table(const ScenesPlan& plan, const fs::path& out) {
  const ScenesTable table = collect_scenes(plan, out);
  const std::vector<fs::path> files = write_scenes_table(out, table);
  std::printf("\n%s\nwrote %s, %s, %s\n", format_scenes_markdown(table).c_str(), files[0].c_str(), files[1].c_str(),
              files[2].c_str());
  int not_done = 0;
  for (const SceneTableRow& r : table.rows) {
    if (r.state == SceneState::kDone) continue;
    ++not_done;
    std::fprintf(stderr, "scr bench scenes: %s %s: %s\n", r.name.c_str(), to_string(r.state).c_str(),
                 r.message.c_str());
  }
  if (not_done)
    std::fprintf(stderr, "scr bench scenes: %d of %zu scenes have no result (the table holds the others)\n", not_done,
                 table.rows.size());
  return not_done ? 1 : 0;
}

// The scene options of a plan: those of every command that reads scenes, without --resolution.
ScenesPlan make_plan(const Args& args, const fs::path& source, const TrainOptions& train) {
  ScenesPlan p;
  p.source = fs::absolute(source).lexically_normal();
  p.scenes = find_scenes(source);
  p.train = train.to_json();
  p.scene = scene_options_from(args);
  p.scene.cache_dir = fs::absolute(p.scene.cache_dir);  // tasks may start in another folder
  if (!p.scene.config_file.empty()) p.scene.config_file = fs::absolute(p.scene.config_file);
  p.eval_frames = args.get_int("frames", 0, 100000000);
  p.eval_seed = args.get_u64("eval-seed");
  return p;
}

int run_task(const ScenesPlan& plan, const fs::path& out, int index) {
  std::string slurm_task;
  if (const char* job = std::getenv("SLURM_ARRAY_JOB_ID"))
    if (const char* task = std::getenv("SLURM_ARRAY_TASK_ID")) slurm_task = std::string(job) + "_" + task;
  if (index < 0 || static_cast<size_t>(index) >= plan.scenes.size())
    throw UsageError("--task-index " + std::to_string(index) + ": the plan in " + plan_file(out).string() + " has " +
                     std::to_string(plan.scenes.size()) + " scenes (0 to " + std::to_string(plan.scenes.size() - 1) +
                     ")");
  const std::string name = plan.scenes[index].name;
  SceneProgress progress(name, 0, {}, 0);
  SceneTaskOptions to;
  to.slurm_task = slurm_task;
  to.on_event = [&](const SceneTaskEvent& ev) { progress(ev); };
  to.should_stop = stop_signalled;
  const SceneTaskResult r = run_scene_task(plan, out, static_cast<size_t>(index), to);
  progress.end_bar();
  if (r.state == "done") {
    std::printf("%s: %s: %s\n", name.c_str(), r.message.empty() ? "done" : r.message.c_str(),
                describe_summary(r.summary).c_str());
    return 0;
  }
  std::fprintf(stderr, "scr bench scenes: %s: %s: %s\n", name.c_str(), r.state.c_str(), r.message.c_str());
  return r.state == "stopped" ? 128 + (g_signal != 0 ? g_signal.load() : SIGINT) : 1;
}

int run_local(const ScenesPlan& plan, const fs::path& out, bool force) {
  std::vector<double> done_s, eval_s;
  const auto t_all = Clock::now();
  const int n = static_cast<int>(plan.scenes.size());
  for (int i = 0; i < n && !stop_signalled(); ++i) {
    const std::string name = plan.scenes[i].name;
    char label[160];
    std::snprintf(label, sizeof label, "[%d/%d] %s", i + 1, n, name.c_str());
    double eval_guess = 0;
    for (double s : eval_s) eval_guess += s / eval_s.size();
    SceneProgress progress(label, n - 1 - i, done_s, eval_guess);
    SceneTaskOptions to;
    to.force = force;
    to.on_event = [&](const SceneTaskEvent& ev) { progress(ev); };
    to.should_stop = stop_signalled;
    const auto t0 = Clock::now();
    const SceneTaskResult r = run_scene_task(plan, out, static_cast<size_t>(i), to);
    progress.end_bar();
    const double wall = seconds_since(t0);
    if (r.state == "done" && (r.trained || r.evaluated)) {
      done_s.push_back(wall);
      if (std::isfinite(r.eval_s)) eval_s.push_back(r.eval_s);
    }
    if (r.state == "done" && (r.trained || r.evaluated)) {
      std::printf("%s: done in %s (training %s, evaluation %s): %s\n", label, format_duration(wall).c_str(),
                  std::isfinite(r.train_s) ? format_duration(r.train_s).c_str() : "none",
                  std::isfinite(r.eval_s) ? format_duration(r.eval_s).c_str() : "none",
                  describe_summary(r.summary).c_str());
    } else if (r.state == "done") {
      std::printf("%s: %s: %s\n", label, r.message.c_str(), describe_summary(r.summary).c_str());
    } else {
      std::printf("%s: %s: %s\n", label, r.state.c_str(), r.message.c_str());
    }
    std::fflush(stdout);
  }
  std::printf("all scenes: %s\n", format_duration(seconds_since(t_all)).c_str());
  const int rc = report_table(plan, out);
  if (stop_signalled()) {
    std::fprintf(stderr, "scr bench scenes: stopped; the same command resumes (done scenes are not redone)\n");
    return 128 + g_signal.load();
  }
  return rc;
}

SlurmOptions slurm_options_from(const Args& args) {
  SlurmOptions o;
  if (!args.get("slurm-config").empty())
    o.merge_json(load_json_file(args.get("slurm-config")), args.get("slurm-config"));
  apply_field_flags(args, slurm_option_fields(), o);
  for (const std::string& a : args.get_all("sbatch-arg")) o.sbatch_args.push_back(a);
  try {
    o.check();
  } catch (const Error& e) {
    throw UsageError(e.what());
  }
  return o;
}

// Waits for the job's tasks to leave the queue, printing their states (squeue) when they change.
void wait_for_job(const std::string& job, const SlurmOptions& o) {
  std::string shown;
  const auto t0 = Clock::now();
  int failures = 0;
  while (!stop_signalled()) {
    std::vector<SlurmTaskState> tasks;
    try {
      tasks = query_slurm_job(job);
      failures = 0;
    } catch (const Error& e) {
      // A busy controller may not answer once; three failures in a row end the waiting.
      if (++failures >= 3) throw;
      std::fprintf(stderr, "scr bench scenes: %s (trying again)\n", e.what());
      std::this_thread::sleep_for(std::chrono::duration<double>(o.poll_s));
      continue;
    }
    const std::string now = describe_task_states(tasks);
    if (now != shown) {
      std::string detail;
      for (const SlurmTaskState& t : tasks) detail += "  " + t.task + " " + t.state;
      std::printf("[%s] slurm job %s: %s (squeue)%s\n", format_duration(seconds_since(t0)).c_str(), job.c_str(),
                  now.c_str(), detail.empty() ? "" : (":" + detail).c_str());
      std::fflush(stdout);
      shown = now;
    }
    if (tasks.empty()) return;
    std::this_thread::sleep_for(std::chrono::duration<double>(o.poll_s));
  }
}

int run_slurm(const ScenesPlan& plan, const fs::path& out, const Args& args) {
  const SlurmOptions o = slurm_options_from(args);
  const fs::path binary = o.scr_binary.empty() ? self_executable() : fs::path(o.scr_binary);
  std::vector<std::string> names;
  for (const SceneEntry& s : plan.scenes) names.push_back(s.name);
  const std::string script = slurm_array_script(o, out, names, binary);
  const fs::path script_file = out / "slurm" / "scenes.sbatch";
  write_file_atomic(script_file, script);
  std::error_code ec;
  fs::create_directories(out / "slurm" / "logs", ec);
  if (ec) fail((out / "slurm" / "logs").string(), "cannot create the tasks' log folder (" + ec.message() + ")");
  fs::permissions(script_file, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add, ec);
  std::printf("wrote %s (%zu array tasks, one per scene)\n", script_file.c_str(), names.size());
  if (args.has("dry-run")) {
    std::printf("%s", script.c_str());
    return 0;
  }
  if (!find_on_path("sbatch"))
    fail("sbatch", "not found on PATH: submit " + script_file.string() +
                       " with sbatch on the cluster (or pass --dry-run to only write it); then scr bench scenes "
                       "--collect --out " +
                       out.string());
  const std::string job = submit_slurm_script(script_file);
  save_json_file(
      out / "slurm" / "job.json",
      Json{{"job_id", job}, {"script", script_file.string()}, {"submitted", utc_now_iso()}, {"scenes", names}});
  std::printf("submitted slurm job %s: %zu tasks; logs in %s\n", job.c_str(), names.size(),
              (out / "slurm" / "logs").c_str());
  if (!args.has("wait")) {
    std::printf("squeue -j %s shows them; when they are done: scr bench scenes --collect --out %s\n", job.c_str(),
                out.c_str());
    return 0;
  }
  const auto t0 = Clock::now();
  wait_for_job(job, o);
  if (stop_signalled()) {
    std::fprintf(stderr,
                 "scr bench scenes: stopped waiting; job %s goes on (scancel %s stops it; scr bench scenes --collect "
                 "--out %s builds the table)\n",
                 job.c_str(), job.c_str(), out.c_str());
    return 128 + g_signal.load();
  }
  std::printf("slurm job %s: all tasks left the queue after %s\n", job.c_str(),
              format_duration(seconds_since(t0)).c_str());
  return report_table(plan, out);
}

int cmd_bench_scenes(int argc, char** argv) {
  Args args("bench scenes",
            "Train and evaluate every scene of a root folder (7-Scenes, 12-Scenes, TUM RGB-D, your own) "
            "or of a list file, then write the paper's Table 1 over them (per scene, Average, Complete; Markdown, CSV, "
            "JSON): one scene after another here, or as a Slurm job array (--slurm). Resumable: a scene whose model "
            "and evaluation exist is not redone.");
  args.positional("ROOT", "a folder of scenes (found up to 3 levels down) or a list file, one scene folder a line",
                  false)
      .option("out", "DIR",
              "the bench folder: plan.json, scenes/<name>/{model,eval,status.json}, table.{md,csv,json}, slurm/")
      .flag("force", "train and evaluate every scene again, and let a changed plan replace the one in DIR")
      .option("frames", "N", "test frames evaluated per scene, evenly spaced (0 = all)", "0")
      .option("eval-seed", "N", "the solver's base seed (as scr eval --seed)", "1")
      .option("task-index", "I",
              "run only scene I of DIR's plan.json (what each Slurm array task runs; no ROOT, no training options)")
      .flag("collect", "only build the table from what DIR's tasks left (failed and missing scenes are named)");
  add_train_options(args);
  args.section("scene options (every scene)");
  add_scene_options(args, false);
  args.section("Slurm (with --slurm)");
  args.flag("slurm", "write an sbatch job-array script (one task per scene) to DIR/slurm/scenes.sbatch and submit it")
      .flag("dry-run", "with --slurm: only write the script (and print it)")
      .flag("wait", "with --slurm: wait for the tasks, showing their states (squeue), then build the table")
      .option("slurm-config", "FILE", "Slurm options as JSON (the keys below, and \"sbatch_args\": [...]); flags win");
  const SlurmOptions slurm_defaults;
  add_field_flags(args, slurm_option_fields(), &slurm_defaults);
  args.repeatable("sbatch-arg", "OPTION", "one more #SBATCH line, e.g. --account=myproject");
  args.note(
      "Each Slurm task runs `scr bench scenes --out DIR --task-index I`: the command this one runs for scene I "
      "when it runs here. Ctrl-C or SIGTERM checkpoints the scene in training; the same command resumes. "
      "Exit status 1 when a scene failed or has no result (the table holds the others). docs/scenes.md.");
  if (!args.parse(argc, argv)) return 0;
  if (args.get("out").empty()) throw UsageError("--out DIR is required");
  const fs::path out = fs::absolute(args.get("out")).lexically_normal();
  const bool task = args.has("task-index");
  const bool collect = args.has("collect");
  const bool root = !args.positionals().empty();
  if (task + collect + root != 1)
    throw UsageError("give ROOT (a new or resumed bench), or --task-index I, or --collect (with --out DIR)");
  if (!args.has("slurm")) {
    std::vector<std::string> slurm_only = {"dry-run", "wait", "slurm-config", "sbatch-arg"};
    for (const auto& f : slurm_option_fields()) slurm_only.push_back(f.flag);
    for (const std::string& f : slurm_only)
      if (args.has(f)) throw UsageError("--" + f + " goes with --slurm");
  }
  if (!root) {
    // A task or the collect step runs from the plan: options given here would be ignored.
    std::vector<std::string> given;
    for (const char* f : {"preset", "config", "no-augment", "input", "frames", "eval-seed", "force", "slurm",
                          "scene-config", "registration", "cache", "no-cache", "skip-bad-frames"})
      if (args.has(f)) given.push_back(f);
    for (const auto& f : train_option_fields())
      if (*f.flag && args.has(f.flag)) given.push_back(f.flag);
    if (!given.empty())
      throw UsageError("--" + given[0] + ": --task-index and --collect take every option from " +
                       plan_file(out).string());
  }
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  if (collect) return report_table(load_plan(out), out);
  if (task) return run_task(load_plan(out), out, args.get_int("task-index", 0, 1000000));

  const TrainOptions train = train_options_from(args);
  const ScenesPlan plan = make_plan(args, args.positionals()[0], train);
  if (args.positionals().size() > 1) throw UsageError("give one ROOT (a folder or a list file)");
  save_plan(out, plan, args.has("force"));
  std::printf("%zu scenes from %s:", plan.scenes.size(), plan.source.c_str());
  for (const SceneEntry& s : plan.scenes) std::printf(" %s", s.name.c_str());
  std::printf("\nplan: %s\n", plan_file(out).c_str());
  std::fflush(stdout);  // before the progress on stderr
  if (args.has("slurm")) {
    if (args.has("force")) {
      // The tasks run from the plan alone: to redo every scene, its earlier results go first.
      for (const SceneEntry& s : plan.scenes) {
        std::error_code ec;
        const fs::path dir = scene_outputs(out, s.name).dir;
        if (fs::remove_all(dir, ec) > 0) std::printf("--force: removed %s\n", dir.c_str());
        if (ec) fail(dir.string(), "cannot remove it (" + ec.message() + ")");
      }
    }
    return run_slurm(plan, out, args);
  }
  return run_local(plan, out, args.has("force"));
}

Command reg_bench_scenes("bench scenes",
                         "train and evaluate many scenes (a root or a list), locally or as a Slurm job array, and "
                         "write the paper's Table 1 over them",
                         cmd_bench_scenes);

}  // namespace
}  // namespace scr::cli
