// A one-line progress bar for the CLI: "label  [#####.....] 123/456  12.3 it/s  ETA 0:42  loss 0.12".
// Redraws at most 4 times a second on a terminal; prints a line every 10 % when stderr is not a terminal.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace scr {

class ProgressBar {
 public:
  ProgressBar(std::string label, int64_t total);
  // `done` items finished; `extra` is appended (e.g. "loss 0.123").
  void update(int64_t done, const std::string& extra = "");
  void finish(const std::string& extra = "");
  // Use a rate measured elsewhere (e.g. a resumed run's steps/s) instead of done / elapsed.
  void set_rate(double items_per_s) { rate_override_ = items_per_s; }
  // Count the elapsed time ("took") from `seconds` ago: for work timed elsewhere that began before the bar
  // was made (a training run's bar appears with its first logged step).
  void set_elapsed(double seconds);
  // A new total (a run whose length is fitted to a time budget as it goes).
  void set_total(int64_t total) { total_ = total; }

  double elapsed_s() const;

 private:
  void draw(int64_t done, const std::string& extra, bool final_line);
  std::string label_;
  int64_t total_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  int last_decile_ = -1;
  bool tty_;
  bool finished_ = false;
  double rate_override_ = 0;
};

// "1:02:03" / "2:03" for a duration in seconds.
std::string format_duration(double seconds);

}  // namespace scr
