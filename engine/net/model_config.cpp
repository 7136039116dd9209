#include "net/model_config.h"

#include <vector>

#include "core/error.h"
#include "core/options.h"

namespace scr {

Json ModelConfig::to_json() const {
  return {{"width", width},
          {"batch_norm", batch_norm},
          {"levels", levels},
          {"input_width", input_width},
          {"input_height", input_height},
          {"centre", {centre.x(), centre.y(), centre.z()}}};
}

ModelConfig ModelConfig::from_json(const Json& j, const std::string& where) {
  ModelConfig c;
  json_get(j, "width", c.width, where);
  json_get(j, "batch_norm", c.batch_norm, where);
  json_get(j, "levels", c.levels, where);  // models from before the option have none: 7, Table 1
  json_get(j, "input_width", c.input_width, where);
  json_get(j, "input_height", c.input_height, where);
  if (j.contains("centre")) {
    std::vector<double> v;
    json_get(j, "centre", v, where);
    if (v.size() != 3) fail(where, "centre must be 3 numbers");
    c.centre = Eigen::Vector3d(v[0], v[1], v[2]);
  }
  try {
    c.check();
  } catch (const Error& e) {
    fail(where, e.what());
  }
  return c;
}

void ModelConfig::check() const {
  check_range("width", width, 0.05, 4.0);
  check_range("levels", levels, 1, 7);
  check_range("input_width", input_width, 16, kMaxInputSide);
  check_range("input_height", input_height, 16, kMaxInputSide);
  check_that(int64_t{input_width} * input_height <= kMaxInputPixels, "input_width x input_height",
             "must be at most " + std::to_string(kMaxInputPixels) + " pixels (2048x1536)");
  check_that(centre.allFinite(), "centre", "must be finite");
}

ModelFile ModelFile::from_json(const Json& j, const std::string& where) {
  if (!j.contains("model")) fail(where, "no 'model' section (not a scr model folder?)");
  ModelFile f;
  f.config = ModelConfig::from_json(j["model"], where);
  f.precision = j.value("precision", std::string("fp32"));
  f.init_model = j.value("init_model", std::string());
  return f;
}

ModelFile read_model_file(const fs::path& path) { return ModelFile::from_json(load_json_file(path), path.string()); }

}  // namespace scr
