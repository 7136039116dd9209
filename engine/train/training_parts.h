// The parts of a training run, torch side (for engine/train and its tests only; the public interface is
// training_session.h): batching (BatchLoader), the model and optimiser a run starts from (start_run), the
// step (StepRunner: the loss, data-parallel replicas, Adam), checkpoints (Checkpointer), validation and
// snapshots. TrainingSession::run (trainer.cpp) puts them together.
#pragma once

#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <numeric>
#include <string>
#include <thread>
#include <vector>

#include "core/error.h"
#include "core/rng.h"
#include "data/frame_store.h"
#include "net/model_impl.h"
#include "train/training_session.h"

namespace scr::training {

using MessageFn = std::function<void(const std::string&)>;

// --- Batching ----------------------------------------------------------------------------------------------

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

// Prepares batches in worker threads: batch `s` holds the frames of positions [s V, (s + 1) V) of the
// epoch-wise shuffled frame order (V = TrainOptions::views_per_step()), each augmented with a seed derived from
// (seed, s, j), then with crops cut into crops_per_view windows at places drawn from that seed. Deterministic for a
// seed whatever the number of workers; batches are handed over in step order. `centre`: the model's scene
// centre (the targets are relative to it); `pinned`: host tensors in pinned memory (training on cuda).
class BatchLoader {
 public:
  BatchLoader(const FrameStore& frames, const TrainOptions& o, int64_t first_step, const Eigen::Vector3d& centre,
              bool pinned)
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
        const int views = o_.views_per_step(), crops = o_.crops() ? o_.crops_per_view : 1;
        for (int j = 0; j < views; ++j) {
          const Frame f = frames_.frame(frame_at(step * views + j));  // from memory or read again
          AugmentResult a;  // without augmentation: the frame itself (params: kOriginal)
          const uint64_t sample_seed = Rng::derive(Rng::derive(o_.seed, static_cast<uint64_t>(step)), j);
          if (o_.augment)
            a = augment_with_params(f, o_.augmentation, sample_seed);
          else
            a.frame = f;
          const SampleRayCamera rc = sample_ray_camera(a.frame, a.params);
          // At the network's output grid (one label per output; the frame's own at stride 1).
          const cv::Mat labels = coords_at_stride(a.frame.coords, stride_, rc.centre_world, kStrideLabelDepthRatio);
          const Eigen::Vector3d c = rc.centre_world - centre_;  // in the network's frame (the target's)
          Rng place(Rng::derive(sample_seed, 0xC20B));          // where the crops lie (unused without crops)
          for (int k = 0; k < crops; ++k) {
            if (o_.crops()) {  // a window on the output grid: its labels are the view's own, cut out
              const int cols = (a.frame.color.cols - o_.crop_width) / stride_,
                        rows = (a.frame.color.rows - o_.crop_height) / stride_;
              const int gx = static_cast<int>(place.below(static_cast<uint64_t>(cols + 1))),
                        gy = static_cast<int>(place.below(static_cast<uint64_t>(rows + 1)));
              colors.push_back(
                  a.frame.color(cv::Rect(gx * stride_, gy * stride_, o_.crop_width, o_.crop_height)).clone());
              coords.push_back(labels(cv::Rect(gx, gy, o_.crop_width / stride_, o_.crop_height / stride_)).clone());
            } else {
              colors.push_back(a.frame.color);
              coords.push_back(labels);
            }
            centres.insert(centres.end(),
                           {static_cast<float>(c.x()), static_cast<float>(c.y()), static_cast<float>(c.z())});
            focals.push_back(static_cast<float>(rc.focal_px));
          }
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
  const FrameStore& frames_;
  const TrainOptions o_;
  const int stride_ = o_.model.output_stride();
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

// The training frames at the input size within the options' memory budget (TrainOptions::frame_memory_mb,
// data/frame_store.h: the rest are read from the scene and the coordinate cache at each use); frames the
// scene skips are left out. Says what stays in memory. stopped() when `should_stop` said so; throws when no
// frame is usable.
std::unique_ptr<FrameStore> load_training_frames(const Scene& scene, const TrainOptions& o,
                                                 const std::function<bool()>& should_stop, const MessageFn& message);

// --- The model and optimiser a run starts from -------------------------------------------------------------

struct RunStart {
  Model model;
  std::unique_ptr<torch::optim::Adam> adam;
  int64_t step = 0;            // the first step to run (the checkpoint's when resumed)
  double elapsed_s = 0;        // the run's training seconds before this session (the checkpoint's when resumed)
  int64_t head_steps = 0;      // the checkpoint's finished head phase (0: none)
  bool resumed = false;        // from out_dir's checkpoint
  std::string init_record;     // where the weights started (model.json's "init_model"; "" for a fresh network)
  std::string checkpoint_set;  // the set resumed from ("checkpoint-30"; "" for a new run or a folder of before
                               // checkpoint sets, checkpoint_set.h)
};
// Before a run writes into the request's out_dir (with its FolderLock held): a folder that holds a model
// (checkpoint_set.h: held_model_file) takes a new run only with request.force (or resume); leftovers of
// ended runs are removed (remove_checkpoint_leftovers), with a message. Errors name the folder.
void prepare_model_folder(const TrainRequest& request, const MessageFn& message);
// Fresh (seeded, centred on the frames' mean coordinate), resumed from the request's out_dir or started from
// init_model's weights. Resuming reads the set checkpoint.json names after verifying it (checkpoint_set.h),
// or a folder of before checkpoint sets (train_state.json, checkpoint.pt beside the model, unverified, with a
// message); options that change the architecture or the batch must match the checkpoint's, its step must be
// a non-negative integer within its run, and Adam's state must fit the network and have taken that many
// steps (check_optimizer_state); metrics.jsonl loses the rows after the checkpoint's step. A new run removes
// the folder's model and checkpoint (the caller decides whether it may: TrainRequest::force) and truncates
// metrics.jsonl. Errors name the file.
// `frames`: the training frames (a fresh model is centred on their mean coordinate).
RunStart start_run(const TrainRequest& request, const FrameStore& frames, const MessageFn& message);

// Adam's state (loaded from `file`) against the network: each parameter's moments have its shape and have
// taken `step` steps (a run takes one Adam step per training step; none at step 0). Throws naming `file` and
// the tensor: an optimiser state of another network width, or of another step than train_state.json's.
void check_optimizer_state(torch::optim::Adam& adam, net::CoordNet& net, int64_t step, const fs::path& file);

// --- The step ----------------------------------------------------------------------------------------------

// A step's loss for the log: eq. 1 in metres (whatever the clamp) and the ray angle term in pixels.
struct LossParts {
  double euclidean_m = 0, ray_angle_px = 0;
};
// Where a step's time went (seconds; on cuda only roughly: kernels run asynchronously and land wherever the
// next synchronising call is).
struct TimeSplit {
  double wait = 0, prepare = 0, forward_backward = 0, optimiser = 0, sync = 0;
};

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

// One optimiser step on a batch: to the device, forward (in the model's precision) and backward of the
// training loss (eq. 1, soft-clamped with loss_clamp_m, plus the ray angle term), one Adam step. With
// replicas > 1 on the CPU, copies of the network each take a share of the batch on their own thread; their
// gradients are summed into the model's, one Adam step updates the model, and the copies take its weights
// again (BatchNorm normalises each share by its own statistics; the model's running statistics are those of
// the first share).
class StepRunner {
 public:
  StepRunner(Model::Impl& impl, const TrainOptions& options, const MessageFn& message);
  // `lap(into)` adds the seconds since its last call to `into` (the trainer's per-step time split).
  LossParts step(const Batch& batch, torch::optim::Adam& adam, double learning_rate, TimeSplit& split,
                 const std::function<void(double&)>& lap);

 private:
  LossParts forward_backward(const torch::Tensor& x, const torch::Tensor& target, const torch::Tensor& mask,
                             const torch::Tensor& cam_centres, const torch::Tensor& focals_px);
  torch::Tensor loss_of(const torch::Tensor& pred, const torch::Tensor& target, const torch::Tensor& mask,
                        const torch::Tensor& cam_centres, const torch::Tensor& focals_px, double weight,
                        LossParts& parts) const;
  torch::Tensor forward_in_precision(net::CoordNet& m, const torch::Tensor& x) const;
  void sync_copies();

  Model::Impl& impl_;
  const TrainOptions& o_;
  std::vector<net::CoordNet> copies_;
  std::vector<torch::Tensor> params_;  // the model's, once: Adam and the copies update them in place
  std::vector<std::vector<torch::Tensor>> copy_params_;
  std::unique_ptr<ReplicaThreads> threads_;
};

// --- The head phase (local network, TrainOptions::head_phase) ---------------------------------------------

// Every valid output pixel of `views` augmented views from `loader` (batches of batch_size): its encoder
// features (CoordNetImpl::encode, in the model's precision; bf16 when the model trains in it) and its target
// (metres, relative to the scene centre). The encoder runs in eval mode (BatchNorm's running statistics, as
// at inference) without gradients. Stops early, with what it has, when `should_stop` says so.
// The buffer's views are the loader's batches from this step on, far from any run's own steps, so that their
// augmentation seeds are not the first phase's.
inline constexpr int64_t kBufferFirstStep = int64_t{1} << 40;
struct FeatureBuffer {
  torch::Tensor features;  // N x C
  torch::Tensor targets;   // N x 3 float32
  int views = 0;           // views read
  int64_t size() const { return features.defined() ? features.size(0) : 0; }
};
FeatureBuffer fill_feature_buffer(Model::Impl& impl, BatchLoader& loader, int views, int batch_size,
                                  const std::function<bool()>& should_stop);

// The head's steps: Adam (its own, over the head's weights only) on head_batch pixels drawn uniformly, with
// replacement, from the buffer by `rng`; the loss is the first phase's (eq. 1 soft-clamped at loss_clamp_m).
class HeadStepRunner {
 public:
  HeadStepRunner(Model::Impl& impl, const TrainOptions& options);
  double step(const FeatureBuffer& buffer, Rng& rng, double learning_rate);  // eq. 1 of the step's pixels, metres

 private:
  Model::Impl& impl_;
  const TrainOptions& o_;
  std::vector<torch::Tensor> params_;
  std::unique_ptr<torch::optim::Adam> adam_;
};

// --- Checkpoints -------------------------------------------------------------------------------------------

// Writes checkpoints as sets (checkpoint_set.h): model.json + weights.pt (Model::save, with `extra`),
// checkpoint.pt (Adam's state) and train_state.json (step, total, elapsed seconds, options) into a fresh set
// folder, then
// checkpoint.json, which commits it; then the files are linked into the model folder and the previous set
// (`current_set` at first: the one the run resumed from) is removed. A failed write removes its set and
// leaves the previous one committed.
class Checkpointer {
 public:
  Checkpointer(fs::path out_dir, Json extra, Json options, std::string current_set = "");
  // What train_state.json records beside the options (checkpoint_set.h, TrainState).
  struct Progress {
    int64_t step = 0;         // the first phase's steps done (Adam's count)
    int64_t total_steps = 0;  // the first phase's length as planned now
    double elapsed_s = 0;     // the run's training seconds so far
    int64_t head_steps = 0;   // the head phase's steps, once it has finished
    bool complete = false;    // nothing left to do
  };
  fs::path save(const Model& model, torch::optim::Adam& adam, const Progress& progress);  // the set's folder
  // A key of model.json beside the options (the time budget's record), from the next save on.
  void set_extra(const std::string& key, Json value) { extra_[key] = std::move(value); }

 private:
  fs::path out_;
  Json extra_, options_;
  std::string current_;
};

// --- Validation and snapshots ------------------------------------------------------------------------------

// evaluate_model on `frames` evenly spaced test frames: coordinate error and network + solver accuracy.
ValidationMetrics validate(const Scene& scene, const Model& model, int frames,
                           const std::function<bool()>& should_stop);
// The Studio's look at the running network: its prediction of `source` (a test frame).
std::shared_ptr<TrainSnapshot> make_snapshot(const Model& model, const Frame& source, int64_t step);

}  // namespace scr::training
