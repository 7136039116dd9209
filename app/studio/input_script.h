// scr-studio's --input: scripted input for the GUI tests (and demos), one step at a time: a step runs once
// the Studio has settled (ready(): everything asked for is shown) and at least 3 frames after the previous
// one. Each step goes in where the real input does: drop= and key= through the callbacks GLFW calls (the
// AppShell's test hooks), hover= / wheel= / double-click as pointer moves and mouse-callback events,
// picker:... through apply_picker_action (what the picker's widgets post), plot-save= through
// request_plot_save (what the plot's menu calls).
#pragma once

#include <string>
#include <vector>

#include "panels/menu_bar.h"
#include "vis/folder_listing.h"

namespace scr::ui {
class AppShell;
}

namespace scr::studio {

class StudioApp;

struct InputStep {
  enum class Kind { kDrop, kKey, kOpenPicker, kPicker, kPlotSave, kHover, kWheel, kDoubleClick } kind = Kind::kKey;
  std::string text;  // as given (for messages)
  std::string path;  // kDrop, kOpenPicker (the folder); kPlotSave, kHover (the plot's title)
  ui::Shortcut key = ui::Shortcut::kPlayPause;
  ui::FolderKind purpose = ui::FolderKind::kScene;
  ui::PickerAction picker;
  double fx = 0.5, fy = 0.5;  // kHover: where in the plot's data area (0..1 from its top left)
  double wheel = 0;           // kWheel: notches (+ zooms in)
};

// The steps' forms, for --help.
const char* input_step_help();
// Parses one step; throws scr::Error naming it and what is wrong.
InputStep parse_input_step(const std::string& text);

class InputScript {
 public:
  explicit InputScript(std::vector<InputStep> steps) : steps_(std::move(steps)) {}
  // Once a frame, before the Studio's frame: runs the next step when it is due.
  void before_frame(ui::AppShell& shell, StudioApp& app);
  // Every step has run, its input was delivered, and 3 frames went by.
  bool done() const { return next_ >= steps_.size() && releases_.empty() && since_ >= 3; }
  bool uses_mouse() const;
  const std::vector<std::string>& errors() const { return errors_; }  // steps that could not run

 private:
  void run(const InputStep& step, ui::AppShell& shell, StudioApp& app);
  std::vector<InputStep> steps_;
  size_t next_ = 0;
  int since_ = 3;                               // frames since the last step
  std::vector<std::pair<int, bool>> releases_;  // (GLFW code, is a key): keys to release, a second click
  std::vector<std::string> errors_;
};

}  // namespace scr::studio
