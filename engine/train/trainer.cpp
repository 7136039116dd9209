// The training loop behind TrainingSession (engine/train/training_session.h).

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <exception>
#include <fstream>
#include <functional>
#include <map>
#include <numeric>
#include <sstream>
#include <thread>

#include "core/error.h"
#include "core/log.h"
#include "core/rng.h"
#include "net/bench.h"
#include "net/model_impl.h"
#include "net/torch_compat.h"
#include "reloc/relocalizer.h"
#include "train/training_session.h"

namespace scr {
namespace {

using Clock = std::chrono::steady_clock;

// One step's samples as host tensors, made by the loader's threads (so that the training thread only moves
// them to the device): pinned (page-locked) memory when training on cuda, so that the copies run
// asynchronously.
struct Batch {
  torch::Tensor colors;       // B x 3 x H x W float, normalised (net::colors_to_tensor)
  torch::Tensor target;       // B x 3 x H x W, metres relative to the scene centre (0 where invalid)
  torch::Tensor mask;         // B x 1 x H x W, 1 valid
  torch::Tensor cam_centres;  // B x 3: each sample's camera centre relative to the scene centre (sample_ray_camera)
  torch::Tensor focals_px;    // B: each sample's focal length, pixels of its image
};

// Prepares batches in worker threads: batch `s` holds the frames of positions [s B, (s + 1) B) of the
// epoch-wise shuffled frame order, each augmented with a seed derived from (seed, s, j). Deterministic for a
// seed whatever the number of workers; batches are handed over in step order. `centre`: the model's scene
// centre (the targets are relative to it); `pinned`: host tensors in pinned memory (training on cuda).
class BatchLoader {
 public:
  BatchLoader(const std::vector<Frame>& frames, const TrainOptions& o, int64_t first_step,
              const Eigen::Vector3d& centre, bool pinned)
      : frames_(frames), o_(o), centre_(centre), pinned_(pinned), next_(first_step), consume_(first_step) {
    for (int i = 0; i < o.workers; ++i) threads_.emplace_back([this] { work(); });
  }
  ~BatchLoader() {
    {
      std::lock_guard<std::mutex> lock(m_);
      quit_ = true;
    }
    cv_.notify_all();
    for (auto& t : threads_) t.join();
  }
  Batch take() {
    std::unique_lock<std::mutex> lock(m_);
    cv_.wait(lock, [&] { return ready_.count(consume_) || !error_.empty(); });
    if (!error_.empty()) throw Error(error_);
    Batch b = std::move(ready_[consume_]);
    ready_.erase(consume_++);
    cv_.notify_all();
    return b;
  }

 private:
  size_t frame_at(int64_t position) const {
    const int64_t n = static_cast<int64_t>(frames_.size());
    int64_t epoch = position / n, offset = position % n;
    std::lock_guard<std::mutex> lock(order_mutex_);
    auto it = orders_.find(epoch);
    if (it == orders_.end()) {
      std::vector<size_t> order(n);
      std::iota(order.begin(), order.end(), 0);
      Rng rng(Rng::derive(o_.seed, 0xE0C0 + static_cast<uint64_t>(epoch)));
      for (int64_t i = n - 1; i > 0; --i) std::swap(order[i], order[rng.below(static_cast<uint64_t>(i + 1))]);
      if (orders_.size() > 4) orders_.erase(orders_.begin());
      it = orders_.emplace(epoch, std::move(order)).first;
    }
    return it->second[offset];
  }
  void work() {
    for (;;) {
      int64_t step;
      {
        std::unique_lock<std::mutex> lock(m_);
        cv_.wait(lock, [&] { return quit_ || next_ < consume_ + o_.prefetch; });
        if (quit_) return;
        step = next_++;
      }
      Batch b;
      try {
        std::vector<cv::Mat> colors, coords;
        std::vector<float> centres, focals;
        for (int j = 0; j < o_.batch_size; ++j) {
          const Frame& f = frames_[frame_at(step * o_.batch_size + j)];
          AugmentResult a;  // without augmentation: the frame itself (params: kOriginal)
          if (o_.augment)
            a = augment_with_params(f, o_.augmentation,
                                    Rng::derive(Rng::derive(o_.seed, static_cast<uint64_t>(step)), j));
          else
            a.frame = f;
          const SampleRayCamera rc = sample_ray_camera(a.frame, a.params);
          colors.push_back(a.frame.color);
          coords.push_back(a.frame.coords);
          const Eigen::Vector3d c = rc.centre_world - centre_;  // in the network's frame (the target's)
          centres.insert(centres.end(),
                         {static_cast<float>(c.x()), static_cast<float>(c.y()), static_cast<float>(c.z())});
          focals.push_back(static_cast<float>(rc.focal_px));
        }
        const int64_t n = o_.batch_size;
        b.colors = net::colors_to_tensor(colors, pinned_);
        net::coords_to_tensor(coords, centre_, b.target, b.mask, pinned_);
        b.cam_centres = net::host_tensor({n, 3}, pinned_);
        std::memcpy(b.cam_centres.data_ptr<float>(), centres.data(), centres.size() * sizeof(float));
        b.focals_px = net::host_tensor({n}, pinned_);
        std::memcpy(b.focals_px.data_ptr<float>(), focals.data(), focals.size() * sizeof(float));
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(m_);
        error_ = std::string("data loader: ") + e.what();
        cv_.notify_all();
        return;
      }
      std::lock_guard<std::mutex> lock(m_);
      ready_[step] = std::move(b);
      cv_.notify_all();
    }
  }
  const std::vector<Frame>& frames_;
  const TrainOptions o_;
  const Eigen::Vector3d centre_;
  const bool pinned_;
  std::mutex m_;
  std::condition_variable cv_;
  std::map<int64_t, Batch> ready_;
  int64_t next_, consume_;
  bool quit_ = false;
  std::string error_;
  mutable std::mutex order_mutex_;
  mutable std::map<int64_t, std::vector<size_t>> orders_;
  std::vector<std::thread> threads_;
};

Eigen::Vector3d mean_coordinate(const std::vector<Frame>& frames) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double n = 0;
  for (const Frame& f : frames)
    for (int v = 0; v < f.coords.rows; v += 2)
      for (int u = 0; u < f.coords.cols; u += 2) {
        const cv::Vec3f& c = f.coords.at<cv::Vec3f>(v, u);
        if (std::isnan(c[0])) continue;
        sum += Eigen::Vector3d(c[0], c[1], c[2]);
        n += 1;
      }
  if (n == 0) throw Error("training frames have no valid scene coordinates");
  return sum / n;
}

// Threads that live for the whole run, one per network copy (replicas > 1): run(f) calls f(i) for
// i = 1..extra on them and f(0) on the caller, and returns when every call has returned. f must not throw.
class ReplicaThreads {
 public:
  explicit ReplicaThreads(int extra) {
    for (int i = 1; i <= extra; ++i) threads_.emplace_back([this, i] { loop(static_cast<size_t>(i)); });
  }
  ~ReplicaThreads() {
    {
      std::lock_guard<std::mutex> lock(m_);
      quit_ = true;
    }
    start_.notify_all();
    for (auto& t : threads_) t.join();
  }
  void run(const std::function<void(size_t)>& f) {
    {
      std::lock_guard<std::mutex> lock(m_);
      task_ = &f;
      pending_ = threads_.size();
      ++generation_;
    }
    start_.notify_all();
    f(0);
    std::unique_lock<std::mutex> lock(m_);
    done_.wait(lock, [&] { return pending_ == 0; });
    task_ = nullptr;
  }

 private:
  void loop(size_t i) {
    net::configure_cpu_runtime();  // denormals flushed on this thread too
    uint64_t seen = 0;
    for (;;) {
      const std::function<void(size_t)>* task;
      {
        std::unique_lock<std::mutex> lock(m_);
        start_.wait(lock, [&] { return quit_ || generation_ != seen; });
        if (quit_) return;
        seen = generation_;
        task = task_;
      }
      (*task)(i);
      std::lock_guard<std::mutex> lock(m_);
      if (--pending_ == 0) done_.notify_all();
    }
  }
  std::mutex m_;
  std::condition_variable start_, done_;
  const std::function<void(size_t)>* task_ = nullptr;
  size_t pending_ = 0;
  uint64_t generation_ = 0;
  bool quit_ = false;
  std::vector<std::thread> threads_;
};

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
  const TrainOptions& o = request_.options;
  const fs::path& out = request_.out_dir;
  torch_threads(o.torch_threads);  // and denormals (this thread and the pool), allocator (net/model_impl.h)
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) fail(out.string(), "cannot create model folder (" + ec.message() + ")");
  auto message = [&](const std::string& text) {
    TrainEvent ev;
    ev.kind = TrainEvent::Kind::kMessage;
    ev.message = text;
    events_.push(ev);
  };

  SceneOptions so = request_.scene;
  so.width = o.input_width;
  so.height = o.input_height;
  Scene scene = Scene::open(request_.scene_dir, so);

  // Training frames at the input size, in memory (coordinates come from the cache after the first run).
  std::vector<Frame> frames;
  {
    const auto& ids = scene.frames(Split::kTrain);
    message("loading " + std::to_string(ids.size()) + " training frames at " + std::to_string(o.input_width) + "x" +
            std::to_string(o.input_height));
    for (const FrameId& id : ids) {
      if (job.should_stop()) return;
      if (auto f = scene.load_or_skip(id)) frames.push_back(std::move(*f));
    }
    if (frames.empty()) fail(request_.scene_dir.string(), "no usable training frames");
  }
  const int64_t total = o.total_steps(static_cast<int64_t>(frames.size()));

  // Model: fresh, or from the checkpoint.
  const fs::path checkpoint = out / "checkpoint.pt", state_file = out / "train_state.json";
  const Json options_json = o.to_json();
  Model model;
  int64_t step = 0;
  std::unique_ptr<torch::optim::Adam> adam;
  auto make_adam = [&](Model& m) {
    adam = std::make_unique<torch::optim::Adam>(
        m.impl()->net->parameters(), torch::optim::AdamOptions(o.learning_rate).betas({o.beta1, o.beta2}).eps(o.eps));
  };
  const bool resumed = request_.resume && fs::exists(state_file);
  if (resumed) {
    Json state = load_json_file(state_file);
    Json saved = state.value("options", Json::object());
    for (const char* k : {"width", "batch_norm", "levels", "input_width", "input_height", "batch_size"}) {
      if (saved.contains(k) && saved[k] != options_json[k])
        fail(state_file.string(), std::string("checkpoint was made with ") + k + " = " + saved[k].dump() +
                                      ", the options say " + options_json[k].dump() + " (mismatched checkpoint)");
    }
    model = Model::load(out, o.device);
    make_adam(model);
    try {
      // Onto the model's device whatever device wrote it (a checkpoint written on cuda resumes on the CPU).
      torch::load(*adam, checkpoint.string(), model.impl()->device);
    } catch (const c10::Error& e) {
      fail(checkpoint.string(), std::string("cannot read optimiser state (corrupt?): ") +
                                    std::string(e.what_without_backtrace()).substr(0, 200));
    }
    step = state.value("step", int64_t{0});
    message("resumed from " + checkpoint.string() + " at step " + std::to_string(step));
    if (!request_.init_model.empty()) message("init model " + request_.init_model.string() + " ignored: resuming");
  } else {
    if (request_.resume) message("no checkpoint in " + out.string() + ": starting a new run");
    if (!request_.init_model.empty()) {
      const fs::path& init = request_.init_model;
      if (fs::exists(init) && fs::equivalent(init, out))
        fail(out.string(), "the init model folder is the output folder (train into another one)");
      model = Model::load(init, o.device);  // errors name the folder's files
      const ModelConfig& ic = model.config();
      if (ic.width != o.width || ic.batch_norm != o.batch_norm || ic.levels != o.levels)
        fail((init / "model.json").string(),
             "init_model has width " + std::to_string(ic.width) + ", batch_norm " + (ic.batch_norm ? "on" : "off") +
                 ", levels " + std::to_string(ic.levels) + "; the options say width " + std::to_string(o.width) +
                 ", batch_norm " + (o.batch_norm ? "on" : "off") + ", levels " + std::to_string(o.levels));
      model.impl()->config.input_width = o.input_width;  // the network is fully convolutional
      model.impl()->config.input_height = o.input_height;
      message("starting from " + init.string() + " (its weights, BatchNorm statistics and scene centre)");
    } else {
      ModelConfig mc;
      mc.width = o.width;
      mc.batch_norm = o.batch_norm;
      mc.levels = o.levels;
      mc.input_width = o.input_width;
      mc.input_height = o.input_height;
      mc.centre = mean_coordinate(frames);
      model = Model::create(mc, o.device, o.seed);
    }
    make_adam(model);
    std::ofstream(out / "metrics.jsonl", std::ios::trunc);  // a new run starts a new log
  }
  model.set_channels_last(o.channels_last);
  model.set_precision(o.precision);  // throws for bf16 on a CPU without it (the options' check cannot know)
  Model::Impl& impl = *model.impl();
  message("precision " + describe_precision(o.precision, model.precision()));
  message("device " + model.device() + " (LibTorch " + net::compat::torch_version() + "), " +
          std::to_string(model.parameter_count()) + " parameters (" +
          std::to_string(model.parameter_count() * 4 / (1024 * 1024)) + " MB), " + std::to_string(frames.size()) +
          " frames, " + std::to_string(total) + " steps");

  Json extra = {{"train", options_json}, {"scene", scene.dir().string()}};
  // Where the weights started (provenance, not an option): the init model's folder, kept across --resume.
  std::string init_record = resumed || request_.init_model.empty() ? "" : fs::absolute(request_.init_model).string();
  if (resumed && fs::exists(out / "model.json"))
    init_record = load_json_file(out / "model.json").value("init_model", std::string());
  if (!init_record.empty()) extra["init_model"] = init_record;
  auto save_checkpoint = [&]() {
    model.save(out, extra);
    std::ostringstream bytes;
    torch::save(*adam, bytes);
    write_file_atomic(checkpoint, bytes.str());  // temporary file + rename, unique per call
    Json state = {{"step", step}, {"total_steps", total}, {"options", options_json}};
    save_json_file(state_file, state);
    TrainEvent ev;
    ev.kind = TrainEvent::Kind::kCheckpoint;
    ev.step = step;
    ev.message = checkpoint.string();
    events_.push(ev);
  };

  // Validation on evenly spaced test frames: coordinate error and network + solver accuracy.
  EvaluationOptions eval_options;
  eval_options.max_frames = o.validation_frames;
  auto validate = [&]() {
    EvaluationRun r = evaluate_model(scene, model, eval_options, {}, [&] { return job.should_stop(); });
    ValidationMetrics m;
    m.frames = static_cast<int>(r.frames.size());
    m.median_coord_error_m = r.median_coord_error_m;
    m.within_share = r.summary.within_share;
    m.median_rotation_deg = r.summary.median_rotation_deg;
    m.median_translation_m = r.summary.median_translation_m;
    return m;
  };
  const FrameId snapshot_frame = scene.frames(Split::kTest)[0];
  Frame snapshot_source = scene.load(snapshot_frame);
  auto make_snapshot = [&]() {
    auto s = std::make_shared<TrainSnapshot>();
    s->step = step;
    s->frame = snapshot_frame;
    s->color = snapshot_source.color;
    s->ground_truth = snapshot_source.coords;
    s->camera = snapshot_source.camera;
    s->world_from_cam = snapshot_source.world_from_cam;
    s->predicted = model.predict(snapshot_source.color);
    publish(s);
  };

  // Data parallel on the CPU (o.replicas > 1): copies of the network, each run on its own thread with its
  // share of the batch. Their gradients are summed into the model's, one Adam step updates the model, and
  // the copies take its weights again. One LibTorch thread per replica scales where intra-op threads do not
  // (docs/training.md). BatchNorm normalises each share by its own statistics; the model's running
  // statistics (used at test time) are those of the first share.
  std::vector<net::CoordNet> copies;
  const int replicas = impl.device.is_cuda() ? 1 : o.replicas;
  if (replicas != o.replicas)
    message("replicas = " + std::to_string(o.replicas) + " is a CPU setting: on " + model.device() +
            " one network takes the whole batch");
  for (int r = 1; r < replicas; ++r) {
    net::CoordNet c(impl.config.width, impl.config.batch_norm, impl.config.levels);
    c->to(impl.device);
    net::set_channels_last(*c, impl.channels_last);
    c->train();
    copies.push_back(c);
  }
  // The parameter lists, once: Adam and the copies update these tensors in place. Only the weights are
  // copied: the copies run in training mode only, where BatchNorm uses its share's statistics, so their
  // running statistics are never read.
  const std::vector<torch::Tensor> params = impl.net->parameters();
  std::vector<std::vector<torch::Tensor>> copy_params;
  for (auto& c : copies) copy_params.push_back(c->parameters());
  auto sync_copies = [&]() {
    torch::NoGradGuard no_grad;
    for (auto& cp : copy_params)
      for (size_t i = 0; i < params.size(); ++i) cp[i].copy_(params[i]);
  };
  sync_copies();
  // The training loss: eq. 1, plus the ray angle term when its weight is not 0 (TrainOptions). The parts'
  // values are kept apart for the log: `loss` stays eq. 1 in metres whatever the weight.
  struct LossParts {
    double euclidean_m = 0, ray_angle_px = 0;
  };
  // With loss_clamp_m the optimised term is the soft-clamped eq. 1 and the logged one eq. 1 itself.
  auto loss_of = [&](const torch::Tensor& pred, const torch::Tensor& target, const torch::Tensor& mask,
                     const torch::Tensor& cam_centres, const torch::Tensor& focals_px, double weight,
                     LossParts& parts) {
    const torch::Tensor dist = net::pixel_distances(pred, target);  // once, for both terms
    torch::Tensor loss = net::masked_mean(net::soft_clamp(dist, o.loss_clamp_m), mask);
    if (o.loss_clamp_m > 0) {
      torch::NoGradGuard no_grad;
      parts.euclidean_m = weight * net::masked_mean(dist, mask).item<double>();
    } else {
      parts.euclidean_m = weight * loss.item<double>();
    }
    if (o.ray_angle_weight > 0) {
      torch::Tensor angle = net::masked_ray_angle_loss(pred, target, mask, cam_centres, focals_px);
      parts.ray_angle_px = weight * angle.item<double>();
      loss = loss + o.ray_angle_weight * angle;
    }
    return loss * weight;
  };
  // The network's forward in the model's precision (bf16: autocast on the calling thread, which is
  // thread-local state, so each replica's thread sets it for its own forward); the output is float32.
  auto forward_in_precision = [&](net::CoordNet& m, const torch::Tensor& x) {
    net::AutocastScope autocast(impl.device, impl.bf16());
    return m->forward(x);
  };
  ReplicaThreads replica_threads(static_cast<int>(copies.size()));
  // Forward and backward of the whole batch; the gradient is that of the mean over all valid pixels.
  auto forward_backward = [&](const torch::Tensor& x, const torch::Tensor& target, const torch::Tensor& mask,
                              const torch::Tensor& cam_centres, const torch::Tensor& focals_px) {
    LossParts total;
    if (copies.empty()) {
      loss_of(forward_in_precision(impl.net, x), target, mask, cam_centres, focals_px, 1.0, total).backward();
      return total;
    }
    const int64_t n = static_cast<int64_t>(copies.size()) + 1;
    // tensor_split: n shares whose sizes differ by at most one (chunk could leave a share of one image
    // or fewer shares than replicas); TrainOptions::check() bounds the smallest one.
    const auto xs = x.tensor_split(n, 0), ts = target.tensor_split(n, 0), ms = mask.tensor_split(n, 0);
    const auto cs = cam_centres.tensor_split(n, 0), fs = focals_px.tensor_split(n, 0);
    const double valid_total = std::max(1.0, mask.sum().item<double>());
    std::vector<LossParts> parts(xs.size());
    std::vector<std::exception_ptr> errors(xs.size());
    const std::function<void(size_t)> run_share = [&](size_t i) {
      try {
        net::CoordNet& m = i == 0 ? impl.net : copies[i - 1];
        // The model's gradients were zeroed by Adam; a copy's still hold the last step's.
        if (i > 0)
          for (auto& p : copy_params[i - 1]) p.mutable_grad() = torch::Tensor();
        // The loss is a mean over the share's valid pixels: weigh it by the share's part.
        const double w = std::max(1.0, ms[i].sum().item<double>()) / valid_total;
        loss_of(forward_in_precision(m, xs[i]), ts[i], ms[i], cs[i], fs[i], w, parts[i]).backward();
      } catch (...) {
        errors[i] = std::current_exception();
      }
    };
    replica_threads.run(run_share);  // share 0 on this thread, the others on the copies' threads
    for (auto& e : errors)
      if (e) std::rethrow_exception(e);
    torch::NoGradGuard no_grad;
    for (size_t k = 1; k < xs.size(); ++k)
      for (size_t i = 0; i < params.size(); ++i)
        if (copy_params[k - 1][i].grad().defined()) params[i].mutable_grad().add_(copy_params[k - 1][i].grad());
    for (const LossParts& p : parts) {
      total.euclidean_m += p.euclidean_m;
      total.ray_angle_px += p.ray_angle_px;
    }
    return total;
  };

  BatchLoader loader(frames, o, step, impl.config.centre, /*pinned=*/impl.device.is_cuda());
  const int64_t first_step = step;
  auto t0 = Clock::now();
  double loss_sum = 0, angle_sum = 0;
  int loss_n = 0;
  // Where the steps' time went since the last log line (seconds; on cuda only roughly: kernels run
  // asynchronously and land wherever the next synchronising call is).
  struct TimeSplit {
    double wait = 0, prepare = 0, forward_backward = 0, optimiser = 0, sync = 0;
  } split;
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
    double lr = o.learning_rate_at(step, total, static_cast<int64_t>(frames.size()));
    for (auto& group : adam->param_groups()) static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
    // To the device (on cuda asynchronous copies from the loader's pinned tensors; on the CPU no copy).
    const torch::Tensor x = net::to_model_input(impl, b.colors);
    const torch::Tensor target = b.target.to(impl.device, /*non_blocking=*/true);
    const torch::Tensor mask = b.mask.to(impl.device, true);
    const torch::Tensor cam_centres = b.cam_centres.to(impl.device, true);
    const torch::Tensor focals_px = b.focals_px.to(impl.device, true);
    lap(split.prepare);
    LossParts loss_parts;
    {
      std::lock_guard<std::mutex> lock(impl.mutex);
      adam->zero_grad();
      loss_parts = forward_backward(x, target, mask, cam_centres, focals_px);
      lap(split.forward_backward);
      adam->step();
      lap(split.optimiser);
      sync_copies();
      lap(split.sync);
    }
    const double loss_value = loss_parts.euclidean_m + o.ray_angle_weight * loss_parts.ray_angle_px;
    if (!std::isfinite(loss_value))
      fail(out.string(),
           "training diverged (loss is " + std::to_string(loss_value) + ") at step " + std::to_string(step));
    ++step;
    loss_sum += loss_parts.euclidean_m;
    angle_sum += loss_parts.ray_angle_px;
    ++loss_n;
    double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    double rate = (step - first_step) / std::max(1e-9, elapsed);
    double epoch = static_cast<double>(step) * o.batch_size / frames.size();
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
      // Mean seconds per step: waiting for the loader, batch to tensors, forward + backward (with the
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
    if (snapshot_requested_.exchange(false)) make_snapshot();
    bool last = step == total;
    if ((o.validate_every > 0 && step % o.validate_every == 0) || last) {
      ValidationMetrics m = validate();
      impl.net->train();
      TrainEvent ev;
      ev.kind = TrainEvent::Kind::kValidation;
      ev.step = step;
      ev.total_steps = total;
      ev.epoch = epoch;
      ev.elapsed_s = std::chrono::duration<double>(Clock::now() - t0).count();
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
      make_snapshot();
    }
    if (step % o.checkpoint_every == 0 || last) save_checkpoint();
  }
  bool stopped = step < total;
  if (stopped) save_checkpoint();
  TrainEvent done;
  done.kind = stopped ? TrainEvent::Kind::kStopped : TrainEvent::Kind::kFinished;
  done.step = step;
  done.total_steps = total;
  done.elapsed_s = std::chrono::duration<double>(Clock::now() - t0).count();
  events_.push(done);
}

}  // namespace scr
