#include "bench.h"

#include <algorithm>
#include <cstdio>
#include <fstream>

#include "core/json_io.h"

namespace scr::studio {
namespace {

struct Stats {
  size_t n = 0;
  double median = 0, p95 = 0, max = 0, mean = 0;
};

Stats stats(std::vector<double> v) {
  Stats s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.median = v[v.size() / 2];
  s.p95 = v[std::min(v.size() - 1, static_cast<size_t>(0.95 * (v.size() - 1) + 0.5))];
  s.max = v.back();
  for (double x : v) s.mean += x / v.size();
  return s;
}

Json to_json(const Stats& s) {
  return {{"frames", s.n}, {"median_ms", s.median}, {"p95_ms", s.p95}, {"max_ms", s.max}, {"mean_ms", s.mean}};
}

}  // namespace

BenchDriver::BenchDriver(StudioApp& app, ui::AppShell& shell, int frames, std::chrono::steady_clock::time_point start,
                         std::string json_path)
    : app_(app), shell_(shell), frames_(frames), start_(start), json_path_(std::move(json_path)) {}

void BenchDriver::enter(Phase p) {
  phase_ = p;
  in_phase_ = 0;
  phase_start_ = std::chrono::steady_clock::now();
  app_.view3d_state().always_render = p == Phase::kOrbit || p == Phase::kTrainOrbit;
}

void BenchDriver::before_frame(const ui::FrameTiming& t) {
  // The previous frame belonged to `previous_`: its time goes there.
  if (t.frame_index > 0) {
    switch (previous_) {
      case Phase::kIdle:
        idle_.push_back(t.frame_ms);
        break;
      case Phase::kOrbit:
        orbit_.push_back(t.frame_ms);
        break;
      case Phase::kTrainIdle:
        train_idle_.push_back(t.frame_ms);
        break;
      case Phase::kTrainOrbit:
        train_orbit_.push_back(t.frame_ms);
        break;
      default:
        break;
    }
  }
  ++in_phase_;
  switch (phase_) {
    case Phase::kStartup:
      if (app_.ready()) {  // the previous frame was the first with everything on screen; it ended just now
        first_frame_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
        enter(Phase::kWarmup);
      }
      break;
    case Phase::kWarmup:
      if (in_phase_ > 20) {
        app_.view3d_state().dirty = true;  // a view change: how long until all of the cloud is drawn again
        enter(Phase::kRefine);
      }
      break;
    case Phase::kRefine:
      if (in_phase_ > 1 && app_.cloud_image_complete()) {
        refine_frames_ = in_phase_ - 1;
        refine_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - phase_start_).count();
        renders_idle_ = app_.view3d_state().renders;
        enter(Phase::kIdle);
      }
      break;
    case Phase::kIdle:
      if (in_phase_ > frames_) {
        renders_idle_ = app_.view3d_state().renders - renders_idle_;
        enter(Phase::kOrbit);
      }
      break;
    case Phase::kOrbit:
      if (in_phase_ > frames_) {
        app_.training_options().log_every = 2;  // it/s shows up within the phase
        app_.start_training();
        enter(Phase::kTrainStart);
      }
      break;
    case Phase::kTrainStart: {
      // The loop runs once the session said which device it trains on (after loading the frames).
      const auto& h = app_.training_history();
      bool looping = h.step_events > 0;
      for (const std::string& m : h.messages) looping |= m.rfind("device ", 0) == 0;
      if (looping && ++train_warmup_ > 30) {
        train_steps_at_start_ = h.last_step;
        enter(Phase::kTrainIdle);
      } else if (!app_.training_running() && in_phase_ > 10) {
        std::fprintf(stderr, "scr-studio --bench: training did not start: %s\n", h.outcome.c_str());
        enter(Phase::kDone);
      }
      break;
    }
    case Phase::kTrainIdle:
      if (in_phase_ > frames_) enter(Phase::kTrainOrbit);
      break;
    case Phase::kTrainOrbit:
      if (in_phase_ > frames_) {
        const auto& h = app_.training_history();
        train_steps_at_end_ = h.last_step;
        train_steps_per_s_ = h.steps_per_s;
        app_.stop_training();
        enter(Phase::kDone);
      }
      break;
    case Phase::kDone:
      report();
      shell_.request_exit(0);
      break;
  }
  if (phase_ == Phase::kOrbit || phase_ == Phase::kTrainOrbit) app_.view3d_state().camera.orbit(3.0f, 0.0f);
  previous_ = phase_;
}

void BenchDriver::report() {
  int w = 0, h = 0;
  shell_.framebuffer_size(w, h);
  const Stats si = stats(idle_), so = stats(orbit_), ti = stats(train_idle_), to = stats(train_orbit_);
  std::printf("scr-studio bench: %zu cloud points, window %dx%d, renderer %s\n", app_.cloud_points(), w, h,
              shell_.renderer_name().c_str());
  std::printf("%-34s %7s %10s %8s %8s\n", "phase", "frames", "median ms", "p95 ms", "max ms");
  auto row = [](const char* name, const Stats& s) {
    std::printf("%-34s %7zu %10.1f %8.1f %8.1f\n", name, s.n, s.median, s.p95, s.max);
  };
  row("idle (3D view cached)", si);
  row("orbit (3D view redrawn each frame)", so);
  row("training on the CPU", ti);
  row("training + orbit", to);
  std::printf("3D redraws during the idle phase: %d\n", renders_idle_);
  std::printf("after a view change all %zu cloud points are on screen again after %d frames (%.0f ms)\n",
              app_.cloud_points(), refine_frames_, refine_ms_);
  std::printf("time from start (--scene) to the first full frame: %.2f s\n", first_frame_s_);
  std::printf("training: %.2f it/s (last step event %lld -> %lld during the training phases)\n", train_steps_per_s_,
              static_cast<long long>(train_steps_at_start_), static_cast<long long>(train_steps_at_end_));
  Json j = {{"cloud_points", app_.cloud_points()},
            {"window", {w, h}},
            {"renderer", shell_.renderer_name()},
            {"idle", to_json(si)},
            {"orbit", to_json(so)},
            {"training", to_json(ti)},
            {"training_orbit", to_json(to)},
            {"idle_3d_redraws", renders_idle_},
            {"full_cloud_after_view_change", {{"frames", refine_frames_}, {"ms", refine_ms_}}},
            {"first_full_frame_s", first_frame_s_},
            {"training_steps_per_s", train_steps_per_s_}};
  std::printf("%s\n", j.dump().c_str());
  if (!json_path_.empty()) save_json_file(json_path_, j);
  std::fflush(stdout);
}

}  // namespace scr::studio
