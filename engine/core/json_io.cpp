#include "core/json_io.h"

#include "core/error.h"

namespace scr {

Json parse_json_text(const std::string& text, const std::string& where) {
  try {
    return Json::parse(text);
  } catch (const Json::exception& e) {  // parse_error, and out_of_range for a number like 1e999
    fail(where, std::string("invalid JSON: ") + e.what());
  }
}

Json load_json_file(const fs::path& path) { return parse_json_text(read_file_text(path), path.string()); }

void save_json_file(const fs::path& path, const Json& json) { write_file_atomic(path, json.dump(2) + "\n"); }

}  // namespace scr
