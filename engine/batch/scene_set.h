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

// True when `dir` looks like a scene: it holds a file a known layout is recognised by (data/scene_layout.h:
// 7-Scenes' split files, 12-Scenes' split.txt / info.txt, TUM's rgb.txt / depth.txt / groundtruth.txt), or a
// folder named seq-NN (a 7-Scenes scene that lacks its splits still counts, so that its task says what is
// missing).
bool looks_like_scene(const fs::path& dir);

// `path` a folder: itself when it looks like a scene, else every folder below it that does (up to 3 levels
// down, hidden folders skipped, not below a scene), sorted; a scene two levels down (12-Scenes' apt1/kitchen)
// is named "apt1-kitchen". `path` a file: a list, one scene folder per line (relative to the list's folder;
// '#' comments and blank lines skipped; CRLF ok), named by their last component; a listed folder that does not
// exist stays in the set, and its task fails naming it. Throws scr::Error naming `path` when it does not
// exist, holds no scene, or two scenes get one name.
std::vector<SceneEntry> find_scenes(const fs::path& path);

}  // namespace scr
