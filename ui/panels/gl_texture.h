// An OpenGL texture holding an RGB image for ImGui::Image. Upload happens on the GUI thread only.
#pragma once

#include <opencv2/core.hpp>

namespace scr::ui {

class GlTexture {
 public:
  GlTexture() = default;
  ~GlTexture();
  GlTexture(const GlTexture&) = delete;
  GlTexture& operator=(const GlTexture&) = delete;

  // Uploads a CV_8UC3 RGB (or CV_8UC1 grey) image, replacing the previous one.
  void upload(const cv::Mat& image);
  void* imgui_id() const { return reinterpret_cast<void*>(static_cast<intptr_t>(id_)); }
  bool empty() const { return id_ == 0; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  unsigned id_ = 0;
  int width_ = 0, height_ = 0;
};

}  // namespace scr::ui
