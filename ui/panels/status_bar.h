// The status bar along the window's bottom: scene, model, device, GUI frame time.
#pragma once

#include <string>

namespace scr::ui {

struct StatusInfo {
  std::string scene = "(no scene)";
  std::string model = "(no model)";
  std::string device = "CPU";
  std::string message;           // last error or notice
  bool message_is_error = true;  // errors in red, notices in grey
  double frame_ms = 0;
};

void draw_status_bar(const StatusInfo& info);

}  // namespace scr::ui
