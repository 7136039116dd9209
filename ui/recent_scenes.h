// The list of recently opened scenes, persisted as JSON in $XDG_CONFIG_HOME/scr/recent.json (else
// ~/.config/scr/recent.json): newest first, at most kMaxRecent, no duplicates.
#pragma once

#include <string>
#include <vector>

#include "core/fs.h"

namespace scr::ui {

constexpr size_t kMaxRecent = 12;

fs::path default_recent_file();
// A missing or unreadable file is an empty list (a corrupt one is logged as a warning).
std::vector<std::string> load_recent_scenes(const fs::path& file);
// Moves `dir` to the front and writes the file (failures are logged, never thrown).
std::vector<std::string> remember_scene(const fs::path& file, std::vector<std::string> recent, const std::string& dir);

}  // namespace scr::ui
