// TrainingSession (engine/train/training_session.h): a run's parts (train/training_parts.h) put together,
// on the session's job thread.

#include <algorithm>
#include <chrono>
#include <exception>
#include <fstream>
#include <optional>

#include "core/error.h"
#include "core/memory.h"
#include "core/option_fields.h"
#include "core/progress.h"
#include "core/text.h"
#include "net/bench.h"
#include "net/torch_compat.h"
#include "train/time_budget.h"
#include "train/training_parts.h"

namespace scr {
namespace {

using Clock = std::chrono::steady_clock;

void append_line(const fs::path& path, const Json& j) {
  std::ofstream out(path, std::ios::app);
  out << j.dump() << '\n';
}

}  // namespace

TrainingSession::TrainingSession(TrainRequest request) : request_(std::move(request)) {}

TrainingSession::~TrainingSession() {
  job_.request_stop();
  job_.join();
}

void TrainingSession::start() {
  request_.options.check();
  job_.start([this](Job& job) {
    try {
      run(job);
    } catch (const std::exception& e) {
      TrainEvent ev;
      ev.kind = TrainEvent::Kind::kFailed;
      ev.message = e.what();
      events_.push(ev);
      throw;
    }
  });
}

void TrainingSession::pause() { job_.pause(); }
void TrainingSession::resume() { job_.resume(); }
void TrainingSession::stop() { job_.request_stop(); }
void TrainingSession::wait() { job_.join(); }

std::shared_ptr<const TrainSnapshot> TrainingSession::snapshot() const {
  std::lock_guard<std::mutex> lock(snapshot_mutex_);
  return snapshot_;
}

void TrainingSession::publish(std::shared_ptr<const TrainSnapshot> s) {
  std::lock_guard<std::mutex> lock(snapshot_mutex_);
  snapshot_ = std::move(s);
}

// One run, from the model folder's preparation to the last event: its scene, frames and start (open), then the
// first phase (the whole network on augmented batches), the head phase where there is one, and the run's
// closing records (finish). TrainingSession::run holds the folder's lock around it.
class TrainingSession::Run {
 public:
  Run(TrainingSession& session, Job& job)
      : session_(session),
        job_(job),
        o_(session.request_.options),
        request_(session.request_),
        out_(session.request_.out_dir),
        clock_(request_.clock ? request_.clock
                              : [] { return std::chrono::duration<double>(Clock::now().time_since_epoch()).count(); }),
        message_fn_([this](const std::string& text) { message(text); }),
        should_stop_([this] { return job_.should_stop(); }) {}

  void run() {
    training::prepare_model_folder(request_, message_fn_);  // --force for a folder with a model; leftovers
    if (!open()) return;
    describe();
    make_checkpointer();
    bool stopped = first_phase();
    if (stopped) save_checkpoint(0, false);
    int64_t head_steps = 0;
    if (!stopped && o_.head_phase()) head_steps = head_phase(stopped);
    finish(head_steps, stopped);
  }

 private:
  using MessageFn = training::MessageFn;

  void message(const std::string& text) {
    TrainEvent ev;
    ev.kind = TrainEvent::Kind::kMessage;
    ev.message = text;
    push(ev);
  }
  void push(const TrainEvent& ev) { session_.events_.push(ev); }
  double seconds_since_start() const { return clock_() - t0_; }
  double epoch_at(int64_t step) const { return static_cast<double>(step) * o_.views_per_step() / n_frames_; }

  // The scene, its training frames, the model and optimiser to start from, the time budget or the steps. False
  // when there is nothing to train: stopped while loading, or a resumed run that is complete (with its event).
  bool open() {
    using namespace training;
    SceneOptions so = request_.scene;
    so.width = o_.model.input_width;
    so.height = o_.model.input_height;
    scene_.emplace(Scene::open(request_.scene_dir, so));
    message("ground truth: " + scene_->ground_truth().label());
    store_ = load_training_frames(*scene_, o_, should_stop_, message_fn_);
    if (store_->stopped()) return false;  // stopped while loading
    n_frames_ = static_cast<int64_t>(store_->size());
    total_ = o_.total_steps(n_frames_);
    start_.emplace(start_run(request_, *store_, message_fn_));
    step_ = start_->step;
    // A time budget fits the run's length as it goes (train/time_budget.h); without one the length is fixed.
    // The head phase, when there is one, takes the budget's last head_minutes.
    if (o_.minutes > 0) {
      const double first_phase_s = (o_.minutes - (o_.head_phase() ? o_.head_minutes : 0.0)) * 60.0;
      budget_.emplace(first_phase_s, start_->elapsed_s, step_, std::max(total_, step_ + 1));
      total_ = budget_->plan(step_, 0.0);
      message("time budget " + format_number(o_.minutes) + " min" +
              (o_.head_phase() ? " (the head phase's " + format_number(o_.head_minutes) + " min included)" : "") +
              (start_->elapsed_s > 0 ? ", " + format_duration(start_->elapsed_s) + " used before the resume" : "") +
              ": the steps follow from the step rate, measured from step " +
              std::to_string(step_ + TimeBudget::kSkipSteps) + " on");
    } else if (step_ > total_) {
      fail((out_ / start_->checkpoint_set / "train_state.json").string(),
           "the checkpoint is at step " + std::to_string(step_) + ", past this run's " + std::to_string(total_) +
               " steps: ask for more (--steps) to go on, or train into a new folder");
    }
    // A resumed run with nothing left under these options (its steps or budget, and its head phase): done.
    const bool first_phase_done = budget_ ? budget_->spent(0.0) : step_ >= total_;
    if (start_->resumed && first_phase_done && (!o_.head_phase() || start_->head_steps > 0)) {
      message("the run in " + out_.string() + " is complete (step " + std::to_string(step_) +
              (start_->head_steps > 0 ? " and " + std::to_string(start_->head_steps) + " head steps" : "") +
              "): nothing to train");
      TrainEvent done;
      done.kind = TrainEvent::Kind::kFinished;
      done.step = done.total_steps = step_ + start_->head_steps;
      push(done);
      return false;
    }
    return true;
  }

  // The model's layout and precision, and what the run trains: device, size, frames, steps, the network.
  void describe() {
    Model& model = start_->model;
    model.set_channels_last(o_.channels_last);
    model.set_precision(o_.precision);  // throws for bf16 on a CPU without it (the options' check cannot know)
    const Model::Impl& impl = *model.impl();
    message("precision " + describe_precision(o_.precision, model.precision()));
    message("device " + model.device() + " (LibTorch " + net::compat::torch_version() + "), " +
            std::to_string(model.parameter_count()) + " parameters (" +
            std::to_string(model.parameter_count() * 4 / (1024 * 1024)) + " MB), " + std::to_string(store_->size()) +
            " frames, " +
            (budget_ ? "steps fitted to " + format_number(o_.minutes) + " min" : std::to_string(total_) + " steps") +
            (o_.head_phase() && !budget_ ? " and " + std::to_string(o_.head_steps) + " head steps" : ""));
    message("network " + impl.config.architecture + ": " + std::to_string(impl.config.input_width) + "x" +
            std::to_string(impl.config.input_height) + " in, " + std::to_string(impl.config.output_width()) + "x" +
            std::to_string(impl.config.output_height()) + " out (stride " +
            std::to_string(impl.config.output_stride()) + "), receptive field " +
            std::to_string(impl.net->receptive_field_px()) + " px (" +
            format_fixed(100.0 * impl.net->receptive_field_px() / impl.config.input_height, "%.0f") +
            " % of the input's height)");
  }

  // The checkpoints' writer with what the model is for (`scr eval`, `scr localize` and the Studio compare it
  // with what they are given), the run's clock, the validation frame of the snapshots.
  void make_checkpointer() {
    const FrameStore& frames = *store_;
    TrainingScene trained_on;
    trained_on.name = scene_->name();
    trained_on.has_camera = true;
    trained_on.camera = scene_->full_camera();
    trained_on.has_box = frames.coordinate_min().allFinite() && frames.coordinate_max().allFinite();
    if (trained_on.has_box) trained_on.box_min = frames.coordinate_min(), trained_on.box_max = frames.coordinate_max();
    Json extra = {{"train", o_.to_json()},
                  {"scene", scene_->dir().string()},
                  {"training_scene", trained_on.to_json()},
                  {"ground_truth", scene_->ground_truth().to_json()}};
    if (!start_->init_record.empty()) extra["init_model"] = start_->init_record;  // provenance, not an option
    checkpointer_.emplace(out_, extra, o_.to_json(), start_->checkpoint_set);
    t0_ = clock_();
    metrics_ = out_ / "metrics.jsonl";
    // The set of the last checkpoint and its step: a stop right after a periodic checkpoint (or before the
    // first step of a resumed run) has nothing new to write.
    saved_set_ = start_->checkpoint_set.empty() ? fs::path() : out_ / start_->checkpoint_set;
    saved_step_ = saved_set_.empty() ? -1 : step_;
    snapshot_source_.emplace(scene_->load(scene_->frames(Split::kTest)[0]));
  }

  // The budget's record in model.json and the log: what it was, what it used and the steps that fitted.
  Json budget_record(double session_s, int64_t head_steps) const {
    Json r = {{"minutes", o_.minutes},
              {"used_s", start_->elapsed_s + session_s},
              {"steps", step_},
              {"steps_per_s", budget_ ? budget_->steps_per_s() : 0.0}};
    if (o_.head_phase()) r["head_minutes"] = o_.head_minutes, r["head_steps"] = head_steps;
    return r;
  }

  void save_checkpoint(int64_t head_steps, bool complete) {
    if (step_ != saved_step_ || head_steps > 0) {
      const double session_s = seconds_since_start();
      if (budget_) checkpointer_->set_extra("budget", budget_record(session_s, head_steps));
      saved_set_ = checkpointer_->save(start_->model, *start_->adam,
                                       {step_, total_, start_->elapsed_s + session_s, head_steps, complete});
      saved_step_ = step_;
    }
    TrainEvent ev;
    ev.kind = TrainEvent::Kind::kCheckpoint;
    ev.step = step_ + head_steps;
    ev.message = saved_set_.string();
    push(ev);
  }

  void validate_and_log(int64_t shown_step, int64_t shown_total, double epoch) {
    const Model& model = start_->model;
    const ValidationMetrics m = training::validate(*scene_, model, o_.validation_frames, should_stop_);
    model.impl()->net->train();
    TrainEvent ev;
    ev.kind = TrainEvent::Kind::kValidation;
    ev.step = shown_step;
    ev.total_steps = shown_total;
    ev.epoch = epoch;
    ev.elapsed_s = seconds_since_start();
    ev.validation = m;
    append_line(metrics_, {{"step", shown_step},
                           {"epoch", epoch},
                           {"elapsed_s", ev.elapsed_s},
                           {"val",
                            {{"frames", m.frames},
                             {"median_coord_error_m", m.median_coord_error_m},
                             {"within_share", m.within_share},
                             {"median_rotation_deg", m.median_rotation_deg},
                             {"median_translation_m", m.median_translation_m}}}});
    push(ev);
    session_.publish(training::make_snapshot(model, *snapshot_source_, shown_step));
  }

  // The means of the steps since the last log line, written to the log and sent as a kStep event.
  struct StepLog {
    double loss_sum = 0, angle_sum = 0;
    int n = 0;
    training::TimeSplit split;
  };
  void log_steps(StepLog& log, double lr, double rate, double elapsed, double epoch) {
    TrainEvent ev;
    ev.kind = TrainEvent::Kind::kStep;
    ev.step = step_;
    ev.total_steps = total_ + (o_.head_phase() ? o_.head_steps : 0);
    ev.epoch = epoch;
    ev.loss = log.loss_sum / log.n;
    ev.ray_angle_px = log.angle_sum / log.n;
    ev.learning_rate = lr;
    ev.steps_per_s = rate;
    ev.elapsed_s = elapsed;
    ev.eta_s = (ev.total_steps - step_) / std::max(1e-9, rate);
    if (budget_) {
      ev.budget_s = o_.minutes * 60.0;
      ev.used_s = start_->elapsed_s + elapsed;
      ev.eta_s = std::max(0.0, ev.budget_s - ev.used_s);
    }
    Json line = {{"step", step_}, {"epoch", epoch},      {"loss", ev.loss},
                 {"lr", lr},      {"steps_per_s", rate}, {"elapsed_s", elapsed}};
    if (o_.ray_angle_weight > 0) line["ray_angle_px"] = ev.ray_angle_px;
    // Mean seconds per step: waiting for the loader, the batch to the device, forward + backward (with the
    // replicas' gradient sum), the Adam step, the replicas' weight copies.
    const training::TimeSplit& s = log.split;
    line["step_time_s"] = {{"wait", s.wait / log.n},
                           {"prepare", s.prepare / log.n},
                           {"forward_backward", s.forward_backward / log.n},
                           {"optimiser", s.optimiser / log.n},
                           {"sync", s.sync / log.n}};
    append_line(metrics_, line);
    push(ev);
    log = StepLog{};
  }

  // The first phase: the whole network on augmented batches, to the budget or the steps; true when stopped.
  bool first_phase() {
    using namespace training;
    Model::Impl& impl = *start_->model.impl();
    torch::optim::Adam& adam = *start_->adam;
    StepRunner runner(impl, o_, message_fn_);
    BatchLoader loader(*store_, o_, step_, impl.config.centre, /*pinned=*/impl.device.is_cuda());
    const int64_t first_step = step_;
    StepLog log;
    impl.net->train();
    while (step_ < total_) {
      job_.wait_while_paused();
      if (job_.should_stop()) break;
      auto t_step = Clock::now();
      auto lap = [&t_step](double& into) {  // seconds since the last lap, into `into`
        const auto now = Clock::now();
        into += std::chrono::duration<double>(now - t_step).count();
        t_step = now;
      };
      Batch b = loader.take();
      lap(log.split.wait);
      const double lr = o_.learning_rate_at(step_, total_, n_frames_);
      const LossParts loss_parts = runner.step(b, adam, lr, log.split, lap);
      const double loss_value = loss_parts.euclidean_m + o_.ray_angle_weight * loss_parts.ray_angle_px;
      if (!std::isfinite(loss_value))
        fail(out_.string(),
             "training diverged (loss is " + std::to_string(loss_value) + ") at step " + std::to_string(step_));
      ++step_;
      log.loss_sum += loss_parts.euclidean_m;
      log.angle_sum += loss_parts.ray_angle_px;
      ++log.n;
      const double elapsed = seconds_since_start();
      if (budget_) {
        const bool measured = budget_->measured();
        total_ = budget_->plan(step_, elapsed);
        if (!measured && budget_->measured())
          message("time budget: " + format_fixed(budget_->steps_per_s(), "%.1f") + " steps/s measured, about " +
                  std::to_string(total_) + " steps fit");
      }
      const double rate = (step_ - first_step) / std::max(1e-9, elapsed);
      const double epoch = epoch_at(step_);
      if (step_ % o_.log_every == 0 || step_ == total_) log_steps(log, lr, rate, elapsed, epoch);
      if (session_.snapshot_requested_.exchange(false))
        session_.publish(make_snapshot(start_->model, *snapshot_source_, step_));
      const bool last = step_ == total_;
      if ((o_.validate_every > 0 && step_ % o_.validate_every == 0) || last) validate_and_log(step_, total_, epoch);
      if (step_ % o_.checkpoint_every == 0 || last) save_checkpoint(0, last && !o_.head_phase());
    }
    return step_ < total_;
  }

  // The head phase: the encoder frozen, the head on a buffer of its features (train/head_phase.cpp). A stop
  // during it keeps the first phase's checkpoint, and a resume runs it again (`stopped`). Returns its steps
  // (0 when stopped).
  int64_t head_phase(bool& stopped) {
    using namespace training;
    Model::Impl& impl = *start_->model.impl();
    const double buffer_t0 = seconds_since_start();
    message("head phase: the encoder's features of " + std::to_string(o_.buffer_views) +
            " augmented views into a buffer, then the head on random pixels of it");
    FeatureBuffer buffer;
    {
      BatchLoader buffer_loader(*store_, o_, kBufferFirstStep, impl.config.centre, impl.device.is_cuda());
      buffer = fill_feature_buffer(impl, buffer_loader, o_.buffer_views, o_.batch_size, should_stop_);
    }
    const double buffer_s = seconds_since_start() - buffer_t0;
    message("buffer: " + std::to_string(buffer.size()) + " pixels of " + std::to_string(buffer.views) + " views (" +
            std::to_string(
                (buffer.size() * (buffer.features.defined() ? buffer.features.size(1) : 0) * (impl.bf16() ? 2 : 4) +
                 (1 << 20) - 1) >>
                20) +
            " MB) in " + format_duration(buffer_s));
    int64_t head_total = o_.head_steps;
    std::optional<TimeBudget> head_budget;
    if (budget_) {
      const double left_s = o_.minutes * 60.0 - (start_->elapsed_s + seconds_since_start());
      head_budget.emplace(std::max(0.0, left_s), 0.0, 0, std::max<int64_t>(1, o_.head_steps));
    }
    const double head_t0 = seconds_since_start();
    HeadStepRunner head(impl, o_);
    Rng rng(Rng::derive(o_.seed, 0x4EAD));
    double loss_sum = 0;
    int loss_n = 0;
    int64_t head_steps = 0;
    if (head_budget) head_total = head_budget->plan(0, 0.0);
    while (head_steps < head_total && buffer.size() > 0) {
      job_.wait_while_paused();
      if (job_.should_stop()) break;
      const double lr = o_.head_learning_rate_at(head_steps, head_total);
      const double loss = head.step(buffer, rng, lr);
      if (!std::isfinite(loss))
        fail(out_.string(), "the head phase diverged (loss is " + std::to_string(loss) + ") at its step " +
                                std::to_string(head_steps));
      ++head_steps;
      loss_sum += loss;
      ++loss_n;
      const double head_s = seconds_since_start() - head_t0;
      if (head_budget) head_total = head_budget->plan(head_steps, head_s);
      if (head_steps % o_.log_every == 0 || head_steps == head_total) {
        const double rate = head_steps / std::max(1e-9, head_s);
        TrainEvent ev;
        ev.kind = TrainEvent::Kind::kStep;
        ev.step = step_ + head_steps;
        ev.total_steps = step_ + head_total;
        ev.epoch = epoch_at(step_);
        ev.loss = loss_sum / loss_n;
        ev.learning_rate = lr;
        ev.steps_per_s = rate;
        ev.elapsed_s = seconds_since_start();
        ev.eta_s = (head_total - head_steps) / std::max(1e-9, rate);
        if (budget_) {
          ev.budget_s = o_.minutes * 60.0;
          ev.used_s = start_->elapsed_s + ev.elapsed_s;
          ev.eta_s = std::max(0.0, ev.budget_s - ev.used_s);
        }
        append_line(metrics_, {{"step", ev.step},
                               {"head_step", head_steps},
                               {"loss", ev.loss},
                               {"lr", lr},
                               {"steps_per_s", rate},
                               {"elapsed_s", ev.elapsed_s}});
        push(ev);
        loss_sum = 0;
        loss_n = 0;
      }
      if (session_.snapshot_requested_.exchange(false))
        session_.publish(make_snapshot(start_->model, *snapshot_source_, step_ + head_steps));
    }
    stopped = head_steps < head_total;
    if (stopped) {
      message("stopped in the head phase at its step " + std::to_string(head_steps) +
              ": the checkpoint is the first phase's; --resume runs the head phase again");
      return 0;
    }
    message("head phase: " + std::to_string(head_steps) + " steps of " + std::to_string(o_.head_batch) + " pixels in " +
            format_duration(seconds_since_start() - head_t0) + " after the buffer's " + format_duration(buffer_s));
    validate_and_log(step_ + head_steps, step_ + head_steps, epoch_at(step_));
    save_checkpoint(head_steps, true);
    return head_steps;
  }

  // The budget's outcome, the process's peak memory, the last event.
  void finish(int64_t head_steps, bool stopped) {
    if (budget_) {
      const double session_s = seconds_since_start();
      message("time budget " + format_number(o_.minutes) + " min: " + std::to_string(step_) + " steps" +
              (head_steps > 0 ? " and " + std::to_string(head_steps) + " head steps" : "") + " in " +
              format_duration(start_->elapsed_s + session_s) + " (" + format_fixed(budget_->steps_per_s(), "%.1f") +
              " steps/s measured)" + (stopped ? ", stopped before its end" : ""));
      append_line(
          metrics_,
          {{"step", step_ + head_steps}, {"elapsed_s", session_s}, {"budget", budget_record(session_s, head_steps)}});
    }
    // The process's peak resident memory (the frames kept, the step, LibTorch's pools), in the log and the
    // metrics.
    const FrameStore& frames = *store_;
    const int64_t peak = peak_resident_bytes();
    message("peak resident memory " + format_fixed(peak / double(1 << 30), "%.2f") + " GB (" +
            std::to_string(frames.resident_frames()) + " of " + std::to_string(frames.size()) +
            " training frames in memory, " + std::to_string(frames.reads()) + " frame reads from disk)");
    append_line(metrics_, {{"step", step_ + head_steps},
                           {"memory",
                            {{"peak_resident_bytes", peak},
                             {"resident_frames", frames.resident_frames()},
                             {"frames", frames.size()},
                             {"frame_bytes_resident", frames.resident_bytes()},
                             {"frame_reads", frames.reads()}}}});
    TrainEvent done;
    done.kind = stopped ? TrainEvent::Kind::kStopped : TrainEvent::Kind::kFinished;
    done.step = step_ + head_steps;
    done.total_steps = total_ + (o_.head_phase() ? std::max<int64_t>(head_steps, o_.head_steps) : 0);
    done.elapsed_s = seconds_since_start();
    push(done);
  }

  TrainingSession& session_;
  Job& job_;
  const TrainOptions& o_;
  const TrainRequest& request_;
  const fs::path& out_;
  const std::function<double()> clock_;
  const MessageFn message_fn_;               // message(), for the parts that take a function
  const std::function<bool()> should_stop_;  // the job was asked to stop
  std::optional<Scene> scene_;
  std::unique_ptr<FrameStore> store_;  // the training frames
  int64_t n_frames_ = 0;
  int64_t total_ = 0;  // the first phase's steps as planned now (the budget refits them)
  int64_t step_ = 0;   // the first phase's steps done
  std::optional<training::RunStart> start_;
  std::optional<TimeBudget> budget_;
  std::optional<training::Checkpointer> checkpointer_;
  double t0_ = 0;  // the clock when the steps began
  fs::path metrics_;
  fs::path saved_set_;  // the last checkpoint's set and step
  int64_t saved_step_ = -1;
  std::optional<Frame> snapshot_source_;  // the Studio's snapshots predict this test frame
};

void TrainingSession::run(Job& job) {
  const TrainOptions& o = request_.options;
  const fs::path& out = request_.out_dir;
  torch_threads(o.torch_threads);  // and denormals (this thread and the pool), allocator (net/model_impl.h)
  std::error_code ec;
  // A run that fails before it wrote anything leaves no folder it made itself (an empty model folder holding a
  // .lock looked like a model to a user and to the next run's checks). Declared before the lock: it runs after
  // the lock's release.
  struct RemoveIfLeftEmpty {
    fs::path dir;
    bool made = false;
    ~RemoveIfLeftEmpty() {
      if (!made || std::uncaught_exceptions() == 0) return;
      std::error_code e;
      fs::remove(dir / ".lock", e);
      if (fs::exists(dir / "metrics.jsonl", e) && fs::file_size(dir / "metrics.jsonl", e) == 0)
        fs::remove(dir / "metrics.jsonl", e);
      if (fs::is_empty(dir, e)) fs::remove(dir, e);
    }
  } cleanup{out, !fs::exists(out, ec)};
  fs::create_directories(out, ec);
  if (ec) fail(out.string(), "cannot create model folder (" + ec.message() + ")");
  const FolderLock lock(out);  // one writer for the run's whole length; a second fails naming this PID
  Run(*this, job).run();
}

}  // namespace scr
