#include "fuzz/fuzz_readers.h"

#include <cmath>
#include <functional>
#include <initializer_list>
#include <optional>
#include <stdexcept>

#include "core/error.h"
#include "core/json_io.h"
#include "data/image_io.h"
#include "data/scene_config.h"
#include "data/seven_scenes_files.h"
#include "net/model_config.h"
#include "train/checkpoint_set.h"
#include "train/train_options.h"

namespace scr::fuzz {
namespace {

using training::CheckpointManifest;
using training::TrainState;

std::string text_of(const uint8_t* data, size_t size) { return std::string(reinterpret_cast<const char*>(data), size); }

// Runs every step whatever the others did (one input, several readers): returns when one of them accepted
// the input, throws the first step's scr::Error when all refused it.
void each(std::initializer_list<std::function<void()>> steps) {
  std::optional<Error> first;
  bool accepted = false;
  for (const auto& step : steps) {
    try {
      step();
      accepted = true;
    } catch (const Error& e) {
      if (!first) first = e;
    }
  }
  if (!accepted && first) throw *first;
}

// The same JSON up to rounding in the last digits (a rotation made orthonormal twice, a number printed and
// parsed again).
bool near(const Json& a, const Json& b) {
  if (a.is_number() && b.is_number()) {
    const double x = a.get<double>(), y = b.get<double>();
    return std::abs(x - y) <= 1e-12 * (1 + std::abs(x));
  }
  if (a.type() != b.type() || a.size() != b.size()) return false;
  if (a.is_array()) {
    for (size_t i = 0; i < a.size(); ++i)
      if (!near(a[i], b[i])) return false;
    return true;
  }
  if (a.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it)
      if (!b.contains(it.key()) || !near(*it, b[it.key()])) return false;
    return true;
  }
  return a == b;
}

// A broken promise of the code under test: not an scr::Error, so a finding.
void expect(bool ok, const char* what) {
  if (!ok) throw std::logic_error(std::string("fuzz invariant broken: ") + what);
}

}  // namespace

void read_pose(const uint8_t* data, size_t size) {
  const Rigid3 pose = parse_pose_text(text_of(data, size), "fuzz.pose.txt");
  // What write_pose_file writes of an accepted pose reads back as that pose.
  const Rigid3 again = parse_pose_text(format_pose_text(pose), "fuzz-rewritten.pose.txt");
  expect((again.matrix() - pose.matrix()).cwiseAbs().maxCoeff() <= 1e-9 * (1 + pose.translation.norm()),
         "a pose written by format_pose_text reads back as another pose");
}

void read_split(const uint8_t* data, size_t size) {
  const std::vector<std::string> folders = parse_split_text(text_of(data, size), "fuzz.Split.txt");
  expect(!folders.empty(), "an accepted split file names no sequence");
}

void read_scene_config(const uint8_t* data, size_t size) {
  const std::string where = "fuzz.scr_scene.json";
  const SceneConfig config = SceneConfig::from_json(parse_json_text(text_of(data, size), where), where);
  // SceneConfig::save of an accepted config loads back (the same JSON again).
  const Json saved = config.to_json();
  expect(near(SceneConfig::from_json(parse_json_text(saved.dump(2), where), where).to_json(), saved),
         "a scene config saved by to_json reads back as another config");
}

void read_model_json(const uint8_t* data, size_t size) {
  const std::string where = "fuzz.model.json";
  const ModelFile file = ModelFile::from_json(parse_json_text(text_of(data, size), where), where);
  const Json saved = file.config.to_json();
  expect(near(ModelConfig::from_json(parse_json_text(saved.dump(2), where), where).to_json(), saved),
         "a model config written by to_json reads back as another config");
}

void read_train_state(const uint8_t* data, size_t size) {
  const std::string text = text_of(data, size);
  // The seeds were written by the 64x48 Table 1 recipe, which is the cpu-table1 preset now.
  static const Json options = TrainOptions::preset_options("cpu-table1").to_json();
  each({[&] {
          const std::string where = "fuzz.train_state.json";
          TrainState::from_json(parse_json_text(text, where), where).check_options(options, where);
        },
        [&] {
          const std::string where = "fuzz.checkpoint.json";
          const CheckpointManifest m = CheckpointManifest::from_json(parse_json_text(text, where), where);
          // What commit_checkpoint_set writes of it reads back.
          expect(CheckpointManifest::from_json(m.to_json(), where).to_json() == m.to_json(),
                 "a checkpoint manifest written by to_json reads back as another");
        }});
}

void read_image(const uint8_t* data, size_t size) {
  each({[&] {
          const cv::Mat color = decode_color_image(data, size, "fuzz.color.png");
          expect(color.type() == CV_8UC3 && !color.empty(), "a decoded colour image is not 8-bit RGB");
        },
        [&] {
          const cv::Mat depth = decode_depth_image(data, size, "fuzz.depth.png");
          expect(depth.type() == CV_16UC1 && !depth.empty(), "a decoded depth image is not 16-bit grey");
        }});
}

const std::vector<Reader>& readers() {
  static const std::vector<Reader> list = {
      {"pose", read_pose},
      {"split", read_split},
      {"scene_config", read_scene_config},
      {"model_json", read_model_json},
      {"train_state", read_train_state},
      {"image", read_image},
  };
  return list;
}

}  // namespace scr::fuzz
