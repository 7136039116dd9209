// `scr-studio --bench`: GUI frame times (median, p95, max) in four phases - idle, orbiting (the 3D view
// redrawn every frame), training, training while orbiting - with the scene's point cloud at --points
// (default 1,000,000), and the time from start-up (--scene) to the first full frame. Prints a table and
// JSON; asserts nothing.
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "panels/app_shell.h"
#include "studio_app.h"

namespace scr::studio {

class BenchDriver {
 public:
  BenchDriver(StudioApp& app, ui::AppShell& shell, int frames, std::chrono::steady_clock::time_point process_start,
              std::string json_path);
  // Call at the start of every frame, before app.frame(): `timing.frame_ms` is the previous frame's time.
  void before_frame(const ui::FrameTiming& timing);

 private:
  enum class Phase { kStartup, kWarmup, kRefine, kIdle, kOrbit, kTrainStart, kTrainIdle, kTrainOrbit, kDone };
  void enter(Phase p);
  void report();

  StudioApp& app_;
  ui::AppShell& shell_;
  int frames_;
  std::chrono::steady_clock::time_point start_, phase_start_;
  std::string json_path_;
  Phase phase_ = Phase::kStartup, previous_ = Phase::kStartup;
  int in_phase_ = 0;
  double first_frame_s_ = 0;
  std::vector<double> idle_, orbit_, train_idle_, train_orbit_;
  int renders_idle_ = 0;
  double train_steps_per_s_ = 0;
  int64_t train_steps_at_start_ = 0, train_steps_at_end_ = 0;
  int refine_frames_ = 0, train_warmup_ = 0;
  double refine_ms_ = 0;
};

}  // namespace scr::studio
