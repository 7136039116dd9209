// scr-studio as a desktop app: the menu bar (File, Help), the folder picker for scenes and models, folders
// dropped on the window, the keyboard shortcuts, screenshots (Ctrl+S) and the plots' saved PNG / CSV files.
// The widgets are in ui/ (menu_bar, folder_picker, plot); this file wires them to the app.
#include <imgui.h>

#include <chrono>
#include <ctime>

#include "core/error.h"
#include "core/fs.h"
#include "panels/folder_picker.h"
#include "panels/menu_bar.h"
#include "studio_app.h"

namespace scr::studio {

void StudioApp::attach(ui::AppShell& shell) {
  desktop_.shell = &shell;
  shell.set_drop_handler([this](const std::vector<std::string>& paths) { handle_drop(paths); });
}

fs::path StudioApp::output_dir() const {
  return ctx_.options.output_dir.empty() ? default_cache_dir() / "studio" / "output" : ctx_.options.output_dir;
}

fs::path StudioApp::free_output_path(const std::string& stem, const std::string& ext) const {
  const fs::path dir = output_dir();
  std::error_code ec;
  fs::path p = dir / (stem + ext);
  for (int k = 2; fs::exists(p, ec); ++k) p = dir / (stem + "-" + std::to_string(k) + ext);
  return p;
}

void StudioApp::handle_drop(const std::vector<std::string>& paths) {
  desktop_.dropped.insert(desktop_.dropped.end(), paths.begin(), paths.end());
}

// In the order dropped: scenes open, models load, another folder opens the picker there.
void StudioApp::take_drops() {
  std::vector<std::string> paths;
  paths.swap(desktop_.dropped);
  for (const std::string& path : paths) {
    const ui::DroppedPath d = ui::resolve_dropped_path(path);
    if (!d.exists) {
      ctx_.notify("dropped " + path + ": no such file or folder", true);
    } else if (d.kind == ui::FolderKind::kScene) {
      open_scene(d.folder.string());
    } else if (d.kind == ui::FolderKind::kModel) {
      load_model(d.folder);
      ctx_.notify("loading the dropped model " + d.folder.string(), false);
    } else {
      open_picker(ui::FolderKind::kScene, d.folder);
      ctx_.notify("dropped " + d.folder.string() + ": neither a scene nor a model folder; choose one in it", false);
    }
  }
}

fs::path StudioApp::picker_start(ui::FolderKind purpose) const {
  const bool scene = purpose == ui::FolderKind::kScene;
  const std::vector<std::string>& recent = scene ? recent_.scenes : recent_.models;
  if (scene && ctx_.scene) return ui::parent_folder(ctx_.scene->dir());
  if (!scene && !ctx_.model_dir.empty()) return ui::parent_folder(ctx_.model_dir);
  if (!recent.empty()) return ui::parent_folder(recent.front());
  std::error_code ec;
  return fs::current_path(ec);
}

void StudioApp::open_picker(ui::FolderKind purpose, const fs::path& start) {
  ui::open_folder_picker(desktop_.picker, purpose, start);
}

void StudioApp::save_screenshot() {
  if (!desktop_.shell) {
    ctx_.notify("screenshot: no window", true);
    return;
  }
  char stamp[32];
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  localtime_r(&now, &tm);
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &tm);
  const fs::path path = free_output_path(std::string("scr-studio-") + stamp, ".png");
  std::error_code ec;
  fs::create_directories(path.parent_path(), ec);
  desktop_.shell->capture(path.string(), std::nullopt, [this, path](const std::string& error) {
    if (!error.empty()) return ctx_.notify("screenshot: " + error, true);
    desktop_.saved.push_back(path.string());
    ctx_.notify("screenshot saved to " + path.string(), false);
  });
}

void StudioApp::take_plot_saves() {
  for (const ui::PlotSaveRequest& r : ui::take_plot_save_requests()) {
    const std::string stem = ui::plot_file_stem(r.title);
    std::error_code ec;
    fs::create_directories(output_dir(), ec);
    if (r.csv) {
      const fs::path path = free_output_path(stem, ".csv");
      try {
        write_file_atomic(path, r.csv_text);
        desktop_.saved.push_back(path.string());
        ctx_.notify("plot '" + r.title + "': CSV saved to " + path.string(), false);
      } catch (const std::exception& e) {
        ctx_.notify("plot '" + r.title + "': " + e.what(), true);
      }
    }
    if (r.png) {
      if (!desktop_.shell) {
        ctx_.notify("plot '" + r.title + "': no window to read its pixels from", true);
        continue;
      }
      const fs::path path = free_output_path(stem, ".png");
      desktop_.shell->capture(path.string(), r.rect, [this, path, title = r.title](const std::string& error) {
        if (!error.empty()) return ctx_.notify("plot '" + title + "': " + error, true);
        desktop_.saved.push_back(path.string());
        ctx_.notify("plot '" + title + "': PNG saved to " + path.string(), false);
      });
    }
  }
}

void StudioApp::handle_shortcuts() {
  if (desktop_.picker.open) return;  // the picker has the keyboard
  for (ui::Shortcut s : ui::pressed_shortcuts()) switch (s) {
      case ui::Shortcut::kPlayPause:
        browse_->toggle_play();
        break;
      case ui::Shortcut::kPreviousFrame:
        browse_->step_frame(-1);
        break;
      case ui::Shortcut::kNextFrame:
        browse_->step_frame(+1);
        break;
      case ui::Shortcut::kOpen:
        open_picker(ui::FolderKind::kScene, picker_start(ui::FolderKind::kScene));
        break;
      case ui::Shortcut::kScreenshot:
        save_screenshot();
        break;
    }
}

void StudioApp::draw_menu_and_picker() {
  ui::MenuBarView view;
  view.recent = &recent_;
  view.output_dir = output_dir().string();
  view.ui_scale = desktop_.shell ? desktop_.shell->ui_scale() : 1.0f;
  const float work_top = ui::work_area().y;
  const ui::MenuBarAction a = ui::draw_menu_bar(view);
  desktop_.menu_bar_height = ui::work_area().y - work_top;
  desktop_.font_px = ImGui::GetFontSize();
  desktop_.frame_height = ImGui::GetFrameHeight();
  if (a.open_scene) open_picker(ui::FolderKind::kScene, picker_start(ui::FolderKind::kScene));
  if (a.open_model) open_picker(ui::FolderKind::kModel, picker_start(ui::FolderKind::kModel));
  if (a.recent_scene) open_scene(*a.recent_scene);
  if (a.recent_model) load_model(*a.recent_model);
  if (a.screenshot) save_screenshot();
  if (a.quit) desktop_.quit = true;
}

void StudioApp::write_desktop_state(Json& j) const {
  j["scene"] = ctx_.scene ? ctx_.summary.path : "";
  j["model"] = ctx_.model ? ctx_.model_dir.string() : "";
  j["playing"] = ctx_.browser.playing;
  j["notice"] = ctx_.notice;
  j["open_error"] = open_error_;
  j["output_dir"] = output_dir().string();
  j["saved"] = desktop_.saved;
  j["recent"] = {{"scenes", recent_.scenes}, {"models", recent_.models}};
  j["ui"] = {{"scale", desktop_.shell ? desktop_.shell->ui_scale() : 1.0f},
             {"font_px", desktop_.font_px},
             {"frame_height", desktop_.frame_height},
             {"menu_bar_height", desktop_.menu_bar_height}};
  const ui::FolderPickerState& picker = desktop_.picker;
  Json entries = Json::array();
  for (const ui::FolderEntry& e : picker.listing.folders)
    entries.push_back({{"name", e.name}, {"kind", ui::folder_kind_name(e.kind)}});
  j["picker"] = {{"open", picker.open},
                 {"purpose", ui::folder_kind_name(picker.purpose)},
                 {"dir", picker.listing.dir.string()},
                 {"entries", entries},
                 {"selected", picker.selected},
                 {"files", picker.listing.files},
                 {"error", picker.error}};
  Json plots = Json::array();
  for (const ui::PlotRecord& p : desktop_.plots) {
    Json hover = nullptr;
    if (p.hover) hover = {{"series", p.hover_label}, {"index", p.hover->index}, {"x", p.hover->x}, {"y", p.hover->y}};
    plots.push_back({{"title", p.title},
                     {"frame", rect_json(p.frame)},
                     {"area", rect_json(p.area)},
                     {"shown", Json::array({p.shown.lo, p.shown.hi})},
                     {"full", Json::array({p.full.lo, p.full.hi})},
                     {"zoomed", p.zoomed},
                     {"x_label", p.x_label},
                     {"hover", hover}});
  }
  j["plots"] = plots;
}

}  // namespace scr::studio
