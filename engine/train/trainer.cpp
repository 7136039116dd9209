// TrainingSession (engine/train/training_session.h): a run's parts (train/training_parts.h) put together,
// on the session's job thread.

#include <algorithm>
#include <chrono>
#include <fstream>

#include "core/error.h"
#include "net/bench.h"
#include "net/torch_compat.h"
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
  const fs::path& out = request_.out_dir;
  torch_threads(o.torch_threads);  // and denormals (this thread and the pool), allocator (net/model_impl.h)
  std::error_code ec;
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
  so.width = o.input_width;
  so.height = o.input_height;
  Scene scene = Scene::open(request_.scene_dir, so);
  message("ground truth: " + scene.ground_truth().label());
  const std::vector<Frame> frames = load_training_frames(scene, should_stop, message);
  if (frames.empty()) return;  // stopped while loading
  const int64_t total = o.total_steps(static_cast<int64_t>(frames.size()));

  RunStart start = start_run(request_, frames, message);
  Model& model = start.model;
  torch::optim::Adam& adam = *start.adam;
  int64_t step = start.step;
  if (step > total)
    fail((out / start.checkpoint_set / "train_state.json").string(),
         "the checkpoint is at step " + std::to_string(step) + ", past this run's " + std::to_string(total) +
             " steps: ask for more (--steps) to go on, or train into a new folder");
  model.set_channels_last(o.channels_last);
  model.set_precision(o.precision);  // throws for bf16 on a CPU without it (the options' check cannot know)
  Model::Impl& impl = *model.impl();
  message("precision " + describe_precision(o.precision, model.precision()));
  message("device " + model.device() + " (LibTorch " + net::compat::torch_version() + "), " +
          std::to_string(model.parameter_count()) + " parameters (" +
          std::to_string(model.parameter_count() * 4 / (1024 * 1024)) + " MB), " + std::to_string(frames.size()) +
          " frames, " + std::to_string(total) + " steps");

  Json extra = {
      {"train", o.to_json()}, {"scene", scene.dir().string()}, {"ground_truth", scene.ground_truth().to_json()}};
  if (!start.init_record.empty()) extra["init_model"] = start.init_record;  // provenance, not an option
  Checkpointer checkpointer(out, extra, o.to_json(), total, start.checkpoint_set);
  // The set of the last checkpoint and its step: a stop right after a periodic checkpoint (or before the first
  // step of a resumed run) has nothing new to write.
  fs::path saved_set = start.checkpoint_set.empty() ? fs::path() : out / start.checkpoint_set;
  int64_t saved_step = saved_set.empty() ? -1 : step;
  auto save_checkpoint = [&] {
    if (step != saved_step) {
      saved_set = checkpointer.save(model, adam, step);
      saved_step = step;
    }
    TrainEvent ev;
    ev.kind = TrainEvent::Kind::kCheckpoint;
    ev.step = step;
    ev.message = saved_set.string();
    events_.push(ev);
  };
  const Frame snapshot_source = scene.load(scene.frames(Split::kTest)[0]);
  StepRunner runner(impl, o, message);
  BatchLoader loader(frames, o, step, impl.config.centre, /*pinned=*/impl.device.is_cuda());

  const int64_t first_step = step;
  const auto t0 = Clock::now();
  auto seconds_since_start = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  double loss_sum = 0, angle_sum = 0;
  int loss_n = 0;
  TimeSplit split;  // since the last log line
  const fs::path metrics = out / "metrics.jsonl";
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
    const double lr = o.learning_rate_at(step, total, static_cast<int64_t>(frames.size()));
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
    const double rate = (step - first_step) / std::max(1e-9, elapsed);
    const double epoch = static_cast<double>(step) * o.batch_size / frames.size();
    if (step % o.log_every == 0 || step == total) {
      TrainEvent ev;
      ev.kind = TrainEvent::Kind::kStep;
      ev.step = step;
      ev.total_steps = total;
      ev.epoch = epoch;
      ev.loss = loss_sum / loss_n;
      ev.ray_angle_px = angle_sum / loss_n;
      ev.learning_rate = lr;
      ev.steps_per_s = rate;
      ev.elapsed_s = elapsed;
      ev.eta_s = (total - step) / std::max(1e-9, rate);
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
    if ((o.validate_every > 0 && step % o.validate_every == 0) || last) {
      const ValidationMetrics m = validate(scene, model, o.validation_frames, should_stop);
      impl.net->train();
      TrainEvent ev;
      ev.kind = TrainEvent::Kind::kValidation;
      ev.step = step;
      ev.total_steps = total;
      ev.epoch = epoch;
      ev.elapsed_s = seconds_since_start();
      ev.validation = m;
      append_line(metrics, {{"step", step},
                            {"epoch", epoch},
                            {"elapsed_s", ev.elapsed_s},
                            {"val",
                             {{"frames", m.frames},
                              {"median_coord_error_m", m.median_coord_error_m},
                              {"within_share", m.within_share},
                              {"median_rotation_deg", m.median_rotation_deg},
                              {"median_translation_m", m.median_translation_m}}}});
      events_.push(ev);
      publish(make_snapshot(model, snapshot_source, step));
    }
    if (step % o.checkpoint_every == 0 || last) save_checkpoint();
  }
  const bool stopped = step < total;
  if (stopped) save_checkpoint();
  TrainEvent done;
  done.kind = stopped ? TrainEvent::Kind::kStopped : TrainEvent::Kind::kFinished;
  done.step = step;
  done.total_steps = total;
  done.elapsed_s = seconds_since_start();
  events_.push(done);
}

}  // namespace scr
