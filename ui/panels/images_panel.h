// The image panels side by side for the current frame: colour, depth (colour-mapped, bar in m), ground-truth
// scene coordinates (XYZ -> RGB over the scene's bounding box), predicted coordinates and their per-pixel
// error (heat map, bar in cm) when a model is loaded or training runs. Hovering any tile shows the pixel's
// values. The app uploads the textures; this panel only draws them with the data it is handed.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "panels/gl_texture.h"

namespace scr::ui {

struct ImagesView {
  std::string frame_name;  // the browsed frame
  // The browsed frame's data (empty Mats while loading).
  cv::Mat color;         // CV_8UC3
  cv::Mat depth_m;       // CV_32FC1
  cv::Mat ground_truth;  // CV_32FC3
  const GlTexture* color_tex = nullptr;
  const GlTexture* depth_tex = nullptr;
  const GlTexture* ground_truth_tex = nullptr;
  float depth_lo_m = 0, depth_hi_m = 1;
  std::string coords_note;  // e.g. "scene box" or "frame box (cloud loading)"
  // The prediction (a loaded model's for the browsed frame, or the training snapshot's frame).
  std::string prediction_label;  // empty: no prediction to show; else what it is
  std::string prediction_hint;   // shown when there is none ("load a model or start training")
  cv::Mat predicted;             // CV_32FC3 at the network's resolution
  cv::Mat prediction_truth;      // CV_32FC3 ground truth at the prediction's size
  cv::Mat error_m;               // CV_32FC1
  const GlTexture* predicted_tex = nullptr;
  const GlTexture* error_tex = nullptr;
  double median_error_m = 0;
};

struct ImagesPanelState {
  float error_max_cm = 30.0f;        // top of the error colour map
  bool error_range_changed = false;  // set by the panel when the user moved the slider
  // How the last frame drew it (for --state-json): the grid, and the tiles that lay whole inside the window.
  int columns = 0;
  float tile_width = 0;
  int tiles_whole = 0;
};

void draw_images_panel(const ImagesView& view, ImagesPanelState& state);

// Draws a horizontal colour bar `width` px wide from lo to hi with the given unit (e.g. "cm").
void draw_color_bar(float width, float lo, float hi, const char* unit);

}  // namespace scr::ui
