// The folder picker's plain data (no ImGui; ui/panels/folder_picker.h draws it): a folder's subfolders, each marked
// as a scene (it holds TrainSplit.txt / TestSplit.txt or scr_scene.json), a model folder (model.json) or
// neither; what a path dropped on the window names; the picker's state and the actions that change it (its
// widgets and the Studio's input script both go through apply_picker_action).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/fs.h"

namespace scr::ui {

enum class FolderKind { kPlain, kScene, kModel };
const char* folder_kind_name(FolderKind kind);  // "folder" | "scene" | "model"

// What `dir` looks like, from the names of the files it holds (nothing is opened or parsed).
FolderKind classify_folder(const fs::path& dir);

struct FolderEntry {
  std::string name;
  FolderKind kind = FolderKind::kPlain;
};

struct FolderListing {
  fs::path dir;                      // absolute and normal ("/a/b", no trailing separator but "/")
  std::vector<FolderEntry> folders;  // subfolders (links to folders too), by name, case-insensitive
  int files = 0;                     // the other entries (not listed)
  int hidden = 0;                    // entries whose name starts with '.' (left out unless show_hidden)
  std::string error;                 // "cannot read DIR: ..." (then `folders` is empty)
};

// Lists `dir`; a missing or unreadable folder is an error in the listing, never an exception.
FolderListing list_folder(const fs::path& dir, bool show_hidden = false);
// The folder above (the root stays the root).
fs::path parent_folder(const fs::path& dir);
// A path made absolute and normal (without "." / ".." / trailing separator).
fs::path normal_folder_path(const fs::path& path);

// A dropped or typed path: a folder is itself; a file stands for the folder that holds it (a dropped
// model.json or TrainSplit.txt opens its folder). `exists` false: nothing there.
struct DroppedPath {
  fs::path folder;
  FolderKind kind = FolderKind::kPlain;
  bool exists = false;
};
DroppedPath resolve_dropped_path(const fs::path& path);

// The picker: which kind of folder it is for, where it is, what is selected.
struct FolderPickerState {
  bool open = false;
  bool popup_pending = false;               // opened since the last draw (the widget opens its popup)
  FolderKind purpose = FolderKind::kScene;  // kScene or kModel: what Open accepts
  FolderListing listing;
  int selected = -1;     // index into listing.folders, -1: none (Open takes the current folder)
  char path[1024] = {};  // the path field (typed; follows navigation)
  bool show_hidden = false;
  std::string error;  // the last action's problem ("... is not a scene folder"), shown in red
};

struct PickerAction {
  enum class Kind {
    kGo,            // to the folder `arg` (the path field's Enter / Go)
    kEnter,         // into the subfolder named `arg`
    kUp,            // to the folder above
    kSelect,        // select the subfolder named `arg`
    kChoose,        // Open: the selected subfolder (a plain one is entered instead), else the current folder
    kChooseRecent,  // Open the recent item `arg`
    kCancel,
  } kind = Kind::kCancel;
  std::string arg;
};
// Text form (the input script's): "go=DIR", "enter=NAME", "up", "select=NAME", "choose", "recent=DIR",
// "cancel"; nullopt for anything else.
std::optional<PickerAction> parse_picker_action(const std::string& text);

// Opens the picker for `purpose` at `start` (a folder, or a file's folder; a missing one: its nearest
// existing parent).
void open_folder_picker(FolderPickerState& st, FolderKind purpose, const fs::path& start);
// Applies one action. Returns the folder chosen (the picker closes) when the action chose one of the
// purpose's kind; otherwise sets `error` for what went wrong (no such folder or subfolder, not a scene /
// model folder).
std::optional<fs::path> apply_picker_action(FolderPickerState& st, const PickerAction& action);

}  // namespace scr::ui
