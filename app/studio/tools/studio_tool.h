// One Studio tool (training, augmentation lab, RANSAC player, failure inspector, live localisation) as a unit:
// it owns its worker, counters, textures and notices, draws through its ui/ panel, adds its lines to the 3D
// view, says when a screenshot run may take its picture, and writes its part of --state-json. It reads and
// edits the shared StudioContext; what it needs of the app goes through StudioContext::host.
//
// Adding a tool: a value in ui::Tool with its entry in ui::tool_list() (ui/panels/layout.cpp: name, tab, title), and
// a new file here with its case in make_tool (tools/make_tool.cpp; the compiler asks for it).
#pragma once

#include <array>
#include <cmath>
#include <memory>
#include <string>

#include "core/json_io.h"
#include "panels/gl_texture.h"
#include "studio_context.h"
#include "vis/line_set.h"

namespace scr::studio {

class StudioTool {
 public:
  explicit StudioTool(StudioContext& ctx) : ctx_(ctx) {}
  virtual ~StudioTool() = default;
  StudioTool(const StudioTool&) = delete;
  StudioTool& operator=(const StudioTool&) = delete;

  virtual ui::Tool id() const = 0;
  // After the constructor, once --train-config and the other tools' start-up state are applied.
  virtual void start() {}
  // A new scene is open: what the tool holds belongs to the old one.
  virtual void on_scene_opened() {}
  // A new frame is on screen (ctx.frame).
  virtual void on_frame_shown() {}
  // The box the coordinate images are coloured over (ctx.coordinate_bounds) changed.
  virtual void on_bounds_changed() {}
  // A model arrived (ctx.model).
  virtual void on_model_loaded() {}
  // Once a GUI frame, before anything is drawn: take the worker's results, request what the tool shows, start
  // what the command line asked for.
  virtual void update() {}
  // The tool's tab (or window) contents.
  virtual void draw() = 0;
  // Its frustums and paths in the 3D view (called by StudioHost::refresh_lines).
  virtual void add_lines(ui::LineSet& lines, float frustum_depth) const {}
  // Everything the command line asked of it has arrived (screenshot runs wait for this).
  virtual bool ready() const { return true; }
  virtual std::string waiting_for() const { return ""; }  // " ransac" etc., for the screenshot's log
  virtual bool animating() const { return false; }        // keep the full frame rate
  virtual void write_state(Json& state) const {}          // its part of --state-json
  virtual std::string exit_report() const { return ""; }  // lines for stdout at exit
  virtual void shut_down() {}                             // the window closes: stop its work

 protected:
  bool shown() const { return ctx_.tool_shown(id()); }
  StudioContext& ctx_;
};

std::unique_ptr<StudioTool> make_tool(ui::Tool tool, StudioContext& ctx);

// Small helpers of the tools' state dumps and 3D lines.
inline Json rect_json(const ui::ScreenRect& r) { return Json::array({r.x, r.y, r.w, r.h}); }
inline Json finite_or_null(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }
inline ui::Rgb8 rgb8(const std::array<uint8_t, 3>& c) { return {c[0], c[1], c[2]}; }

}  // namespace scr::studio
