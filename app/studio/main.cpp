// scr-studio: the desktop app over the engine (scene browser, coordinate images, 3D view, live training; the
// augmentation lab, RANSAC player, failure inspector and live localisation). Also the modes the tests and
// benchmarks use: --screenshot F.png (render, save the window, exit), --state-json F, --input STEP and --bench.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "bench.h"
#include "core/json_io.h"
#include "input_script.h"
#include "panels/app_shell.h"
#include "studio_app.h"
#include "studio_flags.h"
#include "vis/recent_scenes.h"

int main(int argc, char** argv) {
  const auto process_start = std::chrono::steady_clock::now();
  scr::studio::StudioSettings settings;
  try {
    if (!scr::studio::parse_studio_flags(argc, argv, settings)) return 0;  // --help
  } catch (const std::exception& e) {
    const std::string m = e.what();
    std::fprintf(stderr, "scr-studio: %s%s\n", m.c_str(), m.find("--help") == std::string::npos ? " (see --help)" : "");
    return 2;
  }
  if (settings.print_options) {
    std::printf("%s\n", scr::studio::settings_json(settings).dump(2).c_str());
    return 0;
  }
  scr::ui::ShellOptions& shell = settings.shell;
  const scr::studio::StudioOptions& app = settings.app;
  if (shell.ini_file.empty()) {
    // The user's window arrangement lives beside the recent-scenes list, not in the working directory.
    scr::fs::path ini = scr::ui::default_recent_file().parent_path() / "imgui.ini";
    std::error_code ec;
    if (!app.screenshot) scr::fs::create_directories(ini.parent_path(), ec);
    shell.ini_file = ini.string();
  }

  try {
    scr::ui::AppShell window(shell);
    scr::studio::StudioApp studio(app);
    studio.attach(window);
    std::unique_ptr<scr::studio::BenchDriver> driver;
    if (settings.bench)
      driver = std::make_unique<scr::studio::BenchDriver>(studio, window, settings.bench_frames, process_start,
                                                          settings.bench_json);
    std::unique_ptr<scr::studio::InputScript> script;
    if (!settings.input.empty()) {
      std::vector<scr::studio::InputStep> steps;
      for (const std::string& s : settings.input) steps.push_back(scr::studio::parse_input_step(s));
      script = std::make_unique<scr::studio::InputScript>(std::move(steps));
      if (script->uses_mouse()) window.allow_mouse();
    }
    int rc = window.run(
        [&](const scr::ui::FrameTiming& t) {
          if (driver) driver->before_frame(t);
          if (script) script->before_frame(window, studio);
          studio.frame(t);
          if (studio.quit_requested()) window.request_exit(0);
        },
        [&] { return studio.ready() && (!script || script->done()); }, [&] { return studio.animating(); });
    if (script && !script->errors().empty() && rc == 0) rc = 4;
    if (rc == 3) std::fprintf(stderr, "scr-studio: still waiting for:%s\n", studio.waiting_for().c_str());
    std::printf("%s", studio.exit_report().c_str());
    std::fflush(stdout);
    if (!settings.state_json.empty()) scr::save_json_file(settings.state_json, studio.state_json());
    return rc;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "scr-studio: %s\n", e.what());
    return 1;
  }
}
