// The augmentation lab: every range and probability of the augmentation as a slider with the paper's default
// marked (an orange tick; right-click resets one slider, "paper defaults" all), the preview mode (the mix as
// training draws it, or every sample 2D / 3D), Shuffle (new seeds), the mask overlay, and a grid of the current
// frame's augmented samples (colour and coordinate image, labelled with the mode and the draw). "Use for
// training" puts the ranges into the training panel's options; "Save" writes a config file `scr train --config`
// reads. The panel edits its own copy of the options; the app re-draws the preview when it changes.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "augment/augment.h"
#include "panels/gl_texture.h"
#include "panels/layout.h"

namespace scr::ui {

struct AugmentLabState {
  AugmentOptions options;     // the lab's copy (paper defaults)
  uint64_t seed = 1;          // preview seeds: preview_sample_seed(seed, k); Shuffle draws a new seed
  int count = 8;              // samples in the grid
  int mode = 0;               // PreviewMode: 0 mix, 1 every sample 2D, 2 every sample 3D
  bool mask_overlay = false;  // tint the pixels without a label
  char save_path[1024] = {};  // where Save writes the config
};

struct AugmentTileView {
  const GlTexture* color = nullptr;   // the sample's colour (with the overlay when it is on)
  const GlTexture* coords = nullptr;  // its coordinates as colour (the scene's box, like the image panels)
  std::string label;                  // describe_sample()
  AugmentMode mode = AugmentMode::kOriginal;
};

struct AugmentLabView {
  std::string frame_name;  // the frame being augmented; empty: none loaded
  std::vector<AugmentTileView> tiles;
  int image_width = 0, image_height = 0;  // the samples' size
  bool busy = false;                      // a preview is being drawn
  std::string error;                      // invalid options / frame
  std::string notice;                     // the last Save / Use for training
  bool training_matches = false;          // the training options hold these ranges
};

struct AugmentLabAction {
  bool changed = false;          // options, seed, count or mode changed: draw the preview again
  bool overlay_changed = false;  // the mask overlay was switched
  bool use_for_training = false;
  std::optional<std::string> save;  // write the config to this file
};

// Where each tile was drawn (for --state-json and the tests).
struct AugmentTileRects {
  ScreenRect color, coords;
  float scale = 1;  // screen pixels per image pixel
};

AugmentLabAction draw_augment_lab(const AugmentLabView& view, AugmentLabState& state,
                                  std::vector<AugmentTileRects>* drawn = nullptr);

}  // namespace scr::ui
