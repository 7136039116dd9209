// The 3D view's OpenGL 3.3 core renderer: point sets (the scene cloud, the current frame's ground-truth and
// predicted points) and coloured lines (frustums, trajectories) drawn into an offscreen framebuffer whose
// colour texture the 3D panel shows as an ImGui image. GUI thread only: every call uploads or draws.
// The cloud is drawn progressively: a view change draws the first chunk of it (its points are in random
// order, so any prefix is an even subsample) and refine() adds chunks in later frames onto the same depth
// buffer, each sized to a time budget, so a million points never stall a frame (llvmpipe shades vertices on
// the calling thread, ~0.2-0.4 us a point on 2 cores).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "vis/line_set.h"

namespace scr::ui {

enum class PointSlot { kCloud = 0, kFrameGroundTruth = 1, kFramePredicted = 2 };

struct RenderSettings {
  float cloud_point_size_px = 1.0f;
  float frame_point_size_px = 2.0f;
  bool show_cloud = true;
  bool show_ground_truth = true;
  bool show_predicted = true;
  bool show_lines = true;
  // Frame points drawn in one colour (else their pixel's colour).
  bool tint_ground_truth = true;
  bool tint_predicted = true;
  std::array<float, 3> ground_truth_color = {0.2f, 0.9f, 0.3f};
  std::array<float, 3> predicted_color = {1.0f, 0.35f, 0.75f};
  std::array<float, 3> background = {0.06f, 0.07f, 0.09f};
};

class View3DRenderer {
 public:
  View3DRenderer() = default;
  ~View3DRenderer();
  View3DRenderer(const View3DRenderer&) = delete;
  View3DRenderer& operator=(const View3DRenderer&) = delete;

  // 3 floats and 3 bytes per point; replaces the slot's points.
  void set_points(PointSlot slot, const std::vector<float>& xyz, const std::vector<uint8_t>& rgb);
  void set_lines(const LineSet& lines);
  // Clears the offscreen target (resized to width x height px) and draws the lines, the frame points and the
  // first chunk of the cloud; restores the default framebuffer.
  void render(int width, int height, const Eigen::Matrix4f& view_projection, const RenderSettings& settings);
  // Draws the next chunk of the cloud with the last render()'s view; false when the cloud is complete.
  bool refine();
  bool complete() const { return !settings_.show_cloud || cloud_drawn_ >= sets_[0].count; }
  size_t cloud_drawn() const { return cloud_drawn_; }
  // Time per frame given to cloud points (default 5 ms); the chunk size follows from the measured rate.
  void set_cloud_budget_ms(double ms) { budget_ms_ = ms; }

  void* imgui_texture() const { return reinterpret_cast<void*>(static_cast<intptr_t>(color_texture_)); }
  bool has_image() const { return color_texture_ != 0; }
  int width() const { return width_; }
  int height() const { return height_; }
  size_t point_count(PointSlot slot) const { return sets_[static_cast<int>(slot)].count; }

 private:
  struct Buffers {
    unsigned vao = 0, xyz = 0, rgb = 0;
    size_t count = 0;
  };
  void init();
  void upload(Buffers& b, const std::vector<float>& xyz, const std::vector<uint8_t>& rgb);
  void ensure_target(int width, int height);
  void draw_cloud_chunk();
  void bind_target();
  void unbind_target();

  bool initialised_ = false;
  unsigned program_ = 0;
  int loc_mvp_ = -1, loc_tint_ = -1, loc_use_tint_ = -1;
  std::array<Buffers, 3> sets_;
  Buffers lines_;
  unsigned fbo_ = 0, color_texture_ = 0, depth_rb_ = 0;
  int width_ = 0, height_ = 0;
  Eigen::Matrix4f view_projection_ = Eigen::Matrix4f::Identity();
  RenderSettings settings_;
  size_t cloud_drawn_ = 0;
  double budget_ms_ = 5.0;
  double points_per_ms_ = 5000.0;  // measured rate, updated after every chunk
  int previous_fbo_ = 0;
  int previous_viewport_[4] = {0, 0, 0, 0};
};

}  // namespace scr::ui
