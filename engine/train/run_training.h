// Driving a TrainingSession to its end on the calling thread: what `scr train` and each scene of `scr bench
// scenes` do with one (the Studio drains the same events once per frame instead). Torch-free.
#pragma once

#include <functional>

#include "train/training_session.h"

namespace scr {

// start(), then each event to `on_event` as it arrives (polled every 50 ms), and stop() once, when
// `should_stop` first returns true (the run writes a checkpoint and ends with kStopped). Returns the last event:
// kFinished, kStopped or kFailed (a kFailed with the job's error when the run ended without one).
TrainEvent run_training_to_end(TrainingSession& session, const std::function<void(const TrainEvent&)>& on_event,
                               const std::function<bool()>& should_stop = {});

// A kValidation event as one line: "step 500: validation on 40 test frames: median coordinate error 8.3 cm,
// 4.5 % within 5 cm / 5 deg (median 17.0 cm, 3.40 deg)".
std::string describe_validation(const TrainEvent& event);

}  // namespace scr
