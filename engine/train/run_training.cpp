#include "train/run_training.h"

#include <chrono>
#include <cstdio>
#include <thread>

namespace scr {

TrainEvent run_training_to_end(TrainingSession& session, const std::function<void(const TrainEvent&)>& on_event,
                               const std::function<bool()>& should_stop) {
  using Kind = TrainEvent::Kind;
  session.start();
  bool stop_sent = false;
  std::optional<TrainEvent> last;
  while (!last) {
    if (!stop_sent && should_stop && should_stop()) {
      session.stop();
      stop_sent = true;
    }
    std::optional<TrainEvent> ev = session.poll();
    if (!ev) {
      if (session.running()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        continue;
      }
      if (!(ev = session.poll())) break;  // the job ended; what it left is drained above
    }
    if (on_event) on_event(*ev);
    if (ev->kind == Kind::kFinished || ev->kind == Kind::kStopped || ev->kind == Kind::kFailed) last = *ev;
  }
  session.wait();
  if (last) return *last;
  TrainEvent failed;
  failed.kind = Kind::kFailed;
  failed.message = session.error().empty() ? "the training ended without a result" : session.error();
  return failed;
}

std::string describe_validation(const TrainEvent& ev) {
  char line[320];
  std::snprintf(line, sizeof line,
                "step %lld: validation on %d test frames: median coordinate error %.1f cm, %.1f %% within 5 cm / 5 deg "
                "(median %.1f cm, %.2f deg)",
                static_cast<long long>(ev.step), ev.validation.frames, 100 * ev.validation.median_coord_error_m,
                100 * ev.validation.within_share, 100 * ev.validation.median_translation_m,
                ev.validation.median_rotation_deg);
  return line;
}

}  // namespace scr
