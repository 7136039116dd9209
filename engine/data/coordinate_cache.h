// A disk cache of scene coordinate images, so each scene's coordinates are made once. Entries live under
// <cache_dir>/coords-v2/<scene hash>/<W>x<H>-<registration>/<seq>/<frame>.bin (float32 x 3 per pixel, NaN
// where invalid: 3.7 MB a frame at 640x480, 230 kB at 160x120). Each entry records the key it was made
// from (source files' sizes and mtimes, the scene config, the resolution); a mismatch is a miss. The cache
// never writes into the scene folder, and a cache directory that cannot be written disables it with a warning.
#pragma once

#include <atomic>
#include <memory>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "core/fs.h"

namespace scr {

class CoordinateCache {
 public:
  CoordinateCache() = default;  // disabled
  explicit CoordinateCache(fs::path root) : root_(std::move(root)) {}

  bool enabled() const { return !root_.empty() && !*disabled_; }
  // Looks up `key` at `relative` (a path below the root). Returns CV_32FC3 coordinates on a hit.
  std::optional<cv::Mat> get(const fs::path& relative, const std::string& key) const;
  void put(const fs::path& relative, const std::string& key, const cv::Mat& coords) const;
  const fs::path& root() const { return root_; }

 private:
  fs::path root_;
  // Shared by copies (a Scene is copyable): one failed write disables the cache for all of them.
  std::shared_ptr<std::atomic<bool>> disabled_ = std::make_shared<std::atomic<bool>>(false);
};

}  // namespace scr
