// The RANSAC player: the current frame's solver run (on the loaded model's prediction or on the ground truth
// with chosen noise and outliers, like `scr localize --oracle`) stepped, played and paused through its trace.
// A hypothesis step shows its 4 sampled points (yellow squares) on the image, the correspondences it counts as
// inliers (green) and outliers (red) and its score; a bar chart shows every hypothesis' score (heat colours,
// the winner in magenta, the shown one outlined); refinement steps show the inliers they started from, how many
// they used, the RMS error and how far the pose moved; the last step is the final pose against the ground truth.
// The solver's options (K, tau, R, P, Q, seed) are edited here; the app re-runs on every change.
#pragma once

#include <array>
#include <vector>

#include "panels/gl_texture.h"
#include "panels/layout.h"
#include "vis/ransac_trace.h"

namespace scr::ui {

// Overlay colours (RGB), also what the tests look for.
inline constexpr std::array<uint8_t, 3> kInlierRgb{40, 220, 60};
inline constexpr std::array<uint8_t, 3> kOutlierRgb{235, 45, 45};
inline constexpr std::array<uint8_t, 3> kSampleRgb{255, 230, 0};
inline constexpr std::array<uint8_t, 3> kWinnerRgb{255, 0, 255};

// The tools' shared source editor: model or ground truth (noise px, outlier share, mode). True when changed.
bool draw_source_editor(CoordinateSource& source, bool has_model);

// The player's own fields; the solver options and seed it edits are the Studio's shared ones (every tool's).
struct RansacPlayerState {
  int step = 0;  // the step shown (player_step)
  bool playing = false;
  float steps_per_s = 12.0f;
  int frustums = 32;        // hypothesis frustums in the 3D view: the best this many (plus the shown one)
  double play_clock_s = 0;  // time banked towards the next step while playing
};

struct RansacPlayerView {
  const RansacRun* run = nullptr;        // the run shown (null: none yet)
  const GlTexture* color_tex = nullptr;  // run->color
  bool busy = false;                     // a run is being computed
  bool has_model = false;
  std::string hint;  // why there is nothing to show
  double dt_s = 0;   // time since the previous GUI frame (playing)
};

struct RansacPlayerAction {
  bool rerun = false;         // the solver options, seed or source changed
  bool step_changed = false;  // the 3D view's frustums follow the shown step
};

// Where the overlay was drawn (for --state-json and the tests).
struct RansacDrawn {
  ScreenRect image;  // the frame's picture
  float scale = 1;   // screen pixels per image pixel: screen = image.x + (u + 0.5) * scale
  std::vector<std::array<float, 2>> sample_screen;  // the shown hypothesis' sampled points on screen
  int inliers_drawn = 0, outliers_drawn = 0;
};

// Edits `source`, `solver` (K, tau, R, P, Q) and `seed` (the base seed; a frame's seeds: eval/frame_pipeline.h).
RansacPlayerAction draw_ransac_player(const RansacPlayerView& view, RansacPlayerState& state, CoordinateSource& source,
                                      SolverOptions& solver, uint64_t& seed, RansacDrawn* drawn = nullptr);

}  // namespace scr::ui
