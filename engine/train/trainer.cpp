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

void TrainingSession::run(Job& job) {
  using namespace training;
  const TrainOptions& o = request_.options;
  const std::function<double()> clock = request_.clock ? request_.clock : [] {
    return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
  };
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
  const MessageFn message = [&](const std::string& text) {
    TrainEvent ev;
    ev.kind = TrainEvent::Kind::kMessage;
    ev.message = text;
    events_.push(ev);
  };
  prepare_model_folder(request_, message);  // --force for a folder with a model; leftovers of ended runs
  const auto should_stop = [&] { return job.should_stop(); };

  // Batching's input, the model and optimiser, the step, checkpoints, validation: train/training_parts.h.
  SceneOptions so = request_.scene;
  so.width = o.model.input_width;
  so.height = o.model.input_height;
  Scene scene = Scene::open(request_.scene_dir, so);
  message("ground truth: " + scene.ground_truth().label());
  const std::unique_ptr<FrameStore> store = load_training_frames(scene, o, should_stop, message);
  if (store->stopped()) return;  // stopped while loading
  const FrameStore& frames = *store;
  const int64_t n_frames = static_cast<int64_t>(frames.size());
  int64_t total = o.total_steps(n_frames);

  RunStart start = start_run(request_, frames, message);
  Model& model = start.model;
  torch::optim::Adam& adam = *start.adam;
  int64_t step = start.step;
  // A time budget fits the run's length as it goes (train/time_budget.h); without one the length is fixed. The
  // head phase, when there is one, takes the budget's last head_minutes.
  std::optional<TimeBudget> budget;
  if (o.minutes > 0) {
    const double first_phase_s = (o.minutes - (o.head_phase() ? o.head_minutes : 0.0)) * 60.0;
    budget.emplace(first_phase_s, start.elapsed_s, step, std::max(total, step + 1));
    total = budget->plan(step, 0.0);
    message("time budget " + format_number(o.minutes) + " min" +
            (o.head_phase() ? " (the head phase's " + format_number(o.head_minutes) + " min included)" : "") +
            (start.elapsed_s > 0 ? ", " + format_duration(start.elapsed_s) + " used before the resume" : "") +
            ": the steps follow from the step rate, measured from step " +
            std::to_string(step + TimeBudget::kSkipSteps) + " on");
  } else if (step > total) {
    fail((out / start.checkpoint_set / "train_state.json").string(),
         "the checkpoint is at step " + std::to_string(step) + ", past this run's " + std::to_string(total) +
             " steps: ask for more (--steps) to go on, or train into a new folder");
  }
  // A resumed run with nothing left under these options (its steps or budget, and its head phase): done.
  const bool first_phase_done = budget ? budget->spent(0.0) : step >= total;
  if (start.resumed && first_phase_done && (!o.head_phase() || start.head_steps > 0)) {
    message("the run in " + out.string() + " is complete (step " + std::to_string(step) +
            (start.head_steps > 0 ? " and " + std::to_string(start.head_steps) + " head steps" : "") +
            "): nothing to train");
    TrainEvent done;
    done.kind = TrainEvent::Kind::kFinished;
    done.step = done.total_steps = step + start.head_steps;
    events_.push(done);
    return;
  }
  model.set_channels_last(o.channels_last);
  model.set_precision(o.precision);  // throws for bf16 on a CPU without it (the options' check cannot know)
  Model::Impl& impl = *model.impl();
  message("precision " + describe_precision(o.precision, model.precision()));
  message("device " + model.device() + " (LibTorch " + net::compat::torch_version() + "), " +
          std::to_string(model.parameter_count()) + " parameters (" +
          std::to_string(model.parameter_count() * 4 / (1024 * 1024)) + " MB), " + std::to_string(frames.size()) +
          " frames, " +
          (budget ? "steps fitted to " + format_number(o.minutes) + " min" : std::to_string(total) + " steps") +
          (o.head_phase() && !budget ? " and " + std::to_string(o.head_steps) + " head steps" : ""));
  message("network " + impl.config.architecture + ": " + std::to_string(impl.config.input_width) + "x" +
          std::to_string(impl.config.input_height) + " in, " + std::to_string(impl.config.output_width()) + "x" +
          std::to_string(impl.config.output_height()) + " out (stride " + std::to_string(impl.config.output_stride()) +
          "), receptive field " + std::to_string(impl.net->receptive_field_px()) + " px (" +
          format_fixed(100.0 * impl.net->receptive_field_px() / impl.config.input_height, "%.0f") +
          " % of the input's height)");

  // What the model is for: `scr eval`, `scr localize` and the Studio compare it with what they are given.
  TrainingScene trained_on;
  trained_on.name = scene.name();
  trained_on.has_camera = true;
  trained_on.camera = scene.full_camera();
  trained_on.has_box = frames.coordinate_min().allFinite() && frames.coordinate_max().allFinite();
  if (trained_on.has_box) trained_on.box_min = frames.coordinate_min(), trained_on.box_max = frames.coordinate_max();
  Json extra = {{"train", o.to_json()},
                {"scene", scene.dir().string()},
                {"training_scene", trained_on.to_json()},
                {"ground_truth", scene.ground_truth().to_json()}};
  if (!start.init_record.empty()) extra["init_model"] = start.init_record;  // provenance, not an option
  Checkpointer checkpointer(out, extra, o.to_json(), start.checkpoint_set);
  const auto t0 = clock();
  auto seconds_since_start = [&] { return clock() - t0; };
  const fs::path metrics = out / "metrics.jsonl";
  // The budget's record in model.json and the log: what it was, what it used and the steps that fitted.
  auto budget_record = [&](double session_s, int64_t head_steps) {
    Json r = {{"minutes", o.minutes},
              {"used_s", start.elapsed_s + session_s},
              {"steps", step},
              {"steps_per_s", budget ? budget->steps_per_s() : 0.0}};
    if (o.head_phase()) r["head_minutes"] = o.head_minutes, r["head_steps"] = head_steps;
    return r;
  };
  // The set of the last checkpoint and its step: a stop right after a periodic checkpoint (or before the first
  // step of a resumed run) has nothing new to write.
  fs::path saved_set = start.checkpoint_set.empty() ? fs::path() : out / start.checkpoint_set;
  int64_t saved_step = saved_set.empty() ? -1 : step;
  auto save_checkpoint = [&](int64_t head_steps, bool complete) {
    if (step != saved_step || head_steps > 0) {
      const double session_s = seconds_since_start();
      if (budget) checkpointer.set_extra("budget", budget_record(session_s, head_steps));
      saved_set = checkpointer.save(model, adam, {step, total, start.elapsed_s + session_s, head_steps, complete});
      saved_step = step;
    }
    TrainEvent ev;
    ev.kind = TrainEvent::Kind::kCheckpoint;
    ev.step = step + head_steps;
    ev.message = saved_set.string();
    events_.push(ev);
  };
  const Frame snapshot_source = scene.load(scene.frames(Split::kTest)[0]);
  auto validate_and_log = [&](int64_t shown_step, int64_t shown_total, double epoch) {
    const ValidationMetrics m = validate(scene, model, o.validation_frames, should_stop);
    impl.net->train();
    TrainEvent ev;
    ev.kind = TrainEvent::Kind::kValidation;
    ev.step = shown_step;
    ev.total_steps = shown_total;
    ev.epoch = epoch;
    ev.elapsed_s = seconds_since_start();
    ev.validation = m;
    append_line(metrics, {{"step", shown_step},
                          {"epoch", epoch},
                          {"elapsed_s", ev.elapsed_s},
                          {"val",
                           {{"frames", m.frames},
                            {"median_coord_error_m", m.median_coord_error_m},
                            {"within_share", m.within_share},
                            {"median_rotation_deg", m.median_rotation_deg},
                            {"median_translation_m", m.median_translation_m}}}});
    events_.push(ev);
    publish(make_snapshot(model, snapshot_source, shown_step));
  };

  // The first phase: the whole network on augmented batches.
  bool stopped = false;
  {
    StepRunner runner(impl, o, message);
    BatchLoader loader(frames, o, step, impl.config.centre, /*pinned=*/impl.device.is_cuda());
    const int64_t first_step = step;
    double loss_sum = 0, angle_sum = 0;
    int loss_n = 0;
    TimeSplit split;  // since the last log line
    impl.net->train();
    while (step < total) {
      job.wait_while_paused();
      if (job.should_stop()) break;
      auto t_step = Clock::now();
      auto lap = [&t_step](double& into) {  // seconds since the last lap, into `into`
        const auto now = Clock::now();
        into += std::chrono::duration<double>(now - t_step).count();
        t_step = now;
      };
      Batch b = loader.take();
      lap(split.wait);
      const double lr = o.learning_rate_at(step, total, n_frames);
      const LossParts loss_parts = runner.step(b, adam, lr, split, lap);
      const double loss_value = loss_parts.euclidean_m + o.ray_angle_weight * loss_parts.ray_angle_px;
      if (!std::isfinite(loss_value))
        fail(out.string(),
             "training diverged (loss is " + std::to_string(loss_value) + ") at step " + std::to_string(step));
      ++step;
      loss_sum += loss_parts.euclidean_m;
      angle_sum += loss_parts.ray_angle_px;
      ++loss_n;
      const double elapsed = seconds_since_start();
      if (budget) {
        const bool measured = budget->measured();
        total = budget->plan(step, elapsed);
        if (!measured && budget->measured())
          message("time budget: " + format_fixed(budget->steps_per_s(), "%.1f") + " steps/s measured, about " +
                  std::to_string(total) + " steps fit");
      }
      const double rate = (step - first_step) / std::max(1e-9, elapsed);
      const double epoch = static_cast<double>(step) * o.views_per_step() / n_frames;
      if (step % o.log_every == 0 || step == total) {
        TrainEvent ev;
        ev.kind = TrainEvent::Kind::kStep;
        ev.step = step;
        ev.total_steps = total + (o.head_phase() ? o.head_steps : 0);
        ev.epoch = epoch;
        ev.loss = loss_sum / loss_n;
        ev.ray_angle_px = angle_sum / loss_n;
        ev.learning_rate = lr;
        ev.steps_per_s = rate;
        ev.elapsed_s = elapsed;
        ev.eta_s = (ev.total_steps - step) / std::max(1e-9, rate);
        if (budget) {
          ev.budget_s = o.minutes * 60.0;
          ev.used_s = start.elapsed_s + elapsed;
          ev.eta_s = std::max(0.0, ev.budget_s - ev.used_s);
        }
        Json line = {{"step", step}, {"epoch", epoch},      {"loss", ev.loss},
                     {"lr", lr},     {"steps_per_s", rate}, {"elapsed_s", elapsed}};
        if (o.ray_angle_weight > 0) line["ray_angle_px"] = ev.ray_angle_px;
        // Mean seconds per step: waiting for the loader, the batch to the device, forward + backward (with the
        // replicas' gradient sum), the Adam step, the replicas' weight copies.
        line["step_time_s"] = {{"wait", split.wait / loss_n},
                               {"prepare", split.prepare / loss_n},
                               {"forward_backward", split.forward_backward / loss_n},
                               {"optimiser", split.optimiser / loss_n},
                               {"sync", split.sync / loss_n}};
        split = TimeSplit{};
        append_line(metrics, line);
        events_.push(ev);
        loss_sum = angle_sum = 0;
        loss_n = 0;
      }
      if (snapshot_requested_.exchange(false)) publish(make_snapshot(model, snapshot_source, step));
      const bool last = step == total;
      if ((o.validate_every > 0 && step % o.validate_every == 0) || last) validate_and_log(step, total, epoch);
      if (step % o.checkpoint_every == 0 || last) save_checkpoint(0, last && !o.head_phase());
    }
    stopped = step < total;
  }
  if (stopped) save_checkpoint(0, false);

  // The head phase: the encoder frozen, the head on a buffer of its features (train/head_phase.cpp). A stop
  // during it keeps the first phase's checkpoint, and a resume runs it again.
  int64_t head_steps = 0;
  if (!stopped && o.head_phase()) {
    const double buffer_t0 = seconds_since_start();
    message("head phase: the encoder's features of " + std::to_string(o.buffer_views) +
            " augmented views into a buffer, then the head on random pixels of it");
    FeatureBuffer buffer;
    {
      BatchLoader buffer_loader(frames, o, kBufferFirstStep, impl.config.centre, impl.device.is_cuda());
      buffer = fill_feature_buffer(impl, buffer_loader, o.buffer_views, o.batch_size, should_stop);
    }
    const double buffer_s = seconds_since_start() - buffer_t0;
    message("buffer: " + std::to_string(buffer.size()) + " pixels of " + std::to_string(buffer.views) + " views (" +
            std::to_string(
                (buffer.size() * (buffer.features.defined() ? buffer.features.size(1) : 0) * (impl.bf16() ? 2 : 4) +
                 (1 << 20) - 1) >>
                20) +
            " MB) in " + format_duration(buffer_s));
    int64_t head_total = o.head_steps;
    std::optional<TimeBudget> head_budget;
    if (budget) {
      const double left_s = o.minutes * 60.0 - (start.elapsed_s + seconds_since_start());
      head_budget.emplace(std::max(0.0, left_s), 0.0, 0, std::max<int64_t>(1, o.head_steps));
    }
    const double head_t0 = seconds_since_start();
    HeadStepRunner head(impl, o);
    Rng rng(Rng::derive(o.seed, 0x4EAD));
    double loss_sum = 0;
    int loss_n = 0;
    if (head_budget) head_total = head_budget->plan(0, 0.0);
    while (head_steps < head_total && buffer.size() > 0) {
      job.wait_while_paused();
      if (job.should_stop()) break;
      const double lr = o.head_learning_rate_at(head_steps, head_total);
      const double loss = head.step(buffer, rng, lr);
      if (!std::isfinite(loss))
        fail(out.string(), "the head phase diverged (loss is " + std::to_string(loss) + ") at its step " +
                               std::to_string(head_steps));
      ++head_steps;
      loss_sum += loss;
      ++loss_n;
      const double head_s = seconds_since_start() - head_t0;
      if (head_budget) head_total = head_budget->plan(head_steps, head_s);
      if (head_steps % o.log_every == 0 || head_steps == head_total) {
        const double rate = head_steps / std::max(1e-9, head_s);
        TrainEvent ev;
        ev.kind = TrainEvent::Kind::kStep;
        ev.step = step + head_steps;
        ev.total_steps = step + head_total;
        ev.epoch = static_cast<double>(step) * o.views_per_step() / n_frames;
        ev.loss = loss_sum / loss_n;
        ev.learning_rate = lr;
        ev.steps_per_s = rate;
        ev.elapsed_s = seconds_since_start();
        ev.eta_s = (head_total - head_steps) / std::max(1e-9, rate);
        if (budget) {
          ev.budget_s = o.minutes * 60.0;
          ev.used_s = start.elapsed_s + ev.elapsed_s;
          ev.eta_s = std::max(0.0, ev.budget_s - ev.used_s);
        }
        append_line(metrics, {{"step", ev.step},
                              {"head_step", head_steps},
                              {"loss", ev.loss},
                              {"lr", lr},
                              {"steps_per_s", rate},
                              {"elapsed_s", ev.elapsed_s}});
        events_.push(ev);
        loss_sum = 0;
        loss_n = 0;
      }
      if (snapshot_requested_.exchange(false)) publish(make_snapshot(model, snapshot_source, step + head_steps));
    }
    stopped = head_steps < head_total;
    if (stopped) {
      message("stopped in the head phase at its step " + std::to_string(head_steps) +
              ": the checkpoint is the first phase's; --resume runs the head phase again");
      head_steps = 0;
    } else {
      message("head phase: " + std::to_string(head_steps) + " steps of " + std::to_string(o.head_batch) +
              " pixels in " + format_duration(seconds_since_start() - head_t0) + " after the buffer's " +
              format_duration(buffer_s));
      validate_and_log(step + head_steps, step + head_steps, static_cast<double>(step) * o.views_per_step() / n_frames);
      save_checkpoint(head_steps, true);
    }
  }
  if (budget) {
    const double session_s = seconds_since_start();
    message("time budget " + format_number(o.minutes) + " min: " + std::to_string(step) + " steps" +
            (head_steps > 0 ? " and " + std::to_string(head_steps) + " head steps" : "") + " in " +
            format_duration(start.elapsed_s + session_s) + " (" + format_fixed(budget->steps_per_s(), "%.1f") +
            " steps/s measured)" + (stopped ? ", stopped before its end" : ""));
    append_line(
        metrics,
        {{"step", step + head_steps}, {"elapsed_s", session_s}, {"budget", budget_record(session_s, head_steps)}});
  }
  // The process's peak resident memory (the frames kept, the step, LibTorch's pools), in the log and the metrics.
  const int64_t peak = peak_resident_bytes();
  message("peak resident memory " + format_fixed(peak / double(1 << 30), "%.2f") + " GB (" +
          std::to_string(frames.resident_frames()) + " of " + std::to_string(frames.size()) +
          " training frames in memory, " + std::to_string(frames.reads()) + " frame reads from disk)");
  append_line(metrics, {{"step", step + head_steps},
                        {"memory",
                         {{"peak_resident_bytes", peak},
                          {"resident_frames", frames.resident_frames()},
                          {"frames", frames.size()},
                          {"frame_bytes_resident", frames.resident_bytes()},
                          {"frame_reads", frames.reads()}}}});
  TrainEvent done;
  done.kind = stopped ? TrainEvent::Kind::kStopped : TrainEvent::Kind::kFinished;
  done.step = step + head_steps;
  done.total_steps = total + (o.head_phase() ? std::max<int64_t>(head_steps, o.head_steps) : 0);
  done.elapsed_s = seconds_since_start();
  events_.push(done);
}

}  // namespace scr
