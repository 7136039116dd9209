// The 3D view panel: the renderer's offscreen image filling the panel, its toggles (cloud, frame points,
// frustums and trajectories, colours, point sizes, reset view), "export PLY" (a folder to write the cloud and
// the frame's points to; the app writes them) and the mouse: left-drag orbits, right- or
// middle-drag pans, the wheel zooms, only while the image itself is hovered or being dragged (so ImGui's
// other widgets keep the mouse). The image is re-rendered only when something changed, then refined with
// more of the cloud in the following frames until all of it is drawn.
#pragma once

#include <optional>
#include <string>

#include "panels/view3d_renderer.h"
#include "vis/orbit_camera.h"

namespace scr::ui {

struct View3DState {
  OrbitCamera camera;
  RenderSettings settings;
  bool dirty = true;            // re-render at the next draw (set by the app when data changed)
  bool reset_requested = true;  // fit the camera to `bounds` at the next draw
  bool always_render = false;   // re-render every frame (the bench's "orbit" phase)
  int renders = 0;              // how many times the image was rendered anew (for the bench)
  int refinements = 0;          // frames that added a chunk of the cloud to the image
  char export_dir[1024] = "";   // "export PLY"'s folder (the app sets its default)
};

struct View3DAction {
  std::optional<std::string> export_dir;  // "export PLY" > "write" was pressed: write the PLY files there
};

struct View3DInfo {
  Bounds3 bounds;
  Eigen::Vector3f up = Eigen::Vector3f::UnitZ();
  size_t cloud_points = 0, frame_points = 0, predicted_points = 0;
  std::string status;       // e.g. "loading point cloud 40%"
  std::string export_note;  // what "export PLY" writes now (or why it cannot), and the last export's outcome
};

View3DAction draw_view3d_panel(View3DRenderer& renderer, View3DState& state, const View3DInfo& info);

}  // namespace scr::ui
