// The Studio's background-work classes (ui/work/latest_worker.h): the newest request wins, results are handed
// over as snapshots. Header-only and GUI-free, so these also run under ThreadSanitizer (scripts/tsan.sh).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "work/latest_worker.h"

namespace scr {

TEST(ui, latest_worker_runs_the_newest_request) {
  std::atomic<int> started{0};
  ui::LatestWorker<int, int> worker([&](const int& x, const std::function<bool()>&) {
    ++started;
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    return x * 10;
  });
  for (int i = 1; i <= 20; ++i) worker.request(i);
  for (int k = 0; k < 200 && (worker.busy() || !worker.result()); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(worker.result());
  EXPECT_EQ(*worker.result(), 200);
  EXPECT_LT(started.load(), 20);  // the stale requests in between were dropped
}

// Several threads request while the consumer takes snapshots (the GUI's pattern with a slider scrubbed from
// callbacks): every snapshot seen is a whole result of some request, versions only grow, and the last request
// is the last result. Under TSan any unsynchronised hand-over is a report.
TEST(ui, latest_worker_hands_over_whole_snapshots_across_threads) {
  struct Result {
    int request = 0;
    std::vector<int> values;
  };
  ui::LatestWorker<int, Result> worker([](const int& x, const std::function<bool()>& cancelled) {
    Result r{x, {}};
    for (int i = 0; i < 64 && !cancelled(); ++i) r.values.push_back(x + i);
    return r;
  });
  std::vector<std::thread> producers;
  for (int t = 0; t < 3; ++t)
    producers.emplace_back([&worker, t] {
      for (int i = 0; i < 200; ++i) worker.request(t * 1000 + i);
    });
  uint64_t last_version = 0;
  int seen = 0;
  auto check = [&] {
    uint64_t version = 0;
    std::shared_ptr<const Result> r = worker.result(&version);
    EXPECT_GE(version, last_version);
    last_version = version;
    if (!r) return;
    ++seen;
    ASSERT_EQ(r->values.size(), 64u);  // a cancelled (partial) result is never published
    for (int i = 0; i < 64; ++i) ASSERT_EQ(r->values[i], r->request + i);
  };
  for (int k = 0; k < 500; ++k) check();
  for (auto& p : producers) p.join();
  worker.request(424242);
  for (int k = 0; k < 500 && (worker.busy() || !worker.result() || worker.result()->request != 424242); ++k) {
    check();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  check();  // the last result, whole
  ASSERT_TRUE(worker.result());
  EXPECT_EQ(worker.result()->request, 424242);
  EXPECT_GT(seen, 0);
}

}  // namespace scr
