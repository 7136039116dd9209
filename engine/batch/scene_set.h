// The scenes of a scenes bench (`scr bench scenes`, issue 20): the scene folders below a root (a 7-Scenes,
// 12-Scenes or TUM RGB-D root, a folder of your own buildings), or the folders a list file names.
// Torch-free; nothing here opens a scene (a broken one fails in its own task, naming itself).
#pragma once

#include <string>
#include <vector>

#include "core/fs.h"

namespace scr {

struct SceneEntry {
  std::string name;  // unique within the set; a folder name (letters, digits, '.', '_', '-')
  fs::path dir;      // absolute
};

// `path` a folder: itself when it looks like a scene (looks_like_scene_folder, data/scene_layout.h), else every
// folder below it that does (up to 3 levels down, hidden folders skipped, not below a scene), sorted; a scene
// two levels down (12-Scenes' apt1/kitchen) is named "apt1-kitchen". `path` a file: a list, one scene folder
// per line (relative to the list's folder; '#' comments and blank lines skipped; CRLF ok), named by their last
// component; a listed folder that does not exist stays in the set, and its task fails naming it. Throws
// scr::Error naming `path` when it does not exist, holds no scene, or two scenes get one name.
std::vector<SceneEntry> find_scenes(const fs::path& path);

}  // namespace scr
