// The augmentation lab's plain data (no OpenGL): the table of every range and probability the lab shows as a
// slider (with the paper's default), setting one from "key=value", keeping the 2D / 3D / original mix summing to
// 1, the preview (augmented samples of one frame from fixed seeds, so a slider change re-draws the same
// geometry with the new ranges), and the config file the lab saves (`scr train --config` reads it).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "augment/augment.h"
#include "core/fs.h"
#include "core/json_io.h"
#include "data/frame.h"

namespace scr::ui {

// One slider: an AugmentOptions field with its key (the JSON key), the slider's range and the paper's value.
struct AugmentSlider {
  const char* key;
  const char* label;
  const char* group;                         // "2D", "3D" or "mix"
  const OptionField<AugmentOptions>* field;  // its row of augment_option_fields() (a number field)
  double lo, hi;                             // slider range (within the field's check() range)
  double paper;                              // the paper's default (AugmentOptions{})
  const char* format;                        // printf format of the value
};
const std::vector<AugmentSlider>& augment_sliders();

// Sets field `key` (an AugmentOptions JSON key) to `value`; the other end of a min / max range follows when the
// value passes it. Throws scr::Error naming the key if it is unknown or the result does not pass
// AugmentOptions::check() (the mix is not renormalised here: give all three, or use the "key=value" form).
void set_augment_option(AugmentOptions& options, const std::string& key, double value);
// "key=value" (the Studio's --aug flag). A share of the mix (p_2d, p_3d, p_original) is set with rebalance_mix.
void set_augment_option(AugmentOptions& options, const std::string& key_equals_value);

// After the user moved one of p_2d / p_3d / p_original (named by `changed`), the other two are rescaled in
// proportion (equally when both are 0) so the three sum to 1 again; `changed` is clamped to [0, 1].
void rebalance_mix(AugmentOptions& options, const std::string& changed);

// What the preview draws per sample.
enum class PreviewMode { kMix = 0, k2d = 1, k3d = 2 };  // mix: the options' probabilities; else one mode

// Sample k of a preview with `seed` draws with Rng(preview_sample_seed(seed, k)).
uint64_t preview_sample_seed(uint64_t seed, int k);

struct AugmentPreviewRequest {
  std::shared_ptr<const Frame> frame;  // the frame to augment (the browsed frame at the scene's resolution)
  AugmentOptions options;
  PreviewMode mode = PreviewMode::kMix;
  uint64_t seed = 1;
  int count = 8;
  uint64_t request_id = 0;  // echoed in the result (the app knows which request a result answers)
};

struct AugmentSample {
  AugmentParams params;
  cv::Mat color;      // CV_8UC3
  cv::Mat coords;     // CV_32FC3 p_world, NaN invalid
  cv::Mat mask;       // CV_8UC1, 255 labelled
  std::string label;  // "2D  t (+0.10, -0.05)  rot 12.0  scale 1.10" / "3D  angle 20.1 deg  0.12 m" / "original"
};

struct AugmentPreview {
  FrameId id;
  AugmentOptions options;
  PreviewMode mode = PreviewMode::kMix;
  uint64_t seed = 0;
  uint64_t request_id = 0;
  std::vector<AugmentSample> samples;
  double ms = 0;
  std::string error;  // invalid options or a frame that cannot be augmented
};

// The options used for sample k: `options` with the mix forced to one mode unless mode == kMix.
AugmentOptions preview_options(const AugmentOptions& options, PreviewMode mode);

// Draws the samples (augment_with_params(frame, preview_options, preview_sample_seed(seed, k))). Never throws.
AugmentPreview make_augment_preview(const AugmentPreviewRequest& request);

// The sample's colour with pixels the mask marks unlabelled tinted (the lab's mask overlay).
cv::Mat mask_overlay(const cv::Mat& color, const cv::Mat& mask);

// A short description of a sample's draw (the tile's label).
std::string describe_sample(const AugmentParams& params);

// The training config the lab saves: {"augment": true, "augmentation": {...every key...}}; TrainOptions::merge_json
// (`scr train --config F`) reads it on top of a preset.
Json augment_config_json(const AugmentOptions& options);
void save_augment_config(const fs::path& path, const AugmentOptions& options);

}  // namespace scr::ui
