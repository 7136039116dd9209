#include "train/time_budget.h"

#include <algorithm>
#include <cmath>

namespace scr {

TimeBudget::TimeBudget(double budget_s, double spent_s, int64_t first_step, int64_t provisional_total)
    : budget_s_(budget_s), spent_s_(std::max(0.0, spent_s)), first_step_(first_step), planned_(provisional_total) {}

int64_t TimeBudget::plan(int64_t step, double session_s) {
  if (spent(session_s)) return planned_ = step;
  const int64_t done = step - first_step_;
  if (probe_step_ < 0) {
    if (done >= kSkipSteps) {
      probe_step_ = step;
      probe_s_ = session_s;
    }
    return planned_ = std::max(planned_, step + 1);
  }
  const double over_s = session_s - probe_s_;
  if (step - probe_step_ >= kProbeSteps && over_s > 0) rate_ = (step - probe_step_) / over_s;
  if (rate_ <= 0) return planned_ = std::max(planned_, step + 1);
  const double left_s = budget_s_ - used_s(session_s);
  const double more = std::floor(rate_ * left_s);
  // The whole remaining budget at the measured rate, never past what an int64 holds.
  planned_ = step + std::max<int64_t>(1, static_cast<int64_t>(std::min(more, 1e15)));
  return planned_;
}

}  // namespace scr
