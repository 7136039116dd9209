// Reads back the current OpenGL framebuffer and writes it as PNG (the Studio's --screenshot mode).
#pragma once

#include <string>

namespace scr::ui {

// Reads the back buffer (width x height, RGB) before the swap; throws scr::Error if the file can't be written.
void save_framebuffer_png(const std::string& path, int width, int height);

}  // namespace scr::ui
