// Training a relocaliser for one scene: the loop (Adam, masked Euclidean loss, augmentation in worker
// threads), a JSONL metrics log, checkpoints as atomic sets and --resume, a locked model folder, and the
// TrainingSession object that the CLI and the Studio both drive (start / pause / resume / stop, events, a snapshot of
// the running network). Torch-free interface; the loop lives in trainer.cpp.
#pragma once

#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "core/job.h"
#include "core/queue.h"
#include "data/scene.h"
#include "net/model.h"
#include "train/train_options.h"

namespace scr {

struct TrainRequest {
  fs::path scene_dir;
  SceneOptions scene;  // its width/height are replaced by the options' input size
  TrainOptions options;
  // The model folder: model.json, weights.pt, checkpoint.pt, train_state.json (the latest checkpoint set,
  // linked from checkpoint-<step>/, which checkpoint.json names: train/checkpoint_set.h), metrics.jsonl. A run
  // holds its lock (.lock, flock): a second run into it fails naming the first one's PID.
  fs::path out_dir;
  bool resume = false;  // continue from out_dir's checkpoint (same step, schedule, optimiser state)
  // A new run (not resumed) into an out_dir that holds a model replaces it only with force; without, the run
  // fails naming the file it found. (With resume and no checkpoint to resume, a new run starts anyway.)
  bool force = false;
  // A new run from this model folder's weights, BatchNorm statistics and scene centre instead of a fresh
  // network (step 0, fresh Adam, the options' schedule); its width and batch_norm must be the options', its
  // input size need not (fine-tuning at another resolution). Recorded in model.json as "init_model" (not a
  // training option: a config passed on does not carry it). Ignored, with a message, when resuming.
  fs::path init_model;
  // Seconds on a monotonic clock, read by the loop once per step and around validations and checkpoints
  // (elapsed times, rates, TrainOptions::minutes' budget); empty: std::chrono::steady_clock. Tests inject one.
  std::function<double()> clock;
};

struct ValidationMetrics {
  int frames = 0;
  double median_coord_error_m = 0;  // median over frames of the per-frame median coordinate error
  double within_share = 0;          // frames within 5 cm / 5 degrees (network + solver)
  double median_rotation_deg = 0;
  double median_translation_m = 0;
};

struct TrainEvent {
  enum class Kind { kStep, kValidation, kCheckpoint, kMessage, kFinished, kStopped, kFailed };
  Kind kind = Kind::kStep;
  int64_t step = 0;  // steps done
  int64_t total_steps = 0;
  double epoch = 0;
  double loss = 0;          // mean training loss (eq. 1, metres) since the previous kStep event
  double ray_angle_px = 0;  // mean ray angle term (pixels of the samples' images) over the same steps; 0 when its
                            // weight is 0 (TrainOptions::ray_angle_weight)
  double learning_rate = 0;
  double steps_per_s = 0;
  double elapsed_s = 0;  // training time of this run (resumed runs: since the resume)
  double eta_s = 0;
  double budget_s = 0;  // TrainOptions::minutes in seconds (0: none); total_steps is then fitted as the run goes
  double used_s = 0;    // the budget's seconds used so far (with what a resumed run's earlier sessions used)
  ValidationMetrics validation;  // kValidation
  std::string message;           // kMessage, kCheckpoint (path), kFailed (error)
};

// The latest look at the running network, for the Studio (immutable once published).
struct TrainSnapshot {
  int64_t step = 0;
  FrameId frame;         // a fixed validation frame
  cv::Mat color;         // its colour at the input size
  cv::Mat predicted;     // CV_32FC3 network prediction (at its output resolution)
  cv::Mat ground_truth;  // CV_32FC3, at the prediction's resolution
  PinholeCamera camera;  // at the input size
  Rigid3 world_from_cam;
};

class TrainingSession {
 public:
  explicit TrainingSession(TrainRequest request);
  ~TrainingSession();

  void start();  // throws scr::Error if already running; errors of the run arrive as a kFailed event
  void pause();
  void resume();
  void stop();  // writes a checkpoint, then the run ends with a kStopped event (scr train: Ctrl-C, SIGTERM)
  void wait();
  bool running() const { return job_.running(); }
  Job::State state() const { return job_.state(); }
  std::string error() const { return job_.error(); }

  std::optional<TrainEvent> poll() { return events_.try_pop(); }
  std::shared_ptr<const TrainSnapshot> snapshot() const;
  // Asks the worker for a fresh snapshot at its next step (the Studio calls this every few seconds).
  void request_snapshot() { snapshot_requested_ = true; }
  const TrainRequest& request() const { return request_; }

 private:
  class Run;  // one run's state and its steps, from the folder's lock to the last event (trainer.cpp)
  void run(Job& job);
  void publish(std::shared_ptr<const TrainSnapshot> s);
  TrainRequest request_;
  Job job_;
  ThreadSafeQueue<TrainEvent> events_;
  mutable std::mutex snapshot_mutex_;
  std::shared_ptr<const TrainSnapshot> snapshot_;
  std::atomic<bool> snapshot_requested_{true};
};

}  // namespace scr
