#include "core/json_io.h"

#include "core/error.h"

namespace scr {

Json load_json_file(const fs::path& path) {
  std::string text = read_file_text(path);
  try {
    return Json::parse(text);
  } catch (const Json::exception& e) {  // parse_error, and out_of_range for a number like 1e999
    fail(path.string(), std::string("invalid JSON: ") + e.what());
  }
}

void save_json_file(const fs::path& path, const Json& json) { write_file_atomic(path, json.dump(2) + "\n"); }

}  // namespace scr
