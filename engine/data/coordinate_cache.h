// A disk cache of scene coordinate images, so each scene's coordinates are made once. Entries live under
// <cache_dir>/coords-v3/<scene hash>/<W>x<H>-<registration>/<seq>/<frame>.bin in the compact form of
// compact_coords.h (3 bytes a pixel: 0.92 MB a frame at 640x480, 58 kB at 160x120; the float32 XYZ of
// coords-v2 took 3.7 MB). Each entry records the key it was made
// from (source files' sizes and mtimes, the scene config, the resolution); a mismatch is a miss. The cache
// never writes into the scene folder, and a cache directory that cannot be written disables it with a warning.
#pragma once

#include <atomic>
#include <memory>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "core/fs.h"
#include "data/compact_coords.h"

namespace scr {

class CoordinateCache {
 public:
  CoordinateCache() = default;  // disabled
  explicit CoordinateCache(fs::path root) : root_(std::move(root)) {}

  bool enabled() const { return !root_.empty() && !*disabled_; }
  // Looks up `key` at `relative` (a path below the root). Returns the entry on a hit; a damaged or truncated
  // entry is a miss.
  std::optional<CompactCoords> get(const fs::path& relative, const std::string& key) const;
  void put(const fs::path& relative, const std::string& key, const CompactCoords& coords) const;
  // An entry's bytes as get() reads them (the fuzz target feeds it any bytes); nullopt where they are not an
  // entry of `key`.
  static std::optional<CompactCoords> parse(const std::vector<uint8_t>& bytes, const std::string& key);
  const fs::path& root() const { return root_; }

 private:
  fs::path root_;
  // Shared by copies (a Scene is copyable): one failed write disables the cache for all of them.
  std::shared_ptr<std::atomic<bool>> disabled_ = std::make_shared<std::atomic<bool>>(false);
};

}  // namespace scr
