#include "vis/recent_scenes.h"

#include <algorithm>
#include <cstdlib>

#include "core/json_io.h"
#include "core/log.h"

namespace scr::ui {

fs::path default_recent_file() {
  if (const char* x = std::getenv("XDG_CONFIG_HOME"); x && *x) return fs::path(x) / "scr" / "recent.json";
  if (const char* h = std::getenv("HOME"); h && *h) return fs::path(h) / ".config" / "scr" / "recent.json";
  return fs::temp_directory_path() / "scr-recent.json";
}

RecentItems load_recent_items(const fs::path& file) {
  RecentItems out;
  std::error_code ec;
  if (!fs::exists(file, ec)) return out;
  try {
    Json j = load_json_file(file);
    for (auto [key, list] : {std::make_pair("scenes", &out.scenes), std::make_pair("models", &out.models)})
      for (const Json& e : j.value(key, Json::array()))
        if (e.is_string() && list->size() < kMaxRecent) list->push_back(e.get<std::string>());
  } catch (const std::exception& e) {
    log_warn("recent scenes and models: ", e.what());
  }
  return out;
}

void remember_recent(const fs::path& file, RecentItems& items, RecentKind kind, const std::string& dir) {
  std::vector<std::string>& recent = kind == RecentKind::kScene ? items.scenes : items.models;
  recent.erase(std::remove(recent.begin(), recent.end(), dir), recent.end());
  recent.insert(recent.begin(), dir);
  if (recent.size() > kMaxRecent) recent.resize(kMaxRecent);
  try {
    save_json_file(file, Json{{"scenes", items.scenes}, {"models", items.models}});
  } catch (const std::exception& e) {
    log_warn("recent scenes and models: ", e.what());
  }
}

}  // namespace scr::ui
