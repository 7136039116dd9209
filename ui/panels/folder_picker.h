// The folder picker drawn in ImGui (no file-dialog dependency): a modal window for a scene or a model folder
// with the current folder's subfolders (scenes and model folders marked), up, a typed path, the recent items of
// its kind, Open and Cancel. Its state and actions are plain data (folder_listing.h); every widget posts an
// action, applied with any scripted ones through apply_picker_action.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "vis/folder_listing.h"

namespace scr::ui {

// The colours of the marks (RGB 0-255; tests look for them).
constexpr unsigned char kSceneMarkRgb[3] = {110, 215, 120};
constexpr unsigned char kModelMarkRgb[3] = {255, 180, 80};

// Draws the picker while st.open; `scripted` actions are applied after the widgets' own (one frame's worth).
// Returns the folder chosen.
std::optional<fs::path> draw_folder_picker(FolderPickerState& st, const std::vector<std::string>& recent,
                                           const std::vector<PickerAction>& scripted = {});

}  // namespace scr::ui
