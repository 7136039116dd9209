// A trained relocaliser network as plain data for the rest of the program (no torch types here): the
// full-frame Coordinate CNN, its scene centre and input size, on a device. Load / save a model folder
// (model.json + weights.pt) and predict a scene coordinate image from a colour image.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/fs.h"
#include "core/json_io.h"

namespace scr {

struct ModelConfig {
  double width = 1.0;                                  // channel multiplier (1 = the paper's Table 1)
  bool batch_norm = false;                             // BatchNorm after each layer (not in the paper)
  int input_width = 640;                               // the network runs at this resolution
  int input_height = 480;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();    // scene centre (mean training coordinate), metres
  Json to_json() const;
  static ModelConfig from_json(const Json& j, const std::string& where);
  void check() const;
};

// "auto" -> "cuda" when a CUDA device is usable, else "cpu". Throws for an unknown name or missing CUDA.
std::string resolve_device(const std::string& name);
bool cuda_available();

class Model {
 public:
  Model();  // empty
  // A freshly initialised network (seeded).
  static Model create(const ModelConfig& config, const std::string& device = "cpu", uint64_t seed = 1);
  // Reads <dir>/model.json and <dir>/weights.pt; errors name the file (missing, corrupt, or weights that do
  // not fit the architecture in model.json).
  static Model load(const fs::path& dir, const std::string& device = "auto");
  // Writes model.json and weights.pt atomically. `extra` is merged into model.json (training config, ...).
  void save(const fs::path& dir, const Json& extra = Json::object()) const;

  bool empty() const { return !impl_; }
  const ModelConfig& config() const;
  const std::string& device() const;
  int64_t parameter_count() const;

  // Colour image (CV_8UC3 RGB, any size: it is resized to the input size) -> scene coordinates (CV_32FC3,
  // world metres) at the input resolution. Thread-safe for concurrent calls (inference only).
  cv::Mat predict(const cv::Mat& color) const;

  struct Impl;
  Impl* impl() const { return impl_.get(); }  // for engine/train (net/model_impl.h)
  explicit Model(std::shared_ptr<Impl> impl);

 private:
  std::shared_ptr<Impl> impl_;
};

}  // namespace scr
