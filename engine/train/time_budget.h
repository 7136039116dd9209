// A training run's length fitted to a time budget (TrainOptions::minutes): how many steps fit follows from the
// step rate the run measures as it goes, so that the schedule (warm-up, cosine) ends at its last rate when the
// time is up. Torch-free and clock-free: the caller passes the seconds (tests inject them).
#pragma once

#include <cstdint>

namespace scr {

class TimeBudget {
 public:
  // Steps a session runs before the rate is measured (the first steps allocate and warm caches), then the
  // steps of the probe, the shortest stretch a rate is taken over.
  static constexpr int64_t kSkipSteps = 5;
  static constexpr int64_t kProbeSteps = 20;

  // budget_s > 0: the run's whole budget; spent_s: what earlier sessions of the run used (a resumed run's
  // train_state.json); first_step: the step this session starts at; provisional_total: the planned length
  // until the probe has measured a rate (the warm-up's rate does not depend on it).
  TimeBudget(double budget_s, double spent_s, int64_t first_step, int64_t provisional_total);

  // After each step: `step` the steps done (the run's count), `session_s` this session's seconds so far (all
  // of its time: steps, validations, checkpoints). Returns the run's planned length in steps: the
  // provisional one before the probe ends; then the steps done plus the measured rate (steps since the probe
  // began over the seconds since then) times the time left, at least step + 1 while time is left; once the
  // budget is spent, `step` (the run ends there).
  int64_t plan(int64_t step, double session_s);

  bool spent(double session_s) const { return spent_s_ + session_s >= budget_s_; }
  double budget_s() const { return budget_s_; }
  double used_s(double session_s) const { return spent_s_ + session_s; }
  double steps_per_s() const { return rate_; }  // 0 until the probe has measured it
  bool measured() const { return rate_ > 0; }

 private:
  double budget_s_, spent_s_;
  int64_t first_step_, planned_;
  int64_t probe_step_ = -1;  // where the probe began (-1: not yet)
  double probe_s_ = 0;
  double rate_ = 0;
};

}  // namespace scr
