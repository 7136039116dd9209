#include "panels/screenshot.h"

#include <GL/gl.h>

#include <opencv2/core.hpp>

#include "data/image_io.h"

namespace scr::ui {

void save_framebuffer_png(const std::string& path, int framebuffer_height, const FramebufferRegion& r) {
  cv::Mat rgb(r.height, r.width, CV_8UC3);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  // OpenGL's rows count from the bottom.
  glReadPixels(r.x, framebuffer_height - r.y - r.height, r.width, r.height, GL_RGB, GL_UNSIGNED_BYTE, rgb.data);
  cv::Mat flipped;
  cv::flip(rgb, flipped, 0);  // OpenGL's origin is bottom-left
  // Screenshots go into docs/: level 6 (adaptive row filters) comes within a few per cent of level 9's size in a
  // fraction of its time (docs/benchmarks.md, "PNG writer").
  write_png(path, flipped, 6);
}

}  // namespace scr::ui
