// scr bench data: scene-coordinate throughput (cold and cached), the cross-frame consistency of the
// ground-truth coordinates for both registration modes, and the PNG writer's size and time on one frame.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>

#include "cli.h"
#include "core/json_io.h"
#include "core/log.h"
#include "data/consistency.h"
#include "data/frame_store.h"
#include "data/image_io.h"
#include "data/scene.h"
#include "data/synth.h"

namespace scr::cli {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Throughput: cold = no cache (decode colour + depth + pose, register); fill = cold plus writing the cache
// (`cached`'s, in cache_dir); cached = colour + pose decode, coordinates from the cache. Then the cache's
// entries and the training frames' two sources. The JSON's throughput, cache and frame_store.
Json bench_throughput(const Scene& cold, const Scene& cached, const fs::path& cache_dir, int n) {
  const auto& frames = cold.frames(Split::kTrain);
  n = std::min<int>(n, static_cast<int>(frames.size()));
  auto run = [&](const Scene& s) {
    auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < n; ++i) s.load(frames[i]);
    return n / seconds_since(t0);
  };
  double fps_cold = run(cold), fps_fill = run(cached), fps_cached = run(cached);
  // The cache's entries (compact: 3 bytes a pixel and the key) and the training frames' two sources
  // (data/frame_store.h): kept in memory (expand only) and read again (colour decode plus a cache entry).
  int64_t entry_bytes = 0, entries = 0;
  for (const auto& e : fs::recursive_directory_iterator(cache_dir))
    if (e.is_regular_file()) entry_bytes += static_cast<int64_t>(e.file_size()), ++entries;
  const std::vector<FrameId> first(frames.begin(), frames.begin() + n);
  const FrameStore kept(cached, first, int64_t{1} << 40), unkept(cached, first, 0);
  auto run_store = [&](const FrameStore& store) {
    auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < n; ++i) store.frame(i);
    return n / seconds_since(t0);
  };
  const double fps_memory = run_store(kept), fps_reread = run_store(unkept);
  PinholeCamera cam = cold.camera();
  const double entry_mb = entries ? entry_bytes / double(entries) / (1 << 20) : 0;
  const double frame_mb = kept.bytes_per_frame() / double(1 << 20);
  std::printf("scene-coordinate throughput, %dx%d, %d frames, one thread:\n", cam.width, cam.height, n);
  std::printf(
      "  cold (no cache)        %7.1f frames/s\n  cold + cache write     %7.1f frames/s\n  cached                 "
      "%7.1f frames/s\n",
      fps_cold, fps_fill, fps_cached);
  std::printf("coordinate cache: %.3f MB an entry (%lld entries)\n", entry_mb, static_cast<long long>(entries));
  std::printf("training frames (FrameStore), %.3f MB a frame in memory:\n", frame_mb);
  std::printf("  kept in memory         %7.1f frames/s\n  read again (cache)     %7.1f frames/s\n", fps_memory,
              fps_reread);
  Json out;
  out["throughput"] = {{"width", cam.width},   {"height", cam.height},      {"frames", n},
                       {"cold_fps", fps_cold}, {"cold_fill_fps", fps_fill}, {"cached_fps", fps_cached}};
  out["cache"] = {{"entry_bytes", entries ? entry_bytes / entries : 0}, {"entries", entries}};
  out["frame_store"] = {
      {"bytes_per_frame", kept.bytes_per_frame()}, {"memory_fps", fps_memory}, {"read_again_fps", fps_reread}};
  return out;
}

// Cross-frame consistency for both registration modes, at each gap of `gaps_text` ("3,10,20,39"): the rows.
Json bench_consistency(const fs::path& scene_dir, const std::string& config, const std::string& gaps_text) {
  std::vector<int> gaps;
  {
    const std::string& g = gaps_text;
    size_t pos = 0;
    while (pos < g.size()) {
      size_t comma = g.find(',', pos);
      gaps.push_back(std::stoi(g.substr(pos, comma - pos)));
      pos = comma == std::string::npos ? g.size() : comma + 1;
    }
  }
  std::printf("\ncross-frame consistency (frame A's coordinates projected into frame B):\n");
  std::printf("  %-12s %-28s %-28s %14s %12s %9s\n", "registration", "A", "B", "median 3D cm", "grey |diff|", "pixels");
  Json rows = Json::array();
  for (const char* mode : {"calibrated", "none"}) {
    SceneOptions mo;
    mo.registration = mode;
    mo.config_file = config;
    mo.use_cache = false;
    Scene s = Scene::open(scene_dir, mo);
    const auto& f = s.frames(Split::kTrain);
    for (int gap : gaps) {
      if (gap >= static_cast<int>(f.size())) continue;
      Frame a = s.load(f[0]), b = s.load(f[gap]);
      CrossFrameStats st = cross_frame_consistency(a, b);
      std::printf("  %-12s %-28s %-28s %14.2f %12.1f %9d\n", mode, a.id.name().c_str(), b.id.name().c_str(),
                  100 * st.median_3d_m, st.mean_abs_grey, st.pixels);
      rows.push_back({{"registration", mode},
                      {"a", a.id.name()},
                      {"b", b.id.name()},
                      {"median_3d_m", st.median_3d_m},
                      {"mean_abs_grey", st.mean_abs_grey},
                      {"pixels", st.pixels}});
    }
  }
  return rows;
}

// The PNG writer (encode_png) on one frame's colour and 16-bit depth files as read from disk: bytes, median
// time and whether the file decodes back to the same pixels, at the levels the project writes with
// (-1: the default, cv::imwrite's; 1: scr synth's scenes; 6: screenshots) and at 9. The rows.
Json bench_png(const Scene& scene, const FrameId& png_id, int repeats) {
  const Scene::FramePaths png_paths = scene.paths(png_id);
  std::printf("\nPNG writer (encode_png), %s, median of %d:\n", png_id.name().c_str(), repeats);
  std::printf("  %-6s %5s %12s %10s %7s\n", "image", "level", "bytes", "ms", "exact");
  Json png_rows = Json::array();
  for (const char* kind : {"color", "depth"}) {
    const bool is_color = std::string(kind) == "color";
    const cv::Mat image = is_color ? read_color_image(png_paths.color) : read_depth_image(png_paths.depth);
    for (int level : {-1, 1, 6, 9}) {
      std::vector<double> ms;
      std::vector<uint8_t> png;
      for (int r = 0; r < repeats; ++r) {
        auto t0 = std::chrono::steady_clock::now();
        png = encode_png(image, level);
        ms.push_back(1000 * seconds_since(t0));
      }
      std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
      const cv::Mat back = is_color ? decode_color_image(png.data(), png.size(), kind)
                                    : decode_depth_image(png.data(), png.size(), kind);
      const bool exact = back.size() == image.size() && cv::norm(back, image, cv::NORM_INF) == 0;
      std::printf("  %-6s %5d %12zu %10.1f %7s\n", kind, level, png.size(), ms[ms.size() / 2], exact ? "yes" : "NO");
      png_rows.push_back({{"image", kind},
                          {"frame", png_id.name()},
                          {"level", level},
                          {"bytes", png.size()},
                          {"median_ms", ms[ms.size() / 2]},
                          {"exact", exact}});
    }
  }
  return png_rows;
}

int cmd_bench_data(int argc, char** argv) {
  Args args("bench data",
            "Scene-coordinate throughput (frames/s, cold and cached), the coordinate cache's bytes an entry, the "
            "training frames' rate from memory and read again, and cross-frame consistency of the ground truth.");
  args.option("scene", "DIR", "scene to measure (default: a 640x480 synthetic room rendered into a temporary folder)")
      .option("frames", "N", "frames to load for the throughput figures", "40")
      .option("gaps", "LIST", "frame gaps of the consistency pairs (comma-separated)", "3,10,20,39")
      .option("config", "FILE", "scene config JSON (e.g. another depth-to-colour extrinsic)")
      .option("json", "FILE", "write the figures as JSON")
      .option("resolution", "WxH", "resolution of the throughput figures (default native)")
      .option("png-frame", "ID",
              "frame whose colour and depth files the PNG writer encodes (default: the first "
              "training frame)")
      .option("png-repeats", "N", "encodings per image and level (the median time is printed)", "10");
  if (!args.parse(argc, argv)) return 0;
  fs::path scene_dir = args.get("scene");
  fs::path tmp = fs::temp_directory_path() / ("scr-bench-data-" + std::to_string(::getpid()));
  if (scene_dir.empty()) {
    SynthOptions o;
    o.train_sequences = 1;
    o.train_frames = 40;
    o.test_sequences = 1;
    o.test_frames = 1;
    render_synthetic_scene(o, tmp);
    scene_dir = tmp;
  }
  Json out;
  out["scene"] = scene_dir.string();
  int n = args.get_int("frames");

  SceneOptions so;
  so.config_file = args.get("config");
  if (!args.get("resolution").empty()) std::tie(so.width, so.height) = args.get_size("resolution");
  so.cache_dir = tmp / "cache";
  so.use_cache = false;
  Scene cold = Scene::open(scene_dir, so);
  so.use_cache = true;
  Scene cached = Scene::open(scene_dir, so);
  out.update(bench_throughput(cold, cached, so.cache_dir, n));
  out["consistency"] = bench_consistency(scene_dir, args.get("config"), args.get("gaps"));
  const auto& frames = cold.frames(Split::kTrain);
  const FrameId png_id = args.get("png-frame").empty() ? frames.front() : FrameId::parse(args.get("png-frame"));
  out["png"] = bench_png(cold, png_id, std::max(1, args.get_int("png-repeats")));
  std::error_code ec;
  fs::remove_all(tmp, ec);
  if (!args.get("json").empty()) save_json_file(args.get("json"), out);
  return 0;
}

Command reg("bench data", "scene-coordinate throughput and cross-frame consistency of the ground truth",
            cmd_bench_data);

}  // namespace
}  // namespace scr::cli
