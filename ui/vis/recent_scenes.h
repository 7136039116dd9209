// The recently opened scenes and models, persisted as JSON ({"scenes": [...], "models": [...]}) in
// $XDG_CONFIG_HOME/scr/recent.json (else ~/.config/scr/recent.json): newest first, at most kMaxRecent of each,
// no duplicates.
#pragma once

#include <string>
#include <vector>

#include "core/fs.h"

namespace scr::ui {

constexpr size_t kMaxRecent = 12;

struct RecentItems {
  std::vector<std::string> scenes, models;
};
enum class RecentKind { kScene, kModel };

fs::path default_recent_file();
// A missing or unreadable file is an empty list (a corrupt one is logged as a warning).
RecentItems load_recent_items(const fs::path& file);
inline std::vector<std::string> load_recent_scenes(const fs::path& file) { return load_recent_items(file).scenes; }
// Moves `dir` to the front of its list in `items` and writes the file (failures are logged, never thrown).
void remember_recent(const fs::path& file, RecentItems& items, RecentKind kind, const std::string& dir);

}  // namespace scr::ui
