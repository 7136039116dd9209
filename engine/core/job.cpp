#include "core/job.h"

#include "core/error.h"

namespace scr {

Job::~Job() {
  request_stop();
  join();
}

void Job::start(Body body) {
  if (running()) throw Error("job: already running");
  join();
  stop_ = false;
  paused_ = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    state_ = State::kRunning;
    error_.clear();
  }
  thread_ = std::thread([this, body = std::move(body)] {
    State end = State::kFinished;
    std::string message;
    try {
      body(*this);
    } catch (const std::exception& e) {
      end = State::kFailed;
      message = e.what();
    }
    std::lock_guard<std::mutex> lock(mutex_);
    state_ = end;
    error_ = message;
  });
}

void Job::request_stop() {
  stop_ = true;
  cv_.notify_all();
}

void Job::pause() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (state_ != State::kRunning) return;
  paused_ = true;
  state_ = State::kPaused;
}

void Job::resume() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (state_ != State::kPaused) return;
    paused_ = false;
    state_ = State::kRunning;
  }
  cv_.notify_all();
}

void Job::join() {
  if (thread_.joinable()) thread_.join();
}

void Job::wait_while_paused() {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait(lock, [&] { return !paused_.load() || stop_.load(); });
}

Job::State Job::state() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_;
}

bool Job::running() const {
  State s = state();
  return s == State::kRunning || s == State::kPaused;
}

std::string Job::error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

}  // namespace scr
