// Reads back the current OpenGL framebuffer and writes it as PNG (the Studio's --screenshot mode).
#pragma once

#include <string>

namespace scr::ui {

// A rectangle of the framebuffer in pixels from its top left.
struct FramebufferRegion {
  int x = 0, y = 0, width = 0, height = 0;
};

// Reads `region` of the back buffer (RGB; the framebuffer is `framebuffer_height` rows high) before the swap and writes
// it as PNG; throws scr::Error if the file can't be written.
void save_framebuffer_png(const std::string& path, int framebuffer_height, const FramebufferRegion& region);

}  // namespace scr::ui
