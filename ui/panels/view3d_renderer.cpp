#include "panels/view3d_renderer.h"

#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <chrono>
#include <string>

#include "core/error.h"

namespace scr::ui {
namespace {

const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_rgb;
uniform mat4 u_mvp;
uniform vec3 u_tint;
uniform int u_use_tint;
out vec3 v_rgb;
void main() {
  gl_Position = u_mvp * vec4(a_pos, 1.0);
  v_rgb = u_use_tint != 0 ? u_tint : a_rgb;
}
)";

const char* kFragmentShader = R"(#version 330 core
in vec3 v_rgb;
out vec4 o_color;
void main() { o_color = vec4(v_rgb, 1.0); }
)";

unsigned compile(GLenum type, const char* source) {
  unsigned s = glCreateShader(type);
  glShaderSource(s, 1, &source, nullptr);
  glCompileShader(s);
  int ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw Error(std::string("3D view: shader does not compile: ") + log);
  }
  return s;
}

}  // namespace

View3DRenderer::~View3DRenderer() {
  if (!initialised_) return;
  for (Buffers* b : {&sets_[0], &sets_[1], &sets_[2], &lines_}) {
    glDeleteBuffers(1, &b->xyz);
    glDeleteBuffers(1, &b->rgb);
    glDeleteVertexArrays(1, &b->vao);
  }
  if (fbo_) glDeleteFramebuffers(1, &fbo_);
  if (color_texture_) glDeleteTextures(1, &color_texture_);
  if (depth_rb_) glDeleteRenderbuffers(1, &depth_rb_);
  glDeleteProgram(program_);
}

void View3DRenderer::init() {
  if (initialised_) return;
  unsigned vs = compile(GL_VERTEX_SHADER, kVertexShader), fs = compile(GL_FRAGMENT_SHADER, kFragmentShader);
  program_ = glCreateProgram();
  glAttachShader(program_, vs);
  glAttachShader(program_, fs);
  glLinkProgram(program_);
  glDeleteShader(vs);
  glDeleteShader(fs);
  int ok = 0;
  glGetProgramiv(program_, GL_LINK_STATUS, &ok);
  if (!ok) throw Error("3D view: shader program does not link");
  loc_mvp_ = glGetUniformLocation(program_, "u_mvp");
  loc_tint_ = glGetUniformLocation(program_, "u_tint");
  loc_use_tint_ = glGetUniformLocation(program_, "u_use_tint");
  for (Buffers* b : {&sets_[0], &sets_[1], &sets_[2], &lines_}) {
    glGenVertexArrays(1, &b->vao);
    glGenBuffers(1, &b->xyz);
    glGenBuffers(1, &b->rgb);
    glBindVertexArray(b->vao);
    glBindBuffer(GL_ARRAY_BUFFER, b->xyz);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    glBindBuffer(GL_ARRAY_BUFFER, b->rgb);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_UNSIGNED_BYTE, GL_TRUE, 0, nullptr);
  }
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  initialised_ = true;
}

void View3DRenderer::upload(Buffers& b, const std::vector<float>& xyz, const std::vector<uint8_t>& rgb) {
  init();
  const size_t n = std::min(xyz.size() / 3, rgb.size() / 3);
  glBindBuffer(GL_ARRAY_BUFFER, b.xyz);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(n * 3 * sizeof(float)), n ? xyz.data() : nullptr,
               GL_STATIC_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, b.rgb);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(n * 3), n ? rgb.data() : nullptr, GL_STATIC_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  b.count = n;
}

void View3DRenderer::set_points(PointSlot slot, const std::vector<float>& xyz, const std::vector<uint8_t>& rgb) {
  upload(sets_[static_cast<int>(slot)], xyz, rgb);
}

void View3DRenderer::set_lines(const LineSet& lines) { upload(lines_, lines.xyz, lines.rgb); }

void View3DRenderer::ensure_target(int width, int height) {
  init();
  if (fbo_ && width == width_ && height == height_) return;
  if (!fbo_) {
    glGenFramebuffers(1, &fbo_);
    glGenTextures(1, &color_texture_);
    glGenRenderbuffers(1, &depth_rb_);
  }
  glBindTexture(GL_TEXTURE_2D, color_texture_);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_rb_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color_texture_, 0);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb_);
  GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (status != GL_FRAMEBUFFER_COMPLETE) throw Error("3D view: offscreen framebuffer is incomplete");
  width_ = width;
  height_ = height;
}

void View3DRenderer::bind_target() {
  glGetIntegerv(GL_FRAMEBUFFER_BINDING, &previous_fbo_);
  glGetIntegerv(GL_VIEWPORT, previous_viewport_);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glViewport(0, 0, width_, height_);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_BLEND);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glUseProgram(program_);
  glUniformMatrix4fv(loc_mvp_, 1, GL_FALSE, view_projection_.data());  // Eigen is column-major like GL
}

void View3DRenderer::unbind_target() {
  glBindVertexArray(0);
  glUseProgram(0);
  glDisable(GL_DEPTH_TEST);
  glBindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(previous_fbo_));
  glViewport(previous_viewport_[0], previous_viewport_[1], previous_viewport_[2], previous_viewport_[3]);
}

namespace {

void draw_buffers(unsigned vao, size_t first, size_t count, GLenum mode, float size, bool tint,
                  const std::array<float, 3>& color, int loc_use_tint, int loc_tint) {
  if (count == 0) return;
  // glPointSize, not gl_PointSize: llvmpipe keeps its fast path for 1-px points that way.
  if (mode == GL_POINTS) glPointSize(size);
  glUniform1i(loc_use_tint, tint ? 1 : 0);
  glUniform3f(loc_tint, color[0], color[1], color[2]);
  glBindVertexArray(vao);
  glDrawArrays(mode, static_cast<GLint>(first), static_cast<GLsizei>(count));
}

}  // namespace

void View3DRenderer::draw_cloud_chunk() {
  const Buffers& cloud = sets_[0];
  if (!settings_.show_cloud || cloud_drawn_ >= cloud.count) return;
  const size_t chunk = std::clamp<size_t>(static_cast<size_t>(points_per_ms_ * budget_ms_), 5000, cloud.count);
  const size_t n = std::min(chunk, cloud.count - cloud_drawn_);
  const auto t0 = std::chrono::steady_clock::now();
  draw_buffers(cloud.vao, cloud_drawn_, n, GL_POINTS, settings_.cloud_point_size_px, false,
               settings_.ground_truth_color, loc_use_tint_, loc_tint_);
  glFlush();
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  // A smoothed rate: the next chunk fills the budget if this one's cost was typical.
  if (ms > 0.05 && n >= 5000) points_per_ms_ = 0.5 * points_per_ms_ + 0.5 * (n / ms);
  cloud_drawn_ += n;
}

void View3DRenderer::render(int width, int height, const Eigen::Matrix4f& view_projection, const RenderSettings& s) {
  if (width < 1 || height < 1) return;
  ensure_target(width, height);
  view_projection_ = view_projection;
  settings_ = s;
  cloud_drawn_ = 0;
  bind_target();
  glClearColor(s.background[0], s.background[1], s.background[2], 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (s.show_lines)
    draw_buffers(lines_.vao, 0, lines_.count, GL_LINES, 1.0f, false, s.ground_truth_color, loc_use_tint_, loc_tint_);
  if (s.show_ground_truth)
    draw_buffers(sets_[1].vao, 0, sets_[1].count, GL_POINTS, s.frame_point_size_px, s.tint_ground_truth,
                 s.ground_truth_color, loc_use_tint_, loc_tint_);
  if (s.show_predicted)
    draw_buffers(sets_[2].vao, 0, sets_[2].count, GL_POINTS, s.frame_point_size_px, s.tint_predicted, s.predicted_color,
                 loc_use_tint_, loc_tint_);
  draw_cloud_chunk();
  unbind_target();
}

bool View3DRenderer::refine() {
  if (!fbo_ || complete()) return false;
  bind_target();
  draw_cloud_chunk();
  unbind_target();
  return true;
}

}  // namespace scr::ui
