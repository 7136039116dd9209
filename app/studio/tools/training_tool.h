// The training tool: a TrainingSession (the same engine object `scr train` drives) started from the training
// tab's options, its live curves, its snapshots (the browsed prediction follows them while it runs), model
// folders to load, and a copy of the latest checkpoint.
#pragma once

#include <chrono>
#include <future>
#include <memory>
#include <string>

#include "panels/training_panel.h"
#include "studio_tool.h"
#include "train/training_session.h"
#include "work/browse_jobs.h"
#include "work/latest_worker.h"

namespace scr::studio {

class TrainingTool final : public StudioTool {
 public:
  explicit TrainingTool(StudioContext& ctx);
  ~TrainingTool() override;

  ui::Tool id() const override { return ui::Tool::kTraining; }
  void start() override;
  void on_scene_opened() override;
  void on_model_loaded() override;  // without a run of its own: the model's recorded curves (metrics.jsonl)
  void update() override;
  void draw() override;
  bool ready() const override;
  void write_state(Json& j) const override;
  std::string waiting_for() const override;
  void shut_down() override;

  void start_training();
  void stop_training();
  bool running() const { return session_ && session_->running(); }
  bool has_session() const { return session_ != nullptr; }
  const ui::TrainingHistory& history() const { return history_; }
  // The last snapshot the session published (null before the first).
  const std::shared_ptr<const TrainSnapshot>& snapshot() const { return snapshot_; }
  // The pose of the newest snapshot's prediction, once its worker has solved it (null otherwise; taken once).
  std::shared_ptr<const ui::PredictedFrame> take_snapshot_prediction();
  std::string device() const { return device_; }  // the running session's device

 private:
  void drain();
  void copy_checkpoint(const std::string& to);

  ui::TrainingPanelState state_;
  std::unique_ptr<TrainingSession> session_;
  ui::TrainingHistory history_;
  std::shared_ptr<const TrainSnapshot> snapshot_;
  ui::LatestWorker<std::shared_ptr<const TrainSnapshot>, ui::PredictedFrame> snapshot_worker_;  // its pose
  uint64_t snapshot_version_ = 0, snapshot_step_ = static_cast<uint64_t>(-1);
  std::chrono::steady_clock::time_point last_snapshot_request_;
  bool started_ = false;         // start_training was called (--train starts it once)
  std::string default_out_dir_;  // the default model folder of the open scene
  std::string device_;
  std::future<std::string> copy_job_;
};

}  // namespace scr::studio
