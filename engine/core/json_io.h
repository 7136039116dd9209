// JSON config files (nlohmann::json): load with errors that name the file and the line, save atomically.
#pragma once

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/fs.h"

namespace scr {

using Json = nlohmann::json;

// Parses `text` (a file's content; `where` names it in errors): invalid JSON, a number beyond double's range
// (1e999) and the like are scr::Error "<where>: invalid JSON: ...". load_json_file = read_file_text + this.
Json parse_json_text(const std::string& text, const std::string& where);
Json load_json_file(const fs::path& path);
void save_json_file(const fs::path& path, const Json& json);

// Reads `key` of `json` into `value` if present; throws scr::Error("<where>: <key>: ...") on a type mismatch.
template <typename T>
void json_get(const Json& json, const char* key, T& value, const std::string& where) {
  auto it = json.find(key);
  if (it == json.end() || it->is_null()) return;
  try {
    value = it->get<T>();
  } catch (const std::exception& e) {
    throw Error(where + ": key '" + key + "': " + e.what());
  }
}

}  // namespace scr
