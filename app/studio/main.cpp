// scr-studio: the desktop app over the engine. For now: open a scene, show its summary and first frame,
// status bar; --screenshot F.png --frames N renders N frames, saves the framebuffer and exits (for tests).
#include <cstdio>
#include <cstring>
#include <optional>
#include <string>

#include "app_shell.h"
#include "core/error.h"
#include "data/scene.h"
#include "scene_panel.h"
#include "status_bar.h"

namespace {

const char* kUsage =
    "usage: scr-studio [--scene DIR] [--screenshot F.png] [--frames N] [--size WxH]\n\n"
    "  --scene DIR        open a scene (7-Scenes layout, or one made by `scr synth`)\n"
    "  --screenshot F     render --frames frames (default 3), save the window as PNG F, exit 0\n"
    "  --frames N         frames to render before the screenshot (or before exiting)\n"
    "  --size WxH         window size (default 1280x800)\n";

}  // namespace

int main(int argc, char** argv) {
  scr::ui::ShellOptions shell;
  std::string scene_dir;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&](const char* name) -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "scr-studio: %s needs a value\n\n%s", name, kUsage);
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      std::printf("%s", kUsage);
      return 0;
    } else if (a == "--scene") {
      scene_dir = value("--scene");
    } else if (a == "--screenshot") {
      shell.screenshot = value("--screenshot");
    } else if (a == "--frames") {
      shell.frames = std::atoi(value("--frames").c_str());
    } else if (a == "--size") {
      std::string s = value("--size");
      if (std::sscanf(s.c_str(), "%dx%d", &shell.width, &shell.height) != 2 || shell.width < 320 || shell.height < 240) {
        std::fprintf(stderr, "scr-studio: --size '%s': expected WxH, at least 320x240\n", s.c_str());
        return 2;
      }
    } else {
      std::fprintf(stderr, "scr-studio: unknown argument '%s'\n\n%s", a.c_str(), kUsage);
      return 2;
    }
  }

  scr::ui::SceneSummary summary;
  scr::ui::StatusInfo status;
  std::optional<scr::Scene> scene;
  cv::Mat first_color;
  if (!scene_dir.empty()) {
    try {
      scene = scr::Scene::open(scene_dir);
      summary.path = scene->dir().string();
      summary.registration = scr::to_string(scene->config().registration);
      const scr::PinholeCamera& c = scene->full_camera();
      char buf[160];
      std::snprintf(buf, sizeof buf, "%dx%d  fx %.1f fy %.1f  cx %.1f cy %.1f", c.width, c.height, c.fx, c.fy, c.cx, c.cy);
      summary.camera = buf;
      summary.train_frames = static_cast<int>(scene->frames(scr::Split::kTrain).size());
      summary.test_frames = static_cast<int>(scene->frames(scr::Split::kTest).size());
      summary.train_sequences = scene->sequences(scr::Split::kTrain);
      summary.test_sequences = scene->sequences(scr::Split::kTest);
      const scr::FrameId& id = scene->frames(scr::Split::kTrain).front();
      summary.current_frame = id.name();
      first_color = scene->load(id).color;
      status.scene = scene->name();
    } catch (const scr::Error& e) {
      // A bad path or broken frame is a message in the app, never a crash.
      status.message = e.what();
      summary = {};
    }
  }

  try {
    scr::ui::AppShell app(shell);
    scr::ui::GlTexture color;
    if (!first_color.empty()) color.upload(first_color);
    return app.run([&](const scr::ui::FrameTiming& t) {
      status.frame_ms = t.frame_ms;
      scr::ui::draw_scene_panel(summary, color);
      scr::ui::draw_status_bar(status);
    });
  } catch (const scr::Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
