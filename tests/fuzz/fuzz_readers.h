// The readers under fuzz (issue 18): each takes a file's bytes and hands them to the engine function that
// reads that file. The libFuzzer targets (fuzz_target.cpp, built with SCR_BUILD_FUZZ) and the corpus test
// (corpus_test.cpp, in every ctest) call these same functions. A reader returns when the engine accepts the
// input and throws scr::Error when it refuses it: both are expected. Anything else (another exception, a crash,
// a sanitizer report, a hang) is a finding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace scr::fuzz {

// 7-Scenes pose file (parse_pose_text); an accepted pose must survive format_pose_text and a second parse.
void read_pose(const uint8_t* data, size_t size);
// Split file (parse_split_text).
void read_split(const uint8_t* data, size_t size);
// scr_scene.json (SceneConfig::from_json of parse_json_text); an accepted config must read back from to_json.
void read_scene_config(const uint8_t* data, size_t size);
// model.json (ModelFile::from_json); an accepted model config must read back from to_json.
void read_model_json(const uint8_t* data, size_t size);
// A checkpoint set's JSON files: the bytes as train_state.json (TrainState::from_json, then check_options
// against the cpu preset's options) and as checkpoint.json (CheckpointManifest::from_json). Readers of two
// kinds, as here and in read_image, accept what one of them accepts and throw the first's error otherwise.
void read_train_state(const uint8_t* data, size_t size);
// An image file as a colour image (decode_color_image: PNG or JPEG) and as a depth image
// (decode_depth_image: 16-bit grey PNG).
void read_image(const uint8_t* data, size_t size);

// A frame's intrinsics file (parse_intrinsics_text); an accepted camera keeps its bounds.
void read_intrinsics(const uint8_t* data, size_t size);
// A coordinate cache entry (CoordinateCache::parse, under the key the entry itself names, so that the fuzzer
// gets past the key); an accepted entry must expand to finite points in front of the camera.
void read_coord_cache(const uint8_t* data, size_t size);
// metrics.jsonl as a resume trims it (keep_metrics_through, at step 100): what is kept must be rows of steps
// up to 100, and trimming it again must keep it all.
void read_metrics(const uint8_t* data, size_t size);

struct Reader {
  const char* name;  // the target is fuzz_<name>; its seeds are tests/fuzz/corpus/<name>/
  void (*read)(const uint8_t* data, size_t size);
};
// Every reader above, in this order.
const std::vector<Reader>& readers();

}  // namespace scr::fuzz
