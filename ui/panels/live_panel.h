// Live localisation: pick a test sequence and the pace (as fast as possible, or real time at 30 Hz dropping late
// frames), Play / Pause / Stop, a scrub slider over the sequence, the running accuracy (share within 5 cm /
// 5 degrees, median errors), frames per second and where the time goes (load, network, solver), the current
// frame and a plot of the errors along the sequence. The 3D view (drawn by the app) grows the estimated and the
// ground-truth trajectories with the current frustums.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "panels/gl_texture.h"
#include "work/live_session.h"

namespace scr::ui {

// Colours of the live trajectories and frustums in the 3D view (RGB).
inline constexpr std::array<uint8_t, 3> kLiveEstimateRgb{255, 220, 0};
inline constexpr std::array<uint8_t, 3> kLiveTruthRgb{120, 255, 120};

struct LivePanelState {
  int sequence = 0;       // index into the test sequences
  bool realtime = false;  // pace
  int position = 0;       // the frame shown (follows the worker while playing)
};

struct LiveView {
  const std::vector<std::string>* sequences = nullptr;  // test sequences
  int frame_count = 0;                                  // frames of the chosen sequence
  const std::vector<std::optional<LiveFrame>>* results = nullptr;
  bool running = false, paused = false, finished = false;
  bool can_start = false;
  std::string hint;   // why it cannot start (no model, no scene)
  std::string error;  // the session's failure
  LiveStats stats;
  int dropped = 0;
  const GlTexture* current = nullptr;  // the shown frame's picture
};

struct LiveAction {
  bool play = false, pause = false, resume = false, stop = false;
  std::optional<int> scrub;  // show (and when playing, continue from) this position
  bool scrub_released = false;
  bool sequence_changed = false;
};

LiveAction draw_live_panel(const LiveView& view, LivePanelState& state, CoordinateSource& source, bool has_model);

}  // namespace scr::ui
