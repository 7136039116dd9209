// The scene panel: what `scr scene info` says about the open scene, and the current frame's colour image.
#pragma once

#include <string>
#include <vector>

#include "gl_texture.h"

namespace scr::ui {

// Plain data the panel draws (made by the app from the engine's Scene).
struct SceneSummary {
  std::string path;
  std::string registration;
  std::string camera;  // "640x480 fx 525 ..."
  int train_frames = 0;
  int test_frames = 0;
  std::vector<std::string> train_sequences, test_sequences;
  std::string current_frame;
};

void draw_scene_panel(const SceneSummary& summary, const GlTexture& color);

}  // namespace scr::ui
