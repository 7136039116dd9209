#include "screenshot.h"

#include <GL/gl.h>

#include <opencv2/core.hpp>

#include "data/image_io.h"

namespace scr::ui {

void save_framebuffer_png(const std::string& path, int width, int height) {
  cv::Mat rgb(height, width, CV_8UC3);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, rgb.data);
  cv::Mat flipped;
  cv::flip(rgb, flipped, 0);  // OpenGL's origin is bottom-left
  // Screenshots go into docs/: level 6 (adaptive row filters) comes within a few per cent of level 9's size in a
  // fraction of its time (docs/benchmarks.md, "PNG writer").
  write_png(path, flipped, 6);
}

}  // namespace scr::ui
