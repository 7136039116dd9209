#include "core/progress.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace scr {

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  long s = static_cast<long>(std::lround(seconds));
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  return buf;
}

ProgressBar::ProgressBar(std::string label, int64_t total)
    : label_(std::move(label)),
      total_(total),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_ - std::chrono::seconds(1)),
      tty_(::isatty(2) != 0) {}

double ProgressBar::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void ProgressBar::set_elapsed(double seconds) {
  start_ = std::chrono::steady_clock::now() -
           std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(seconds));
}

void ProgressBar::update(int64_t done, const std::string& extra) {
  auto now = std::chrono::steady_clock::now();
  if (tty_) {
    if (now - last_draw_ < std::chrono::milliseconds(250)) return;
    last_draw_ = now;
    draw(done, extra, false);
  } else {
    int decile = total_ > 0 ? static_cast<int>(10 * done / total_) : 0;
    if (decile == last_decile_) return;
    last_decile_ = decile;
    draw(done, extra, true);
  }
}

void ProgressBar::finish(const std::string& extra) {
  if (finished_) return;
  finished_ = true;
  // Off a terminal the last decile line may already have been printed.
  if (!tty_ && last_decile_ == 10 && extra.empty()) return;
  draw(total_, extra, true);
}

void ProgressBar::draw(int64_t done, const std::string& extra, bool final_line) {
  double t = elapsed_s();
  double rate = rate_override_ > 0 ? rate_override_ : (t > 0 ? done / t : 0.0);
  double eta = rate > 0 ? (total_ - done) / rate : NAN;
  constexpr int kWidth = 24;
  int filled = total_ > 0 ? static_cast<int>(kWidth * std::min<int64_t>(done, total_) / total_) : 0;
  std::string bar(filled, '#');
  bar += std::string(kWidth - filled, '.');
  std::fprintf(stderr, "%s%s [%s] %lld/%lld  %.1f it/s  %s %s  %s%s", tty_ ? "\r\033[K" : "", label_.c_str(),
               bar.c_str(), static_cast<long long>(done), static_cast<long long>(total_), rate,
               done >= total_ ? "took" : "ETA", format_duration(done >= total_ ? t : eta).c_str(), extra.c_str(),
               final_line ? "\n" : "");
  std::fflush(stderr);
}

}  // namespace scr
