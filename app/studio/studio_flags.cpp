#include "studio_flags.h"

#include <cstdio>
#include <iostream>

#include "core/error.h"
#include "input_script.h"
#include "vis/augment_lab.h"

namespace scr::studio {
namespace {

using S = StudioSettings;
using cli::UsageError;

const char* const kGeneral = "";
const char* const kAugment = "augmentation lab";
const char* const kTools = "RANSAC player, inspector, live localisation";
const char* const kRun = "screenshots, benchmark, window";

long parse_long(const std::string& flag, const std::string& v, long lo, long hi) {
  char* end = nullptr;
  errno = 0;
  const long x = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end) throw UsageError("option --" + flag + ": '" + v + "' is not an integer");
  if (errno == ERANGE || x < lo || x > hi)
    throw UsageError("option --" + flag + ": " + v + " is out of range (expected an integer in [" + std::to_string(lo) +
                     ", " + std::to_string(hi) + "])");
  return x;
}

double parse_number(const std::string& flag, const std::string& v, double lo, double hi) {
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end) throw UsageError("option --" + flag + ": '" + v + "' is not a number");
  if (!(x >= lo && x <= hi))
    throw UsageError("option --" + flag + ": " + v + " is out of range (expected a number in [" + format_number(lo) +
                     ", " + format_number(hi) + "])");
  return x;
}

// An integer flag in [lo, hi]; `ref` is its field. `unset` (a value meaning "not given") reads back as null.
template <class T>
StudioFlag int_flag(const char* name, const char* section, const std::string& help, long lo, long hi, T& (*ref)(S&),
                    std::optional<long> unset = std::nullopt) {
  StudioFlag f{name, "N", section, help + " [an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]]"};
  f.set = [name, lo, hi, ref](S& s, const std::string& v) { ref(s) = static_cast<T>(parse_long(name, v, lo, hi)); };
  f.get = [ref, unset](const S& s) -> Json {
    const T v = ref(const_cast<S&>(s));
    if (unset && static_cast<long>(v) == *unset) return nullptr;
    return v;
  };
  return f;
}

StudioFlag text_flag(const char* name, const char* value_name, const char* section, const std::string& help,
                     std::string& (*ref)(S&)) {
  StudioFlag f{name, value_name, section, help};
  f.set = [ref](S& s, const std::string& v) { ref(s) = v; };
  f.get = [ref](const S& s) -> Json {
    const std::string& v = ref(const_cast<S&>(s));
    return v.empty() ? Json(nullptr) : Json(v);
  };
  return f;
}

// A WxH flag into two int fields (0 x 0 while unset, shown as `unset`): min_w x min_h up to max_side a side.
StudioFlag size_flag(const char* name, const char* section, const std::string& help, int min_w, int min_h, int max_side,
                     const Json& unset, int& (*width)(S&), int& (*height)(S&)) {
  StudioFlag f{name, "WxH", section, help};
  f.set = [=](S& s, const std::string& x) {
    int w = 0, h = 0;
    char extra = 0;
    if (std::sscanf(x.c_str(), "%dx%d%c", &w, &h, &extra) != 2 || w < min_w || h < min_h || w > max_side ||
        h > max_side)
      throw UsageError("option --" + std::string(name) + ": '" + x + "' is not WxH with " + std::to_string(min_w) +
                       "x" + std::to_string(min_h) + " <= WxH <= " + std::to_string(max_side) + "x" +
                       std::to_string(max_side));
    width(s) = w;
    height(s) = h;
  };
  f.get = [=](const S& s) -> Json {
    S& m = const_cast<S&>(s);
    if (width(m) <= 0) return unset;
    return std::to_string(width(m)) + "x" + std::to_string(height(m));
  };
  return f;
}

StudioFlag path_flag(const char* name, const char* value_name, const char* section, const std::string& help,
                     fs::path& (*ref)(S&)) {
  StudioFlag f{name, value_name, section, help};
  f.set = [ref](S& s, const std::string& v) { ref(s) = v; };
  f.get = [ref](const S& s) -> Json {
    const fs::path& v = ref(const_cast<S&>(s));
    return v.empty() ? Json(nullptr) : Json(v.string());
  };
  return f;
}

StudioFlag bool_flag(const char* name, const char* section, const std::string& help, bool& (*ref)(S&)) {
  StudioFlag f{name, "", section, help};
  f.set = [ref](S& s, const std::string&) { ref(s) = true; };
  f.get = [ref](const S& s) -> Json { return ref(const_cast<S&>(s)); };
  return f;
}

// A choice among `names` (stored as its index).
StudioFlag choice_flag(const char* name, const char* section, const std::string& help, std::vector<std::string> names,
                       int& (*ref)(S&)) {
  std::string value_name;
  for (const std::string& n : names) value_name += (value_name.empty() ? "" : "|") + n;
  StudioFlag f{name, value_name, section, help};
  f.set = [name, names, value_name, ref](S& s, const std::string& v) {
    for (size_t i = 0; i < names.size(); ++i)
      if (names[i] == v) {
        ref(s) = static_cast<int>(i);
        return;
      }
    throw UsageError("option --" + std::string(name) + ": '" + v + "' is not one of " + value_name);
  };
  f.get = [names, ref](const S& s) -> Json { return names.at(ref(const_cast<S&>(s))); };
  return f;
}

// What the Studio opens: the scene, its frames and resolution, the model, the device, the cloud.
void add_open_flags(std::vector<StudioFlag>& v) {
  v.push_back(text_flag(
      "scene", "DIR", kGeneral,
      "open a scene (7-Scenes, 12-Scenes, TUM RGB-D or DSAC* layout, or one made by `scr synth`)",
      +[](S& s) -> std::string& { return s.app.scene_dir; }));
  v.push_back(text_flag(
      "scene-config", "FILE", kGeneral,
      "the --scene's config JSON (cameras, registration), as scr's --scene-config; default "
      "<scene>/scr_scene.json if present",
      +[](S& s) -> std::string& { return s.app.scene_config; }));
  v.push_back(text_flag(
      "cache", "DIR", kGeneral,
      "cache directory for scene coordinates, as scr's --cache; unset: $SCR_CACHE_DIR, else "
      "$XDG_CACHE_HOME/scr",
      +[](S& s) -> std::string& { return s.app.cache_dir; }));
  v.push_back(size_flag(
      "resolution", kGeneral,
      "resample images, coordinates and intrinsics to WxH (e.g. 320x240), as scr's --resolution; "
      "default native",
      8, 8, 8192, nullptr, +[](S& s) -> int& { return s.app.width; }, +[](S& s) -> int& { return s.app.height; }));
  {
    StudioFlag f{
        "poses", "FILE", kGeneral,
        "the --scene's ground-truth poses from a pose file ('image qw qx qy qz tx ty tz [f]', world-to-camera, "
        "the colour camera: the pseudo ground truth's dslam/sfm files) for every tool, as `scr eval --poses`; "
        "repeat for a training and a test file",
        true};
    f.set = [](S& s, const std::string& x) { s.app.poses.push_back(x); };
    f.get = [](const S& s) -> Json {
      Json a = Json::array();
      for (const fs::path& p : s.app.poses) a.push_back(p.string());
      return a;
    };
    v.push_back(f);
  }
  v.push_back(text_flag(
      "model", "MODEL_DIR", kGeneral, "load a model folder (model.json + weights.pt, from `scr train` or the Studio)",
      +[](S& s) -> std::string& { return s.app.model_dir; }));
  {
    StudioFlag f{"device", "auto|cpu|cuda", kGeneral, "device for models"};
    f.set = [](S& s, const std::string& x) {
      if (x != "auto" && x != "cpu" && x != "cuda")
        throw UsageError("option --device: '" + x + "' is not one of auto, cpu, cuda");
      s.app.device = x;
    };
    f.get = [](const S& s) -> Json { return s.app.device; };
    v.push_back(f);
  }
  v.push_back(int_flag<int64_t>(
      "points", kGeneral, "point budget of the scene's cloud (--bench: 1000000)", 0, 50000000,
      +[](S& s) -> int64_t& { return s.app.browse.point_budget; }));
  v.back().set = [set = v.back().set](S& s, const std::string& x) {
    set(s, x);
    s.points_given = true;
  };
  v.push_back(path_flag(
      "export-ply", "DIR", kGeneral,
      "once the scene's cloud, the browsed frame and its prediction (with --model) are shown, press the 3D view's "
      "\"export PLY\" with DIR: DIR/<scene>-cloud.ply, <scene>-<seq>-<frame>-gt.ply, ...-predicted.ply (as `scr "
      "export cloud` writes them)",
      +[](S& s) -> fs::path& { return s.app.browse.export_ply; }));
}

// The training tab: start a run at once, its options and folder.
void add_training_flags(std::vector<StudioFlag>& v) {
  v.push_back(bool_flag(
      "train", kGeneral, "start training at once (options: the cpu preset, --train-config, --train-set, --train-steps)",
      +[](S& s) -> bool& { return s.app.training.start; }));
  v.push_back(path_flag(
      "train-config", "F", kGeneral, "training options JSON merged into the cpu preset (as `scr train --config`)",
      +[](S& s) -> fs::path& { return s.app.training.config; }));
  {
    StudioFlag f{"train-set", "KEY=VALUE", kGeneral,
                 "a training option over the preset and --train-config (a key of `scr train --print-config`, e.g. "
                 "batch_size=16, or its scr train flag)",
                 true};
    f.set = [](S& s, const std::string& x) {
      TrainOptions check = TrainOptions::preset_options("cpu");
      cli::apply_field_setting(train_option_fields(), x, check, "--train-set");  // a bad one is a usage error now
      s.app.training.settings.push_back(x);
    };
    f.get = [](const S& s) -> Json { return s.app.training.settings; };
    v.push_back(f);
  }
  v.push_back(int_flag<int>(
      "train-steps", kGeneral, "run length in steps (max_steps; as --train-set max_steps=N)", 1, 2000000000,
      +[](S& s) -> int& { return s.app.training.steps; }, 0));
  v.push_back(path_flag(
      "train-out", "DIR", kGeneral, "the run's model folder (default <cache>/studio/<scene>-model)",
      +[](S& s) -> fs::path& { return s.app.training.out; }));
  v.push_back(bool_flag(
      "train-force", kGeneral,
      "a new run may replace the model its folder holds (as `scr train --force`; the training tab's "
      "\"replace\")",
      +[](S& s) -> bool& { return s.app.training.force; }));
}

// The layout: the panel or tool shown first, the frame, where files go, the scale.
void add_layout_flags(std::vector<StudioFlag>& v) {
  {
    StudioFlag f{"panel", "NAME", kGeneral,
                 "what the window shows: all | scene | images | 3d | " + ui::tool_names(" | ") +
                     " (ransac, inspector, live: with the image panels and 3D view)"};
    f.set = [](S& s, const std::string& x) {
      const auto panel = ui::parse_panel(x);
      if (!panel)
        throw UsageError("option --panel: '" + x + "' is not one of all, scene, images, 3d, " + ui::tool_names(", "));
      s.app.panel = *panel;
    };
    f.get = [](const S& s) -> Json { return s.app.panel.name(); };
    v.push_back(f);
  }
  {
    StudioFlag f{"tool", "NAME", kGeneral, "the Tools tab shown first in the full layout: " + ui::tool_names(" | ")};
    f.set = [](S& s, const std::string& x) {
      const auto tool = ui::parse_tool(x);
      if (!tool) throw UsageError("option --tool: '" + x + "' is not one of " + ui::tool_names(", "));
      s.app.tool = *tool;
      s.tool_given = true;
    };
    f.get = [](const S& s) -> Json { return ui::tool_info(s.app.tool).name; };
    v.push_back(f);
  }
  v.push_back(text_flag(
      "frame", "ID", kGeneral, "browse this frame first (e.g. seq-02/frame-000003)",
      +[](S& s) -> std::string& { return s.app.browse.frame; }));
  v.push_back(path_flag(
      "output-dir", "DIR", kGeneral,
      "where Ctrl+S screenshots and the plots' saved PNG / CSV files go (default <cache>/studio/output)",
      +[](S& s) -> fs::path& { return s.app.output_dir; }));
  {
    StudioFlag f{"ui-scale", "auto|S", kGeneral,
                 "UI scale: font size 13 px x S and ImGui's sizes x S; auto = the monitor's content scale (its "
                 "DPI / 96, Xft.dpi on X11) [a number in [0.5, 4]]"};
    f.set = [](S& s, const std::string& x) {
      s.shell.ui_scale = x == "auto" ? 0.0f : static_cast<float>(parse_number("ui-scale", x, 0.5, 4));
    };
    f.get = [](const S& s) -> Json { return s.shell.ui_scale > 0 ? Json(s.shell.ui_scale) : Json("auto"); };
    v.push_back(f);
  }
}

// The augmentation lab.
void add_augment_flags(std::vector<StudioFlag>& v) {
  {
    StudioFlag f{"aug", "KEY=VALUE", kAugment,
                 "set a range / probability (keys of the \"augmentation\" object of a training config, e.g. "
                 "scale_min=0.9; a share p_2d / p_3d / p_original rescales the other two; the others start as the "
                 "training options' ranges: the cpu preset's or --train-config's)",
                 true};
    f.set = [](S& s, const std::string& x) {
      try {
        AugmentOptions check = TrainOptions::preset_options("cpu").augmentation;
        ui::set_augment_option(check, x);  // a bad key or value is a usage error now, not in the lab
      } catch (const Error& e) {
        throw UsageError(std::string("option --aug ") + e.what());
      }
      s.app.augment.settings.push_back(x);
    };
    f.get = [](const S& s) -> Json { return s.app.augment.settings; };
    v.push_back(f);
  }
  v.push_back(int_flag<uint64_t>(
      "aug-seed", kAugment, "the preview's seed (Shuffle draws a new one)", 0, 2000000000,
      +[](S& s) -> uint64_t& { return s.app.augment.seed; }));
  v.push_back(int_flag<int>(
      "aug-count", kAugment, "samples in the preview", 1, 16, +[](S& s) -> int& { return s.app.augment.count; }));
  v.push_back(choice_flag(
      "aug-mode", kAugment, "preview: mix (as training draws) | 2d | 3d", {"mix", "2d", "3d"},
      +[](S& s) -> int& { return s.app.augment.mode; }));
  v.push_back(bool_flag(
      "aug-mask", kAugment, "overlay the mask (pixels without a label) on the preview",
      +[](S& s) -> bool& { return s.app.augment.mask; }));
  v.push_back(bool_flag(
      "aug-use", kAugment, "put the lab's ranges into the training options at start (\"Use for training\")",
      +[](S& s) -> bool& { return s.app.augment.use; }));
  v.push_back(path_flag(
      "aug-save", "F", kAugment, "write the lab's ranges as a `scr train --config` file at start (\"Save\")",
      +[](S& s) -> fs::path& { return s.app.augment.save; }));
}

// The solver's tools: the RANSAC player, the inspector, live localisation.
void add_tool_flags(std::vector<StudioFlag>& v) {
  {
    std::string keys;
    for (const OptionField<SolverOptions>& sf : solver_fields())
      keys +=
          (keys.empty() ? "" : ", ") + std::string(sf.key) + (*sf.symbol ? std::string(" (") + sf.symbol + ")" : "");
    StudioFlag f{"solver", "KEY=VALUE", kTools, keys + ", seed (solver_fields(), engine/solver)", true};
    f.set = [](S& s, const std::string& x) {
      try {
        ui::set_solver_option(s.app.solver, s.app.solver_seed, x);
      } catch (const Error& e) {
        throw UsageError(std::string("option --solver ") + e.what());
      }
    };
    f.get = [](const S& s) -> Json {
      Json j = fields_to_json(solver_fields(), s.app.solver);
      j["seed"] = s.app.solver_seed;
      return j;
    };
    v.push_back(f);
  }
  {
    StudioFlag f{"oracle", "NOISE[,OUT]", kTools,
                 "use ground-truth coordinates with NOISE px of noise (in [0, 10000]) and the share OUT (in [0, 1]) of "
                 "outliers instead of the model (as `scr localize --oracle --noise-px NOISE --outliers OUT`)"};
    f.set = [](S& s, const std::string& x) {
      const size_t comma = x.find(',');
      s.app.source.oracle = true;
      s.app.source.noise_px = parse_number("oracle", x.substr(0, comma), 0, 1e4);
      if (comma != std::string::npos) s.app.source.outlier_ratio = parse_number("oracle", x.substr(comma + 1), 0, 1);
    };
    f.get = [](const S& s) -> Json {
      if (!s.app.source.oracle) return nullptr;
      return format_number(s.app.source.noise_px) + "," + format_number(s.app.source.outlier_ratio);
    };
    v.push_back(f);
  }
  v.push_back(int_flag<int>(
      "ransac-step", kTools,
      "the player's step shown: 0..K-1 the hypotheses, then the refinement steps, then the final "
      "pose",
      0, 2000000000, +[](S& s) -> int& { return s.app.ransac.step; }));
  v.push_back(bool_flag(
      "evaluate", kTools, "the inspector evaluates the test split at once (a screenshot waits for it)",
      +[](S& s) -> bool& { return s.app.inspector.evaluate; }));
  v.push_back(int_flag<int>(
      "inspect-row", kTools,
      "then sort worst first and open row N (0: the worst frame) in every panel (needs "
      "--evaluate)",
      0, 100000000, +[](S& s) -> int& { return s.app.inspector.row; }, -1));
  v.push_back(path_flag(
      "export-figures", "DIR", kTools,
      "then write Figure 3/4 as PNG to DIR (the files of `scr eval --report`; needs --evaluate)",
      +[](S& s) -> fs::path& { return s.app.inspector.export_figures; }));
  {
    StudioFlag f{"live", "fast|realtime", kTools,
                 "play the live localisation of a test sequence at once (a screenshot waits for its end and the frame "
                 "rate is printed on exit)"};
    f.set = [](S& s, const std::string& x) {
      if (x != "fast" && x != "realtime") throw UsageError("option --live: '" + x + "' is not one of fast, realtime");
      s.app.live.mode = x;
    };
    f.get = [](const S& s) -> Json { return s.app.live.mode.empty() ? Json(nullptr) : Json(s.app.live.mode); };
    v.push_back(f);
  }
  v.push_back(text_flag(
      "live-sequence", "NAME", kTools, "the test sequence to play (default the first)",
      +[](S& s) -> std::string& { return s.app.live.sequence; }));
}

// Runs without a user: screenshots, the benchmark, the window.
void add_run_flags(std::vector<StudioFlag>& v) {
  v.push_back(size_flag(
      "size", kRun,
      "window size, at least 320x240; default the primary monitor's work area (the whole screen "
      "under Xvfb)",
      320, 240, 16384, "work area", +[](S& s) -> int& { return s.shell.width; },
      +[](S& s) -> int& { return s.shell.height; }));
  v.push_back(text_flag(
      "screenshot", "F.png", kRun,
      "render at least --frames frames until everything asked for is shown (with --train: until the "
      "run ends), save the window as PNG, exit 0 (3: timed out waiting, the picture is still "
      "written)",
      +[](S& s) -> std::string& { return s.shell.screenshot; }));
  v.push_back(int_flag<int>(
      "frames", kRun, "frames before the screenshot (default 3)", 1, 1000000,
      +[](S& s) -> int& { return s.shell.frames; }, 0));
  v.push_back(text_flag(
      "state-json", "F", kRun, "on exit, write what the panels show as JSON (frame, tools, where overlays are drawn)",
      +[](S& s) -> std::string& { return s.state_json; }));
  {
    StudioFlag f{"timeout", "S", kRun, "screenshot: give up waiting after S seconds [an integer in [1, 86400]]"};
    f.set = [](S& s, const std::string& x) { s.shell.screenshot_timeout_s = parse_long("timeout", x, 1, 86400); };
    f.get = [](const S& s) -> Json { return static_cast<long>(s.shell.screenshot_timeout_s); };
    v.push_back(f);
  }
  {
    StudioFlag f{"input", "STEP", kRun,
                 std::string("test hook: scripted input, one step once the Studio has settled (through the "
                             "callbacks GLFW calls, or the widgets' own actions): ") +
                     input_step_help() + "; a step that cannot run is reported and the exit status is 4",
                 true};
    f.set = [](S& s, const std::string& x) {
      try {
        parse_input_step(x);
      } catch (const Error& e) {
        throw UsageError(std::string("option ") + e.what());
      }
      s.input.push_back(x);
    };
    f.get = [](const S& s) -> Json { return s.input; };
    v.push_back(f);
  }
  v.push_back(bool_flag(
      "bench", kRun,
      "measure GUI frame times (idle, orbit, training, training + orbit) and the time to the first "
      "full frame; prints a table and JSON",
      +[](S& s) -> bool& { return s.bench; }));
  v.push_back(int_flag<int>(
      "bench-frames", kRun, "frames per bench phase", 10, 100000, +[](S& s) -> int& { return s.bench_frames; }));
  v.push_back(text_flag(
      "bench-json", "F", kRun, "also write the bench's JSON to F", +[](S& s) -> std::string& { return s.bench_json; }));
  v.push_back(int_flag<int>(
      "max-fps", kRun, "frame-rate cap, 0 = none (screenshot runs: 30)", 0, 1000,
      +[](S& s) -> int& { return s.shell.max_fps; }));
  v.back().set = [set = v.back().set](S& s, const std::string& x) {
    set(s, x);
    s.fps_given = true;
  };
  v.push_back(int_flag<int>(
      "idle-fps", kRun, "frame rate after a second without input (bench: = --max-fps)", 0, 1000,
      +[](S& s) -> int& { return s.shell.idle_fps; }));
  v.back().set = [set = v.back().set](S& s, const std::string& x) {
    set(s, x);
    s.idle_given = true;
  };
  v.push_back(text_flag(
      "ini", "F", kRun, "ImGui layout file (default $XDG_CONFIG_HOME/scr/imgui.ini)",
      +[](S& s) -> std::string& { return s.shell.ini_file; }));
  v.push_back(bool_flag(
      "print-options", kRun, "print what the flags resolve to ({flag: value}, JSON) and exit without opening a window",
      +[](S& s) -> bool& { return s.print_options; }));
}

// The flags, section by section (the order of --help).
std::vector<StudioFlag> make_flags() {
  std::vector<StudioFlag> v;
  add_open_flags(v);
  add_training_flags(v);
  add_layout_flags(v);
  add_augment_flags(v);
  add_tool_flags(v);
  add_run_flags(v);
  return v;
}

}  // namespace

const std::vector<StudioFlag>& studio_flags() {
  static const std::vector<StudioFlag> flags = make_flags();
  return flags;
}

bool parse_studio_flags(int argc, char** argv, StudioSettings& s) {
  cli::Args args("",
                 "The desktop app over the engine: scene browser, coordinate images, 3D view, live training; the "
                 "augmentation lab, RANSAC player, failure inspector and live localisation.",
                 "scr-studio");
  const StudioSettings defaults;
  for (const StudioFlag& f : studio_flags()) {
    args.section(f.section);
    if (f.value_name.empty()) {
      args.flag(f.name, f.help);
    } else if (f.repeatable) {
      args.repeatable(f.name, f.value_name, f.help);
    } else {
      const Json d = f.get(defaults);
      args.option(f.name, f.value_name, f.help, d.is_null() ? "" : d.is_string() ? d.get<std::string>() : d.dump());
    }
  }
  if (!args.parse(argc - 1, argv + 1)) return false;
  if (!args.positionals().empty())
    throw UsageError("unexpected argument '" + args.positionals()[0] + "' (see scr-studio --help)");
  for (const StudioFlag& f : studio_flags()) {
    if (!args.has(f.name)) continue;
    for (const std::string& value : f.repeatable ? args.get_all(f.name) : std::vector<std::string>{args.get(f.name)})
      f.set(s, value);
  }

  // The rules that tie flags together.
  if (s.bench && !s.shell.screenshot.empty()) throw UsageError("--bench and --screenshot do not go together");
  if (s.bench && s.app.scene_dir.empty()) throw UsageError("--bench needs --scene");
  if (s.bench && !s.points_given) s.app.browse.point_budget = 1000000;
  if (s.bench) s.app.training.force = true;  // the bench trains into its --train-out again and again
  if ((s.app.inspector.row >= 0 || !s.app.inspector.export_figures.empty()) && !s.app.inspector.evaluate)
    throw UsageError("--inspect-row and --export-figures need --evaluate");
  if (!s.tool_given && s.app.panel.kind == ui::PanelChoice::Kind::kTool) s.app.tool = s.app.panel.tool;
  s.app.screenshot = !s.shell.screenshot.empty() || s.bench;
  // Screenshot runs leave the CPU to the work they wait for (training, loading).
  if (!s.shell.screenshot.empty() && !s.fps_given) s.shell.max_fps = 30;
  if (s.bench) {
    // Frame times are measured at the full rate (as while the user moves the mouse).
    if (!s.idle_given) s.shell.idle_fps = 0;
    s.shell.vsync = false;
    s.shell.remember_layout = false;
    s.shell.ignore_mouse = true;
  }
  return true;
}

Json settings_json(const StudioSettings& s) {
  Json j = Json::object();
  for (const StudioFlag& f : studio_flags()) j[f.name] = f.get(s);
  return j;
}

}  // namespace scr::studio
