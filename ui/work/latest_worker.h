// Background work for the Studio with plain-data hand-over: a worker thread that runs the latest request
// only (older, unstarted requests are dropped, so scrubbing a slider never queues work) and publishes each
// result as an immutable snapshot; the GUI takes it under a short lock and notices new ones by version.
#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

namespace scr::ui {

// The latest published value of a producer (any thread) for a consumer (the GUI): publish() replaces it,
// take() returns it with a version that grows with every publish.
template <typename T>
class SnapshotSlot {
 public:
  void publish(std::shared_ptr<const T> value) {
    std::lock_guard<std::mutex> lock(mutex_);
    value_ = std::move(value);
    ++version_;
  }
  std::shared_ptr<const T> take(uint64_t* version = nullptr) const {
    std::lock_guard<std::mutex> lock(mutex_);
    if (version) *version = version_;
    return value_;
  }
  uint64_t version() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return version_;
  }

 private:
  mutable std::mutex mutex_;
  std::shared_ptr<const T> value_;
  uint64_t version_ = 0;
};

// One worker thread running `work(request, cancelled)` for the newest request. `cancelled()` turns true when
// a newer request arrived or the worker is being destroyed (long work may return early; its result is then
// dropped). Exceptions must be turned into results by `work` itself.
template <typename Request, typename Result>
class LatestWorker {
 public:
  using Work = std::function<Result(const Request&, const std::function<bool()>& cancelled)>;

  explicit LatestWorker(Work work) : work_(std::move(work)), thread_([this] { loop(); }) {}
  ~LatestWorker() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      quit_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  LatestWorker(const LatestWorker&) = delete;
  LatestWorker& operator=(const LatestWorker&) = delete;

  void request(Request r) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      pending_ = std::move(r);
      ++generation_;
    }
    cv_.notify_all();
  }
  // True while a request is waiting or being worked on.
  bool busy() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return pending_.has_value() || working_;
  }
  std::shared_ptr<const Result> result(uint64_t* version = nullptr) const { return results_.take(version); }
  uint64_t version() const { return results_.version(); }

 private:
  void loop() {
    for (;;) {
      Request r;
      uint64_t gen;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        cv_.wait(lock, [&] { return quit_ || pending_.has_value(); });
        if (quit_) return;
        r = std::move(*pending_);
        pending_.reset();
        gen = generation_;
        working_ = true;
      }
      auto cancelled = [this, gen] {
        std::lock_guard<std::mutex> lock(mutex_);
        return quit_ || generation_ != gen;
      };
      auto out = std::make_shared<const Result>(work_(r, cancelled));
      bool drop = cancelled();
      if (!drop) results_.publish(std::move(out));
      std::lock_guard<std::mutex> lock(mutex_);
      working_ = false;
    }
  }

  Work work_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::optional<Request> pending_;
  uint64_t generation_ = 0;
  bool working_ = false;
  bool quit_ = false;
  SnapshotSlot<Result> results_;
  std::thread thread_;  // last: started after everything it uses
};

}  // namespace scr::ui
