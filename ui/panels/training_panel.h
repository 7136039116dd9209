// The training panel: the panel's own copy of the training options (preset picker, the main knobs),
// Start / Pause / Resume / Stop, live curves of loss, learning rate, validation coordinate error and
// validation accuracy (5 cm / 5 degrees), iterations/s and ETA, and model folders (load one; copy the latest
// checkpoint). Start posts the copy; the panel never touches the running session.
#pragma once

#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "train/train_options.h"
#include "train/training_session.h"

namespace scr::ui {

// The curves and counters, filled on the GUI thread from the session's events.
struct TrainingHistory {
  std::vector<double> step, loss, learning_rate;
  std::vector<double> val_step, val_error_m, val_within;
  int64_t last_step = 0, total_steps = 0;
  double epoch = 0, steps_per_s = 0, eta_s = 0, elapsed_s = 0;
  double budget_s = 0, used_s = 0;   // a time budget (TrainOptions::minutes) and its seconds used; 0: none
  std::deque<std::string> messages;  // newest last, at most 50
  std::string outcome;               // "", "finished", "stopped", "failed: ..."
  std::string last_checkpoint;
  int step_events = 0, validation_events = 0;
};

void apply_event(TrainingHistory& history, const TrainEvent& event);

// The training tab's own fields; the options it edits are the Studio's shared copy (draw_training_panel's
// `options`), which the augmentation lab writes too.
struct TrainingPanelState {
  int preset = 1;             // 0 paper, 1 cpu, 2 cpu-table1 (the combo's index)
  char out_dir[1024] = {};    // the model folder the run writes
  bool resume = false;        // continue from out_dir's checkpoint
  bool replace = false;       // a new run may replace the model out_dir holds (scr train --force)
  char model_dir[1024] = {};  // a model folder to load for browsing
  char copy_dir[1024] = {};   // where "copy checkpoint" puts the latest checkpoint
};

struct TrainingView {
  bool has_scene = false;
  bool running = false, paused = false;
  const TrainingHistory* history = nullptr;
  std::string model_status;  // "model: <dir> (cpu, 1.2M parameters)" or an error
  bool model_loading = false;
  std::string snapshot_note;  // "snapshot: step 200, seq-02/frame-000000"
  std::string notice;         // result of the last copy / load
};

struct TrainingAction {
  bool start = false, pause = false, resume = false, stop = false;
  std::optional<std::string> load_model;       // load this model folder
  std::optional<std::string> copy_checkpoint;  // copy the run's latest checkpoint there
  bool show_snapshot_frame = false;            // browse to the snapshot's frame
};

TrainingAction draw_training_panel(const TrainingView& view, TrainOptions& options, TrainingPanelState& state);

}  // namespace scr::ui
