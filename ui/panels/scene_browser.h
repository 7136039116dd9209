// The scene browser: a path field with a button for the folder picker and the recent scenes, what the open scene is
// (splits, sequences, camera), the split and sequence lists, a frame slider with step buttons and a filmstrip of
// neighbouring frames. It draws from the plain data it is handed and returns what the user asked for; the app acts on
// it.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "data/frame.h"
#include "panels/gl_texture.h"

namespace scr::ui {

struct SequenceFrames {
  std::string sequence;
  std::vector<FrameId> frames;
};

// What the browser shows (made by the app from the engine's Scene).
struct SceneSummary {
  std::string path;  // empty: no scene open
  std::string name;
  std::string registration;
  std::string layout;      // "7-Scenes", "12-Scenes", "TUM RGB-D"
  std::string pose_files;  // the ground truth's pose files (--poses), "" for the dataset's own poses
  std::string camera;      // "640x480 fx 525 ..."
  std::vector<SequenceFrames> train, test;
  int train_frames = 0, test_frames = 0;
};

struct FilmstripItem {
  FrameId id;
  const GlTexture* thumbnail = nullptr;  // null while loading
};

struct SceneBrowserView {
  const SceneSummary* summary = nullptr;
  const std::vector<std::string>* recent = nullptr;
  std::string open_error;       // the last failure to open a scene (shown in red)
  std::string frame_status;     // "loading ..." / the current frame's error
  std::string geometry_status;  // "point cloud: 120k points, 40/60 frames"
  std::vector<FilmstripItem> filmstrip;
};

// The browser's own state: what the user is typing and has selected.
struct SceneBrowserState {
  char path[1024] = {};
  int split = 0;     // 0 train, 1 test
  int sequence = 0;  // index into the split's sequences
  int frame = 0;     // index into the sequence's frames
  bool playing = false;
};

struct SceneBrowserAction {
  std::optional<std::string> open;  // open this scene folder
  bool browse = false;              // open the folder picker ("...")
  bool frame_changed = false;       // the selection (split / sequence / frame) changed
};

// The selected frame (if the selection is valid for `summary`).
std::optional<FrameId> selected_frame(const SceneSummary& summary, const SceneBrowserState& state);
// Selects `id` if the summary has it; returns false otherwise.
bool select_frame(const SceneSummary& summary, SceneBrowserState& state, const FrameId& id);

SceneBrowserAction draw_scene_browser(const SceneBrowserView& view, SceneBrowserState& state);

}  // namespace scr::ui
