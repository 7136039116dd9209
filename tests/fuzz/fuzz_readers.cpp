#include "fuzz/fuzz_readers.h"

#include <cmath>
#include <cstring>
#include <functional>
#include <initializer_list>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "core/error.h"
#include "core/json_io.h"
#include "data/compact_coords.h"
#include "data/coordinate_cache.h"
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

void read_intrinsics(const uint8_t* data, size_t size) {
  const PinholeCamera base = PinholeCamera::seven_scenes_color();
  const PinholeCamera c = parse_intrinsics_text(text_of(data, size), "fuzz.intrinsics.txt", base);
  expect(c.fx >= 1 && c.fx <= 1e6 && c.fy >= 1 && c.fy <= 1e6 && std::abs(c.cx) <= 1e5 && std::abs(c.cy) <= 1e5,
         "accepted intrinsics outside their bounds");
  expect(c.width == base.width && c.height == base.height, "intrinsics changed the image size");
}

void read_coord_cache(const uint8_t* data, size_t size) {
  const std::vector<uint8_t> bytes(data, data + size);
  // The key the entry names (magic, version, key length, key), so that parse gets past the key check.
  std::string key;
  uint32_t key_len = 0;
  if (size >= 12) {
    std::memcpy(&key_len, data + 8, 4);
    if (key_len <= size - 12) key.assign(reinterpret_cast<const char*>(data) + 12, key_len);
  }
  const std::optional<CompactCoords> c = CoordinateCache::parse(bytes, key);
  if (!c) throw Error("fuzz.bin: not a coordinate cache entry (a miss)");
  const size_t pixels = static_cast<size_t>(c->width) * c->height;
  expect(c->depth.size() == pixels && c->offset.size() == pixels && c->bytes() == 3 * pixels,
         "a cache entry's arrays do not match its size");
  const PinholeCamera cam{c->width, c->height, 500.0, 500.0, c->width / 2.0, c->height / 2.0};
  cv::Mat coords, mask;
  expand_coords(*c, Rigid3(), cam, coords, mask);
  for (int v = 0; v < c->height; ++v)
    for (int u = 0; u < c->width; ++u) {
      if (!mask.at<uint8_t>(v, u)) continue;
      const cv::Vec3f& p = coords.at<cv::Vec3f>(v, u);
      expect(std::isfinite(p[0]) && std::isfinite(p[1]) && p[2] > 0 && p[2] <= 16.39f,
             "an expanded cache entry has a point that is not finite and in front of the camera");
    }
}

void read_metrics(const uint8_t* data, size_t size) {
  const training::MetricsKept k = training::keep_metrics_through(text_of(data, size), 100);
  expect(k.text.empty() || k.text.back() == '\n', "kept metrics do not end in a newline");
  const training::MetricsKept again = training::keep_metrics_through(k.text, 100);
  expect(again.dropped == 0 && !again.rewrite && again.text == k.text, "trimming kept metrics again changed them");
  std::istringstream in(k.text);
  for (std::string line; std::getline(in, line);) {
    const Json row = Json::parse(line);
    const Json& st = row.at("step");
    expect(row.is_object() && st.is_number_integer() && !(st.is_number_unsigned() && st.get<uint64_t>() > 100) &&
               st.get<int64_t>() <= 100,
           "a kept metrics row is not a row of a step up to 100");
  }
}

const std::vector<Reader>& readers() {
  static const std::vector<Reader> list = {
      {"pose", read_pose},
      {"split", read_split},
      {"scene_config", read_scene_config},
      {"model_json", read_model_json},
      {"train_state", read_train_state},
      {"image", read_image},
      {"intrinsics", read_intrinsics},
      {"coord_cache", read_coord_cache},
      {"metrics", read_metrics},
  };
  return list;
}

}  // namespace scr::fuzz
