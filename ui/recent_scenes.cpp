#include "recent_scenes.h"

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

std::vector<std::string> load_recent_scenes(const fs::path& file) {
  std::vector<std::string> out;
  std::error_code ec;
  if (!fs::exists(file, ec)) return out;
  try {
    Json j = load_json_file(file);
    for (const Json& e : j.value("scenes", Json::array()))
      if (e.is_string() && out.size() < kMaxRecent) out.push_back(e.get<std::string>());
  } catch (const std::exception& e) {
    log_warn("recent scenes: ", e.what());
  }
  return out;
}

std::vector<std::string> remember_scene(const fs::path& file, std::vector<std::string> recent, const std::string& dir) {
  recent.erase(std::remove(recent.begin(), recent.end(), dir), recent.end());
  recent.insert(recent.begin(), dir);
  if (recent.size() > kMaxRecent) recent.resize(kMaxRecent);
  try {
    save_json_file(file, Json{{"scenes", recent}});
  } catch (const std::exception& e) {
    log_warn("recent scenes: ", e.what());
  }
  return recent;
}

}  // namespace scr::ui
