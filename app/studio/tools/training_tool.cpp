#include "training_tool.h"

#include <cstdio>

#include "args.h"
#include "core/json_io.h"
#include "core/text.h"
#include "data/coordinate_cache.h"
#include "net/model.h"
#include "train/metrics_log.h"

namespace scr::studio {
namespace {

using Clock = std::chrono::steady_clock;

fs::path default_model_dir(const std::string& scene_name) {
  return default_cache_dir() / "studio" / (scene_name + "-model");
}

void set_text(char* buffer, size_t size, const std::string& text) { std::snprintf(buffer, size, "%s", text.c_str()); }

}  // namespace

TrainingTool::TrainingTool(StudioContext& ctx)
    : StudioTool(ctx),
      snapshot_worker_([](const std::shared_ptr<const TrainSnapshot>& s, const std::function<bool()>&) {
        ui::PredictedFrame p = ui::localize_coords(s->predicted, s->camera, static_cast<uint64_t>(s->step) + 1);
        p.id = s->frame;
        p.step = s->step;
        p.ground_truth = s->ground_truth;
        return p;
      }) {
  last_snapshot_request_ = Clock::now();
}

TrainingTool::~TrainingTool() { shut_down(); }

void TrainingTool::start() {
  const TrainingToolOptions& o = ctx_.options.training;
  TrainOptions& t = ctx_.train_options;
  if (!o.config.empty()) {
    try {
      t.merge_json(load_json_file(o.config), o.config.string());
      state_.preset = t.preset == "paper" ? 0 : 1;
    } catch (const std::exception& e) {
      ctx_.notify(std::string("training config: ") + e.what(), true);
    }
  }
  for (const std::string& setting : o.settings) {
    try {
      cli::apply_field_setting(train_option_fields(), setting, t, "--train-set");
    } catch (const std::exception& e) {  // valid over the cpu preset (checked by the parser) but not this config
      ctx_.notify(e.what(), true);
    }
  }
  if (o.steps > 0) t.max_steps = o.steps;
  if (!o.out.empty()) set_text(state_.out_dir, sizeof state_.out_dir, o.out.string());
  if (!ctx_.options.model_dir.empty()) set_text(state_.model_dir, sizeof state_.model_dir, ctx_.options.model_dir);
  state_.replace = o.force;
}

void TrainingTool::on_scene_opened() {
  // The model folder follows the scene while it is the default one (the user's own folder stays).
  const std::string now = default_model_dir(ctx_.summary.name).string();
  if (state_.out_dir[0] == 0 || default_out_dir_ == state_.out_dir)
    set_text(state_.out_dir, sizeof state_.out_dir, now);
  default_out_dir_ = now;
}

void TrainingTool::on_model_loaded() {
  if (session_) return;  // this tab's own run: its curves are the live ones
  // The loaded model's training, as its run logged it: the curves a run shows live.
  const fs::path file = ctx_.model_dir / "metrics.jsonl";
  MetricsLog log;
  try {
    log = read_metrics_log(file);
  } catch (const std::exception& e) {
    ctx_.notify(e.what(), true);
    return;
  }
  history_ = {};
  for (const MetricsLogRow& r : log.rows) {
    TrainEvent e;
    e.kind = r.validation ? TrainEvent::Kind::kValidation : TrainEvent::Kind::kStep;
    e.step = r.step;
    e.total_steps = r.step;
    e.epoch = r.epoch;
    e.elapsed_s = r.elapsed_s;
    e.loss = r.loss;
    e.learning_rate = r.learning_rate;
    e.steps_per_s = r.steps_per_s;
    e.validation = {r.val_frames, r.val_median_coord_error_m, r.val_within_share, r.val_median_rotation_deg,
                    r.val_median_translation_m};
    ui::apply_event(history_, e);
  }
  history_.total_steps = history_.last_step;
  history_.eta_s = 0;
  TrainEvent note;
  note.kind = TrainEvent::Kind::kMessage;
  note.message = log.rows.empty() ? "no recorded curves: " + file.string() + " is missing or empty"
                                  : "the recorded curves of " + file.string() + " (" +
                                        count_of(static_cast<long long>(log.rows.size()), "row") + ")";
  ui::apply_event(history_, note);
}

void TrainingTool::update() {
  drain();
  if (ctx_.options.training.start && !started_ && ctx_.scene && history_.outcome.empty()) start_training();
}

void TrainingTool::drain() {
  if (!session_) return;
  while (auto e = session_->poll()) apply_event(history_, *e);
  const auto now = Clock::now();
  if (session_->running() && now - last_snapshot_request_ > std::chrono::seconds(3)) {
    session_->request_snapshot();
    last_snapshot_request_ = now;
  }
  auto s = session_->snapshot();
  if (s && static_cast<uint64_t>(s->step) != snapshot_step_) {
    snapshot_step_ = static_cast<uint64_t>(s->step);
    snapshot_ = s;
    snapshot_worker_.request(s);
    if (!ctx_.browsed_since_training) ctx_.host->browse_to(s->frame, false);
  }
  if (copy_job_.valid() && copy_job_.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
    std::string m = copy_job_.get();
    ctx_.notify(m, m.rfind("copy checkpoint:", 0) == 0);
  }
}

std::shared_ptr<const ui::PredictedFrame> TrainingTool::take_snapshot_prediction() {
  if (snapshot_worker_.version() == snapshot_version_) return nullptr;
  uint64_t v = 0;
  auto p = snapshot_worker_.result(&v);
  snapshot_version_ = v;
  return p;
}

void TrainingTool::start_training() {
  started_ = true;
  if (!ctx_.scene) {
    ctx_.notify("training: open a scene first", true);
    return;
  }
  if (running()) return;
  TrainRequest req;
  req.scene_dir = ctx_.scene->dir();
  req.scene = ctx_.scene->options();  // its pose files (--poses); the resolution is the training's
  req.options = ctx_.train_options;
  req.out_dir = state_.out_dir[0] ? fs::path(state_.out_dir) : default_model_dir(ctx_.summary.name);
  req.resume = state_.resume;
  req.force = state_.replace;  // else a folder that holds a model is refused (the session's message says so)
  try {
    // A resume continues the options the run recorded (its length and schedule), as `scr train --resume` does.
    if (req.resume)
      if (std::optional<TrainOptions> recorded = recorded_train_options(req.out_dir)) {
        req.options = *recorded;
        ctx_.notify("resuming with the options the run in " + req.out_dir.string() + " recorded", false);
      }
    req.options.check();
    device_ = resolve_device(req.options.device);
    session_.reset();
    session_ = std::make_unique<TrainingSession>(req);
    history_ = {};
    snapshot_.reset();
    snapshot_step_ = static_cast<uint64_t>(-1);
    session_->start();
    ctx_.browsed_since_training = false;
    last_snapshot_request_ = Clock::now();
    ctx_.notify("training into " + req.out_dir.string(), false);
  } catch (const std::exception& e) {
    ctx_.notify(std::string("training: ") + e.what(), true);
    history_.outcome = std::string("failed: ") + e.what();
  }
}

void TrainingTool::stop_training() {
  if (session_) session_->stop();
}

void TrainingTool::shut_down() { stop_training(); }

void TrainingTool::copy_checkpoint(const std::string& to) {
  if (!session_ || to.empty()) {
    ctx_.notify("copy checkpoint: give a folder", true);
    return;
  }
  const fs::path from = session_->request().out_dir;
  copy_job_ = std::async(std::launch::async, [from, to]() -> std::string {
    try {
      fs::create_directories(to);
      int n = 0;
      for (const char* name : {"model.json", "weights.pt", "checkpoint.pt", "train_state.json", "metrics.jsonl"})
        if (fs::exists(from / name)) {
          fs::copy_file(from / name, fs::path(to) / name, fs::copy_options::overwrite_existing);
          ++n;
        }
      return "copied " + std::to_string(n) + " files of the latest checkpoint to " + to;
    } catch (const std::exception& e) {
      return std::string("copy checkpoint: ") + e.what();
    }
  });
}

void TrainingTool::draw() {
  ui::TrainingView view;
  view.has_scene = ctx_.scene.has_value();
  view.running = running();
  view.paused = session_ && session_->state() == Job::State::kPaused;
  view.history = &history_;
  view.model_loading = ctx_.model_loading;
  if (ctx_.model) {
    char buf[300];
    std::snprintf(buf, sizeof buf, "model: %s (%s, %.2fM parameters, input %dx%d)", ctx_.model_dir.c_str(),
                  ctx_.model->device().c_str(), ctx_.model->parameter_count() / 1e6, ctx_.model->config().input_width,
                  ctx_.model->config().input_height);
    view.model_status = buf;
  } else {
    view.model_status = view.model_loading         ? "loading model ..."
                        : ctx_.model_error.empty() ? "no model loaded"
                                                   : "model: " + ctx_.model_error;
  }
  if (snapshot_)
    view.snapshot_note = "snapshot: step " + std::to_string(snapshot_->step) + ", " + snapshot_->frame.name();
  view.notice = ctx_.notice;
  const ui::TrainingAction a = ui::draw_training_panel(view, ctx_.train_options, state_);
  if (a.start) start_training();
  if (a.pause && session_) session_->pause();
  if (a.resume && session_) session_->resume();
  if (a.stop && session_) session_->stop();
  if (a.load_model) ctx_.host->load_model(*a.load_model);
  if (a.copy_checkpoint) copy_checkpoint(*a.copy_checkpoint);
  if (a.show_snapshot_frame && snapshot_) ctx_.host->browse_to(snapshot_->frame, false);
}

bool TrainingTool::ready() const {
  if (!ctx_.options.training.start || !ctx_.scene) return true;
  if (running()) return false;
  if (!started_) return !history_.outcome.empty();  // (a start that failed has an outcome)
  if (history_.outcome.empty()) return false;
  return !(snapshot_ && snapshot_worker_.busy());
}

void TrainingTool::write_state(Json& j) const {
  j["training"] = {{"step_events", history_.step_events},
                   {"validation_events", history_.validation_events},
                   {"last_step", history_.last_step},
                   {"outcome", history_.outcome},
                   {"messages", std::vector<std::string>(history_.messages.begin(), history_.messages.end())}};
}

std::string TrainingTool::waiting_for() const { return running() ? " training" : ""; }

}  // namespace scr::studio
