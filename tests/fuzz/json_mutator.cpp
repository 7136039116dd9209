// A structure-aware mutator for the JSON targets (fuzz_scene_config, fuzz_model_json, fuzz_train_state):
// byte-level mutation seldom turns JSON into other valid JSON of another shape (a number where text belongs,
// 1e20 where an int belongs, a key dropped), which is what the readers must refuse by name. Half of the
// mutations parse the input and change one value: another type, an edge number, a key removed or added, an
// element removed or doubled; the other half (and inputs that are not JSON) are libFuzzer's own.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "core/json_io.h"

extern "C" size_t LLVMFuzzerMutate(uint8_t* data, size_t size, size_t max_size);

namespace {

using scr::Json;

void collect(Json& j, std::vector<Json*>& out) {
  out.push_back(&j);
  if (j.is_structured())
    for (Json& child : j) collect(child, out);
}

Json edge_value(std::mt19937& rng) {
  static const char* const kValues[] = {"0",
                                        "-1",
                                        "1",
                                        "7",
                                        "0.5",
                                        "640.9",
                                        "1e20",
                                        "-1e20",
                                        "1e300",
                                        "-1e300",
                                        "5e-324",
                                        "2147483648",
                                        "-2147483649",
                                        "9223372036854775807",
                                        "9223372036854775808",
                                        "18446744073709551615",
                                        "-9223372036854775808",
                                        "true",
                                        "false",
                                        "null",
                                        "\"\"",
                                        "\"text\"",
                                        "\"fp32\"",
                                        "\"bf16\"",
                                        "\"none\"",
                                        "\"calibrated\"",
                                        "\"checkpoint-3\"",
                                        "\"../x\"",
                                        "\"scr-checkpoint-1\"",
                                        "\"scr-model-1\"",
                                        "[]",
                                        "{}",
                                        "[1, 2, 3]",
                                        "[[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]",
                                        "{\"width\": 64}",
                                        "[null]"};
  return Json::parse(kValues[rng() % (sizeof kValues / sizeof kValues[0])]);
}

const char* known_key(std::mt19937& rng) {
  static const char* const kKeys[] = {"model",        "width",
                                      "height",       "fx",
                                      "fy",           "cx",
                                      "cy",           "batch_norm",
                                      "levels",       "input_width",
                                      "input_height", "centre",
                                      "precision",    "init_model",
                                      "format",       "step",
                                      "total_steps",  "options",
                                      "batch_size",   "set",
                                      "files",        "name",
                                      "bytes",        "crc32",
                                      "registration", "color",
                                      "depth",        "color_from_depth",
                                      "depth_unit_m", "color_extension",
                                      "description"};
  return kKeys[rng() % (sizeof kKeys / sizeof kKeys[0])];
}

void mutate(Json& root, std::mt19937& rng) {
  std::vector<Json*> nodes;
  collect(root, nodes);
  Json& j = *nodes[rng() % nodes.size()];
  switch (rng() % 6) {
    case 0:
    case 1:
      j = edge_value(rng);
      return;
    case 2:
      if (j.is_object() && !j.empty()) {
        auto it = j.begin();
        std::advance(it, rng() % j.size());
        j.erase(it);
      } else if (j.is_array() && !j.empty()) {
        j.erase(j.begin() + static_cast<std::ptrdiff_t>(rng() % j.size()));
      }
      return;
    case 3:
      if (j.is_object()) j[known_key(rng)] = edge_value(rng);
      if (j.is_array()) j.push_back(j.empty() ? edge_value(rng) : j[rng() % j.size()]);
      return;
    case 4:
      if (j.is_number()) j = j.get<double>() * (rng() % 2 ? -1.0 : 1e10);
      if (j.is_string()) j = j.get<std::string>() + std::string(1, static_cast<char>(rng() % 256));
      return;
    default:
      j = Json::array({j});  // one level deeper
  }
}

}  // namespace

extern "C" size_t LLVMFuzzerCustomMutator(uint8_t* data, size_t size, size_t max_size, unsigned int seed) {
  std::mt19937 rng(seed);
  if (rng() % 2 == 0) return LLVMFuzzerMutate(data, size, max_size);
  Json j = Json::parse(data, data + size, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return LLVMFuzzerMutate(data, size, max_size);
  const int mutations = 1 + static_cast<int>(rng() % 3);
  for (int i = 0; i < mutations; ++i) mutate(j, rng);
  // A byte appended to a string may leave invalid UTF-8 (which no parsed input holds): replaced, not thrown.
  const std::string out = j.dump(-1, ' ', false, Json::error_handler_t::replace);
  if (out.size() > max_size) return LLVMFuzzerMutate(data, size, max_size);
  std::memcpy(data, out.data(), out.size());
  return out.size();
}
