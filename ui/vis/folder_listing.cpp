#include "vis/folder_listing.h"

#include <algorithm>
#include <cctype>
#include <cstdio>

namespace scr::ui {
namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

const char* folder_kind_name(FolderKind kind) {
  switch (kind) {
    case FolderKind::kScene:
      return "scene";
    case FolderKind::kModel:
      return "model";
    case FolderKind::kPlain:
      break;
  }
  return "folder";
}

FolderKind classify_folder(const fs::path& dir) {
  std::error_code ec;
  auto has = [&](const char* name) { return fs::is_regular_file(dir / name, ec); };
  if (has("model.json")) return FolderKind::kModel;
  if (has("TrainSplit.txt") || has("TestSplit.txt") || has("scr_scene.json")) return FolderKind::kScene;
  return FolderKind::kPlain;
}

fs::path normal_folder_path(const fs::path& path) {
  std::error_code ec;
  fs::path p = fs::absolute(path.empty() ? fs::path(".") : path, ec);
  if (ec) p = path;
  p = p.lexically_normal();
  std::string s = p.string();
  while (s.size() > 1 && s.back() == '/') s.pop_back();
  return s;
}

fs::path parent_folder(const fs::path& dir) {
  const fs::path d = normal_folder_path(dir);
  return d.has_parent_path() ? d.parent_path() : d;
}

FolderListing list_folder(const fs::path& dir, bool show_hidden) {
  FolderListing l;
  l.dir = normal_folder_path(dir);
  std::error_code ec;
  if (!fs::is_directory(l.dir, ec)) {
    l.error = "cannot read " + l.dir.string() + ": " + (fs::exists(l.dir, ec) ? "not a folder" : "no such folder");
    return l;
  }
  fs::directory_iterator it(l.dir, fs::directory_options::skip_permission_denied, ec);
  if (ec) {
    l.error = "cannot read " + l.dir.string() + ": " + ec.message();
    return l;
  }
  for (; it != fs::directory_iterator(); it.increment(ec)) {
    if (ec) break;
    const std::string name = it->path().filename().string();
    if (!name.empty() && name[0] == '.') {
      ++l.hidden;
      if (!show_hidden) continue;
    }
    std::error_code ec2;
    if (it->is_directory(ec2))  // follows links
      l.folders.push_back({name, classify_folder(it->path())});
    else
      ++l.files;
  }
  if (ec) {
    l.folders.clear();
    l.error = "cannot read " + l.dir.string() + ": " + ec.message();
    return l;
  }
  std::sort(l.folders.begin(), l.folders.end(), [](const FolderEntry& a, const FolderEntry& b) {
    const std::string la = lower(a.name), lb = lower(b.name);
    return la != lb ? la < lb : a.name < b.name;
  });
  return l;
}

DroppedPath resolve_dropped_path(const fs::path& path) {
  DroppedPath d;
  std::error_code ec;
  const fs::path p = normal_folder_path(path);
  if (fs::is_directory(p, ec)) {
    d.folder = p;
  } else if (fs::exists(p, ec)) {
    d.folder = p.parent_path();
  } else {
    d.folder = p;
    return d;
  }
  d.exists = true;
  d.kind = classify_folder(d.folder);
  return d;
}

namespace {

void go_to(FolderPickerState& st, const fs::path& dir) {
  FolderListing l = list_folder(dir, st.show_hidden);
  if (!l.error.empty()) {
    st.error = l.error;
    return;
  }
  st.listing = std::move(l);
  st.selected = -1;
  st.error.clear();
  std::snprintf(st.path, sizeof st.path, "%s", st.listing.dir.string().c_str());
}

int find_entry(const FolderPickerState& st, const std::string& name) {
  for (size_t i = 0; i < st.listing.folders.size(); ++i)
    if (st.listing.folders[i].name == name) return static_cast<int>(i);
  return -1;
}

// `dir` if it is of the picker's kind (the picker closes), else the error.
std::optional<fs::path> take(FolderPickerState& st, const fs::path& dir) {
  const FolderKind kind = classify_folder(dir);
  if (kind != st.purpose) {
    st.error =
        dir.string() + " is not a " + folder_kind_name(st.purpose) + " folder (" +
        (st.purpose == FolderKind::kScene ? "no TrainSplit.txt, TestSplit.txt or scr_scene.json" : "no model.json") +
        (kind == FolderKind::kPlain ? "" : std::string("; it is a ") + folder_kind_name(kind) + " folder") + ")";
    return std::nullopt;
  }
  st.error.clear();
  st.open = false;
  return normal_folder_path(dir);
}

}  // namespace

std::optional<PickerAction> parse_picker_action(const std::string& text) {
  const size_t eq = text.find('=');
  const std::string key = text.substr(0, eq), arg = eq == std::string::npos ? "" : text.substr(eq + 1);
  using K = PickerAction::Kind;
  const bool has_arg = eq != std::string::npos && !arg.empty();
  if (key == "go" && has_arg) return PickerAction{K::kGo, arg};
  if (key == "enter" && has_arg) return PickerAction{K::kEnter, arg};
  if (key == "select" && has_arg) return PickerAction{K::kSelect, arg};
  if (key == "recent" && has_arg) return PickerAction{K::kChooseRecent, arg};
  if (eq != std::string::npos) return std::nullopt;
  if (key == "up") return PickerAction{K::kUp, ""};
  if (key == "choose") return PickerAction{K::kChoose, ""};
  if (key == "cancel") return PickerAction{K::kCancel, ""};
  return std::nullopt;
}

void open_folder_picker(FolderPickerState& st, FolderKind purpose, const fs::path& start) {
  st.open = true;
  st.popup_pending = true;
  st.purpose = purpose;
  st.error.clear();
  fs::path dir = normal_folder_path(start);
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) dir = dir.parent_path();
  while (!fs::is_directory(dir, ec) && dir.has_parent_path() && dir.parent_path() != dir) dir = dir.parent_path();
  go_to(st, dir);
}

std::optional<fs::path> apply_picker_action(FolderPickerState& st, const PickerAction& a) {
  using K = PickerAction::Kind;
  const fs::path here = st.listing.dir;
  switch (a.kind) {
    case K::kGo:
      go_to(st, a.arg);
      break;
    case K::kEnter:
      if (find_entry(st, a.arg) < 0)
        st.error = here.string() + " has no subfolder '" + a.arg + "'";
      else
        go_to(st, here / a.arg);
      break;
    case K::kUp:
      go_to(st, parent_folder(here));
      break;
    case K::kSelect:
      st.selected = find_entry(st, a.arg);
      st.error = st.selected < 0 ? here.string() + " has no subfolder '" + a.arg + "'" : "";
      break;
    case K::kChoose:
      if (st.selected >= 0 && st.selected < static_cast<int>(st.listing.folders.size())) {
        const FolderEntry& e = st.listing.folders[st.selected];
        if (e.kind == FolderKind::kPlain) {
          go_to(st, here / e.name);
          break;
        }
        return take(st, here / e.name);
      }
      return take(st, here);
    case K::kChooseRecent:
      return take(st, a.arg);
    case K::kCancel:
      st.open = false;
      st.error.clear();
      break;
  }
  return std::nullopt;
}

}  // namespace scr::ui
