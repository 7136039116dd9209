// The network's architecture and scene centre as plain data, and the plain fields of a model folder's
// model.json: what Model::load and the training read before any weights. Torch-free (target scr::net_config,
// built without LibTorch too), so that the tests and the fuzz targets reach model.json's reading without it.
#pragma once

#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "core/fs.h"
#include "core/json_io.h"
#include "core/option_fields.h"
#include "geometry/camera.h"

namespace scr {

// The largest network input: 2048 pixels a side and 2048x1536 pixels in all (ten times the paper's 640x480).
// A forward pass grows with the pixels (docs/reliability.md measures it); a 4096x4096 input took minutes and
// gigabytes on a CPU, so a model.json or training option above this is an error, not a hang.
constexpr int kMaxInputSide = 2048;
constexpr int64_t kMaxInputPixels = int64_t{2048} * 1536;

// The networks (engine/net/coord_net.h): "table1", the paper's full-frame encoder-decoder, predicts at the
// input's resolution; "local", a shallow network of small receptive field, predicts one coordinate per 8 x 8
// input pixels (output stride 8).
inline constexpr const char* kTable1 = "table1";
inline constexpr const char* kLocal = "local";

// Input pixels per output pixel along each axis: 1 for table1, 8 for local.
int output_stride_of(const std::string& architecture);

struct ModelConfig {
  std::string architecture = kTable1;  // "table1" | "local"; absent in model.json: "table1"
  double width = 1.0;                  // channel multiplier (1 = the paper's Table 1; local: 64, 128, 256 channels)
  bool batch_norm = false;             // BatchNorm after each layer (not in the paper)
  int levels = 7;                      // encoder-decoder levels; 7 = Table 1 (fewer: the deepest
                                       // ones left out, CoordNetImpl); absent in model.json: 7
  int input_width = 640;               // the network runs at this resolution
  int input_height = 480;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // scene centre (mean training coordinate), metres
  int output_stride() const { return output_stride_of(architecture); }
  // The prediction's size: the input's over the stride, rounded up (the stride-2 layers round up).
  int output_width() const;
  int output_height() const;
  Json to_json() const;  // the fields of model_config_fields() and the centre
  static ModelConfig from_json(const Json& j, const std::string& where);
  void check() const;  // each field's range (model_config_fields()), the stride and pixel rules, a finite centre
};

// ModelConfig's fields but the centre (core/option_fields.h): the keys of model.json's "model", read strictly
// (an integer only integral and in range, not 64.5, not 6.4e11, not true), and, lifted into TrainOptions (which
// holds a ModelConfig), the training config's keys and `scr train`'s flags for the network.
const std::vector<OptionField<ModelConfig>>& model_config_fields();

// What a model was trained on (model.json's "training_scene", written by scr train): what the commands that
// use the model compare the scene and the images they are given with. Models from before the record have
// none (has_camera and has_box false, name "").
struct TrainingScene {
  std::string name;         // "name": the scene folder's name ("redkitchen-dev")
  bool has_camera = false;  // "camera": the frames' camera at full resolution (intrinsics and image size)
  PinholeCamera camera;     //   {width, height, fx, fy, cx, cy} as scr_scene.json writes a camera
  bool has_box = false;     // "bounding_box": {"min": [x, y, z], "max": [x, y, z]}, metres, world frame:
  Eigen::Vector3d box_min = Eigen::Vector3d::Zero();  // the box of the training frames' scene coordinates
  Eigen::Vector3d box_max = Eigen::Vector3d::Zero();
  Json to_json() const;
  static TrainingScene from_json(const Json& j, const std::string& where);
};

// model.json's plain data (Model::save writes it; the weights are weights.pt's).
struct ModelFile {
  ModelConfig config;              // "model"
  TrainingScene training_scene;    // "training_scene"; absent in models from before it
  std::string precision = "fp32";  // "precision": the arithmetic the model was saved in; absent: "fp32"
  std::string init_model;          // "init_model": the folder a training's weights started from; "" when none
  // Errors name `where` (the file): no "model" section, a bad field.
  static ModelFile from_json(const Json& j, const std::string& where);
};

// <path> (a model folder's model.json) read and parsed: ModelFile::from_json(load_json_file(path)).
ModelFile read_model_file(const fs::path& path);

}  // namespace scr
