// A stoppable, pausable background job: one worker thread running a function that polls `should_stop()`
// and calls `wait_while_paused()` at safe points. Training, evaluation and live localisation run in one.
#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

namespace scr {

class Job {
 public:
  enum class State { kIdle, kRunning, kPaused, kFinished, kFailed };

  // The body gets the job itself so it can poll it. An exception thrown by the body marks the job kFailed
  // and its message is kept in error().
  using Body = std::function<void(Job&)>;

  Job() = default;
  ~Job();
  Job(const Job&) = delete;
  Job& operator=(const Job&) = delete;

  void start(Body body);  // throws scr::Error if already running
  void request_stop();
  void pause();
  void resume();
  void join();

  bool should_stop() const { return stop_.load(); }
  // Blocks while paused (returns at once when not paused or when stop was requested).
  void wait_while_paused();

  State state() const;
  bool running() const;
  std::string error() const;

 private:
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> paused_{false};
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  State state_ = State::kIdle;
  std::string error_;
};

}  // namespace scr
