#include "net/model_config.h"

#include <cmath>
#include <vector>

#include "core/error.h"
#include "core/options.h"

namespace scr {
namespace {

// `key` of `j` as text ("" when absent or null); anything else is an error naming the file and the key.
std::string text_at(const Json& j, const char* key, const std::string& where) {
  const auto it = j.find(key);
  if (it == j.end() || it->is_null()) return "";
  if (!it->is_string()) fail(where, std::string(key) + ": " + it->dump() + " is not text");
  return it->get<std::string>();
}

}  // namespace

const std::vector<OptionField<ModelConfig>>& model_config_fields() {
  using M = ModelConfig;
  static const std::vector<OptionField<M>> fields = {
      text_field<M>("architecture", "architecture", "table1|local", &M::architecture,
                    "network: table1 (the paper's full-frame encoder-decoder, output at the input's resolution) or "
                    "local (a shallow network of small receptive field, one output per 8 x 8 input pixels)"),
      number_field<M>("width", "width", "", 0.05, 4.0, &M::width, "network width multiplier (1 = the paper's)"),
      bool_field<M>("batch_norm", "batch-norm", &M::batch_norm, "BatchNorm after each layer (not in the paper)"),
      int_field<M>("levels", "levels", "", 1, 7, &M::levels,
                   "encoder-decoder levels (7 = the paper's Table 1; fewer leave the deepest out)"),
      int_field<M>("input_width", "input-width", "px", 16, kMaxInputSide, &M::input_width, "network input width"),
      int_field<M>("input_height", "input-height", "px", 16, kMaxInputSide, &M::input_height, "network input height"),
  };
  return fields;
}

int output_stride_of(const std::string& architecture) { return architecture == kLocal ? 8 : 1; }
int ModelConfig::output_width() const { return (input_width + output_stride() - 1) / output_stride(); }
int ModelConfig::output_height() const { return (input_height + output_stride() - 1) / output_stride(); }

Json ModelConfig::to_json() const {
  Json j = fields_to_json(model_config_fields(), *this);
  j["centre"] = {centre.x(), centre.y(), centre.z()};
  return j;
}

ModelConfig ModelConfig::from_json(const Json& j, const std::string& where) {
  if (!j.is_object()) fail(where, "model: must be a JSON object");
  ModelConfig c;
  // Absent keys keep their defaults (models from before `levels` have none: 7, Table 1); other keys are left
  // to newer versions.
  for (const OptionField<ModelConfig>& f : model_config_fields()) {
    const auto it = j.find(f.key);
    if (it != j.end() && !it->is_null()) f.set_json(c, *it, where + ": key '" + f.key + "'");
  }
  if (j.contains("centre") && !j["centre"].is_null()) {
    const Json& v = j["centre"];
    if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
      fail(where, "centre must be 3 numbers, found " + v.dump());
    c.centre = Eigen::Vector3d(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
  }
  try {
    c.check();
  } catch (const Error& e) {
    fail(where, e.what());
  }
  return c;
}

void ModelConfig::check() const {
  fields_check(model_config_fields(), *this);  // each field's range or choices
  check_that(input_width % output_stride() == 0 && input_height % output_stride() == 0, "input_width x input_height",
             "must be multiples of " + std::to_string(output_stride()) + " for the " + architecture + " network");
  check_that(int64_t{input_width} * input_height <= kMaxInputPixels, "input_width x input_height",
             "must be at most " + std::to_string(kMaxInputPixels) + " pixels (2048x1536)");
  check_that(centre.allFinite(), "centre", "must be finite");
}

ModelFile ModelFile::from_json(const Json& j, const std::string& where) {
  if (!j.contains("model")) fail(where, "no 'model' section (not a scr model folder?)");
  ModelFile f;
  f.config = ModelConfig::from_json(j["model"], where);
  f.precision = text_at(j, "precision", where);
  if (f.precision.empty()) f.precision = "fp32";  // models from before the key
  if (f.precision != "fp32" && f.precision != "bf16")
    fail(where, "precision '" + f.precision + "' is not fp32 or bf16");
  f.init_model = text_at(j, "init_model", where);
  if (j.contains("training_scene") && !j["training_scene"].is_null())
    f.training_scene = TrainingScene::from_json(j["training_scene"], where + ": training_scene");
  return f;
}

Json TrainingScene::to_json() const {
  Json j = {{"name", name}};
  if (has_camera)
    j["camera"] = {{"width", camera.width}, {"height", camera.height}, {"fx", camera.fx},
                   {"fy", camera.fy},       {"cx", camera.cx},         {"cy", camera.cy}};
  if (has_box)
    j["bounding_box"] = {{"min", {box_min.x(), box_min.y(), box_min.z()}},
                         {"max", {box_max.x(), box_max.y(), box_max.z()}}};
  return j;
}

TrainingScene TrainingScene::from_json(const Json& j, const std::string& where) {
  if (!j.is_object()) fail(where, "must be a JSON object");
  TrainingScene t;
  t.name = text_at(j, "name", where);
  auto number = [&](const Json& o, const char* key, const std::string& in) {
    const auto it = o.find(key);
    if (it == o.end() || !it->is_number()) fail(where, in + ": '" + key + "' must be a number");
    const double v = it->get<double>();
    if (!std::isfinite(v)) fail(where, in + ": '" + key + "' must be finite");
    return v;
  };
  if (j.contains("camera") && !j["camera"].is_null()) {
    const Json& c = j["camera"];
    if (!c.is_object()) fail(where, "camera must be a JSON object");
    const double w = number(c, "width", "camera"), h = number(c, "height", "camera");
    if (w < 1 || h < 1 || w > 100000 || h > 100000 || w != std::floor(w) || h != std::floor(h))
      fail(where, "camera: width and height must be whole numbers of pixels in [1, 100000]");
    t.camera = {static_cast<int>(w),       static_cast<int>(h),       number(c, "fx", "camera"),
                number(c, "fy", "camera"), number(c, "cx", "camera"), number(c, "cy", "camera")};
    if (t.camera.fx <= 0 || t.camera.fy <= 0) fail(where, "camera: fx and fy must be above 0");
    t.has_camera = true;
  }
  if (j.contains("bounding_box") && !j["bounding_box"].is_null()) {
    const Json& b = j["bounding_box"];
    auto corner = [&](const char* key) {
      const Json& v = b.is_object() && b.contains(key) ? b[key] : Json();
      if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
        fail(where, std::string("bounding_box: '") + key + "' must be 3 numbers");
      const Eigen::Vector3d p(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
      if (!p.allFinite()) fail(where, std::string("bounding_box: '") + key + "' must be finite");
      return p;
    };
    t.box_min = corner("min");
    t.box_max = corner("max");
    if ((t.box_min.array() > t.box_max.array()).any()) fail(where, "bounding_box: min is above max");
    t.has_box = true;
  }
  return t;
}

ModelFile read_model_file(const fs::path& path) { return ModelFile::from_json(load_json_file(path), path.string()); }

}  // namespace scr
