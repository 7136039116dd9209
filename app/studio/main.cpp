// scr-studio: the desktop app over the engine (scene browser, coordinate images, 3D view, live training; the
// augmentation lab, RANSAC player, failure inspector and live localisation). Also the modes the tests and
// benchmarks use: --screenshot F.png (render, save the window, exit), --state-json F and --bench.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "app_shell.h"
#include "augment_lab.h"
#include "bench.h"
#include "core/error.h"
#include "core/json_io.h"
#include "layout.h"
#include "recent_scenes.h"
#include "studio_app.h"

namespace {

const char* kUsage =
    "usage: scr-studio [--scene DIR] [--model MODEL_DIR] [options]\n\n"
    "  --scene DIR          open a scene (7-Scenes layout, or one made by `scr synth`)\n"
    "  --model DIR          load a model folder (model.json + weights.pt, from `scr train` or the Studio)\n"
    "  --device NAME        device for models: auto (default) | cpu | cuda\n"
    "  --points N           point budget of the scene's cloud (default 300000)\n"
    "  --size WxH           window size (default 1280x800)\n"
    "  --train              start training at once (options: the cpu preset, --train-config, --train-steps)\n"
    "  --train-config F     training options JSON merged into the cpu preset (as `scr train --config`)\n"
    "  --train-steps N      run length in steps (max_steps)\n"
    "  --train-out DIR      the run's model folder (default <cache>/studio/<scene>-model)\n"
    "  --screenshot F.png   render at least --frames frames (default 3) until everything asked for is shown\n"
    "                       (with --train: until the run ends), save the window as PNG, exit 0\n"
    "                       (3: timed out waiting, the picture is still written)\n"
    "  --frames N           frames before the screenshot\n"
    "  --panel NAME         what the window shows: all (default) | scene | images | 3d | training | augment |\n"
    "                       ransac | inspector | live (ransac, inspector, live: with the image panels and 3D view)\n"
    "  --tool NAME          the Tools tab shown first in the full layout: training (default) | augment | ransac |\n"
    "                       inspector | live\n"
    "  --frame ID           browse this frame first (e.g. seq-02/frame-000003)\n"
    "  --state-json F       on exit, write what the panels show as JSON (frame, tools, where overlays are drawn)\n"
    "augmentation lab:\n"
    "  --aug KEY=VALUE      set a range / probability (keys of the \"augmentation\" object of a training config,\n"
    "                       e.g. scale_min=0.9; a share p_2d / p_3d / p_original rescales the other two; the\n"
    "                       others start as the training options' ranges: the cpu preset's or --train-config's);\n"
    "                       repeatable\n"
    "  --aug-seed N         the preview's seed (default 1; Shuffle draws a new one)\n"
    "  --aug-count N        samples in the preview (default 8)\n"
    "  --aug-mode MODE      preview: mix (as training draws, default) | 2d | 3d\n"
    "  --aug-mask           overlay the mask (pixels without a label) on the preview\n"
    "  --aug-use            put the lab's ranges into the training options at start (\"Use for training\")\n"
    "  --aug-save F         write the lab's ranges as a `scr train --config` file at start (\"Save\")\n"
    "RANSAC player, inspector, live localisation:\n"
    "  --solver KEY=VALUE   hypotheses (K), inlier_threshold_px (tau), refinement_steps (R), refinement_max_inliers\n"
    "                       (P), refinement_min_inliers (Q), threads, seed (solver_fields(), engine/solver); "
    "repeatable\n"
    "  --oracle NOISE[,OUT] use ground-truth coordinates with NOISE px of noise and the share OUT of outliers\n"
    "                       instead of the model (as `scr localize --oracle --noise-px NOISE --outliers OUT`)\n"
    "  --ransac-step N      the player's step shown: 0..K-1 the hypotheses, then the refinement steps, then the\n"
    "                       final pose (default 0)\n"
    "  --evaluate           the inspector evaluates the test split at once (a screenshot waits for it)\n"
    "  --inspect-row N      then sort worst first and open row N (0: the worst frame) in every panel\n"
    "  --export-figures DIR then write Figure 3/4 as PNG to DIR (the files of `scr eval --report`)\n"
    "  --live fast|realtime play the live localisation of a test sequence at once (a screenshot waits for its end\n"
    "                       and the frame rate is printed on exit)\n"
    "  --live-sequence NAME the test sequence to play (default the first)\n"
    "  --timeout S          screenshot: give up waiting after S seconds (default 300)\n"
    "  --bench              measure GUI frame times (idle, orbit, training, training + orbit) and the time to\n"
    "                       the first full frame; prints a table and JSON; --points defaults to 1000000\n"
    "  --bench-frames N     frames per bench phase (default 300)\n"
    "  --bench-json F       also write the bench's JSON to F\n"
    "  --max-fps N          frame-rate cap (default 60; screenshot runs 30), 0 = none\n"
    "  --idle-fps N         frame rate after a second without input (default 10; bench: = --max-fps)\n"
    "  --ini F              ImGui layout file (default $XDG_CONFIG_HOME/scr/imgui.ini)\n";

[[noreturn]] void usage_error(const std::string& message) {
  std::fprintf(stderr, "scr-studio: %s\n\n%s", message.c_str(), kUsage);
  std::exit(2);
}

double to_double(const std::string& name, const std::string& v, double lo, double hi) {
  char* end = nullptr;
  double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end || !(x >= lo && x <= hi))
    usage_error(name + " '" + v + "': expected a number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return x;
}

int to_int(const std::string& name, const std::string& v, long lo, long hi) {
  char* end = nullptr;
  long x = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end || x < lo || x > hi)
    usage_error(name + " '" + v + "': expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return static_cast<int>(x);
}

}  // namespace

int main(int argc, char** argv) {
  const auto process_start = std::chrono::steady_clock::now();
  scr::ui::ShellOptions shell;
  scr::studio::StudioOptions app;
  bool bench = false, points_given = false, fps_given = false, idle_given = false;
  int bench_frames = 300;
  std::string bench_json, state_json;
  bool tool_given = false;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage_error(a + " needs a value");
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      std::printf("%s", kUsage);
      return 0;
    } else if (a == "--scene") {
      app.scene_dir = value();
    } else if (a == "--model") {
      app.model_dir = value();
    } else if (a == "--device") {
      app.device = value();
    } else if (a == "--points") {
      app.point_budget = to_int(a, value(), 0, 50000000);
      points_given = true;
    } else if (a == "--screenshot") {
      shell.screenshot = value();
    } else if (a == "--frames") {
      shell.frames = to_int(a, value(), 1, 1000000);
    } else if (a == "--panel") {
      const std::string v = value();
      const auto panel = scr::ui::parse_panel(v);
      if (!panel) usage_error("--panel '" + v + "': expected all, scene, images, 3d, " + scr::ui::tool_names(", "));
      app.panel = *panel;
    } else if (a == "--tool") {
      const std::string v = value();
      tool_given = true;
      const auto tool = scr::ui::parse_tool(v);
      if (!tool) usage_error("--tool '" + v + "': expected " + scr::ui::tool_names(", "));
      app.tool = *tool;
    } else if (a == "--frame") {
      app.frame = value();
    } else if (a == "--state-json") {
      state_json = value();
    } else if (a == "--aug") {
      const std::string v = value();
      try {
        scr::AugmentOptions check = scr::TrainOptions::preset_options("cpu").augmentation;
        scr::ui::set_augment_option(check, v);  // a bad key or value is a usage error now, not in the lab
      } catch (const std::exception& e) {
        usage_error(std::string("--aug ") + e.what());
      }
      app.aug_settings.push_back(v);
    } else if (a == "--aug-seed") {
      app.aug_seed = static_cast<uint64_t>(to_int(a, value(), 0, 2000000000));
    } else if (a == "--aug-count") {
      app.aug_count = to_int(a, value(), 1, 16);
    } else if (a == "--aug-mode") {
      const std::string m = value();
      if (m == "mix")
        app.aug_mode = 0;
      else if (m == "2d")
        app.aug_mode = 1;
      else if (m == "3d")
        app.aug_mode = 2;
      else
        usage_error("--aug-mode '" + m + "': expected mix, 2d or 3d");
    } else if (a == "--aug-mask") {
      app.aug_mask = true;
    } else if (a == "--aug-use") {
      app.aug_use = true;
    } else if (a == "--aug-save") {
      app.aug_save = value();
    } else if (a == "--solver") {
      const std::string v = value();
      try {
        scr::ui::set_solver_option(app.solver, app.solver_seed, v);
      } catch (const std::exception& e) {
        usage_error(std::string("--solver ") + e.what());
      }
    } else if (a == "--oracle") {
      const std::string v = value();
      const size_t comma = v.find(',');
      app.source.oracle = true;
      app.source.noise_px = to_double(a, v.substr(0, comma), 0, 1e4);
      if (comma != std::string::npos) app.source.outlier_ratio = to_double(a, v.substr(comma + 1), 0, 1);
    } else if (a == "--ransac-step") {
      app.ransac_step = to_int(a, value(), 0, 2000000000);
    } else if (a == "--evaluate") {
      app.evaluate = true;
    } else if (a == "--inspect-row") {
      app.inspect_row = to_int(a, value(), 0, 100000000);
    } else if (a == "--export-figures") {
      app.export_figures = value();
    } else if (a == "--live") {
      app.live = value();
      if (app.live != "fast" && app.live != "realtime")
        usage_error("--live '" + app.live + "': expected fast or realtime");
    } else if (a == "--live-sequence") {
      app.live_sequence = value();
    } else if (a == "--timeout") {
      shell.screenshot_timeout_s = to_int(a, value(), 1, 86400);
    } else if (a == "--train") {
      app.train = true;
    } else if (a == "--train-config") {
      app.train_config = value();
    } else if (a == "--train-steps") {
      app.train_steps = to_int(a, value(), 1, 2000000000);
    } else if (a == "--train-out") {
      app.train_out = value();
    } else if (a == "--bench") {
      bench = true;
    } else if (a == "--bench-frames") {
      bench_frames = to_int(a, value(), 10, 100000);
    } else if (a == "--bench-json") {
      bench_json = value();
    } else if (a == "--max-fps") {
      shell.max_fps = to_int(a, value(), 0, 1000);
      fps_given = true;
    } else if (a == "--idle-fps") {
      shell.idle_fps = to_int(a, value(), 0, 1000);
      idle_given = true;
    } else if (a == "--ini") {
      shell.ini_file = value();
    } else if (a == "--size") {
      std::string s = value();
      if (std::sscanf(s.c_str(), "%dx%d", &shell.width, &shell.height) != 2 || shell.width < 320 || shell.height < 240)
        usage_error("--size '" + s + "': expected WxH, at least 320x240");
    } else {
      usage_error("unknown argument '" + a + "'");
    }
  }
  if (bench && !shell.screenshot.empty()) usage_error("--bench and --screenshot do not go together");
  if (bench && app.scene_dir.empty()) usage_error("--bench needs --scene");
  if (bench && !points_given) app.point_budget = 1000000;
  if ((app.inspect_row >= 0 || !app.export_figures.empty()) && !app.evaluate)
    usage_error("--inspect-row and --export-figures need --evaluate");
  if (!tool_given && app.panel.kind == scr::ui::PanelChoice::Kind::kTool) app.tool = app.panel.tool;
  app.screenshot = !shell.screenshot.empty() || bench;
  // Screenshot runs leave the CPU to the work they wait for (training, loading).
  if (!shell.screenshot.empty() && !fps_given) shell.max_fps = 30;
  if (shell.ini_file.empty()) {
    // The user's window arrangement lives beside the recent-scenes list, not in the working directory.
    scr::fs::path ini = scr::ui::default_recent_file().parent_path() / "imgui.ini";
    std::error_code ec;
    if (!app.screenshot) scr::fs::create_directories(ini.parent_path(), ec);
    shell.ini_file = ini.string();
  }
  if (bench) {
    // Frame times are measured at the full rate (as while the user moves the mouse).
    if (!idle_given) shell.idle_fps = 0;
    shell.vsync = false;
    shell.remember_layout = false;
    shell.ignore_mouse = true;
  }

  try {
    scr::ui::AppShell window(shell);
    scr::studio::StudioApp studio(app);
    std::unique_ptr<scr::studio::BenchDriver> driver;
    if (bench)
      driver = std::make_unique<scr::studio::BenchDriver>(studio, window, bench_frames, process_start, bench_json);
    int rc = window.run(
        [&](const scr::ui::FrameTiming& t) {
          if (driver) driver->before_frame(t);
          studio.frame(t);
        },
        [&] { return studio.ready(); }, [&] { return studio.animating(); });
    if (rc == 3) std::fprintf(stderr, "scr-studio: still waiting for:%s\n", studio.waiting_for().c_str());
    std::printf("%s", studio.exit_report().c_str());
    std::fflush(stdout);
    if (!state_json.empty()) scr::save_json_file(state_json, studio.state_json());
    return rc;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "scr-studio: %s\n", e.what());
    return 1;
  }
}
