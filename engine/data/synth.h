// The synthetic scene renderer: CPU ray casting of a few boxes with procedural, non-repeating textures and
// Lambert shading, written in the 7-Scenes layout (colour PNG, registered 16-bit depth in mm, camera-to-world
// poses, split files) plus scr_scene.json (registration "none", the renderer's intrinsics). Deterministic
// for a seed. Presets: "room" (a furnished room with a window to nowhere: depth beyond the window is 65535)
// and "stairs" (a stairwell whose steps are all identical: the repeated structure of 7-Scenes Stairs).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/fs.h"
#include "geometry/camera.h"
#include "geometry/rigid.h"

namespace scr {

struct SynthOptions {
  std::string preset = "room";  // "room" | "stairs"
  uint64_t seed = 1;            // geometry jitter, textures and camera paths all follow from it
  int width = 640;              // image size; intrinsics are 7-Scenes' colour camera scaled to it
  int height = 480;
  int train_sequences = 3;   // sequences seq-01 .. in TrainSplit.txt
  int train_frames = 200;    // frames per training sequence
  int test_sequences = 2;    // the following sequences, in TestSplit.txt (new paths, not copies)
  int test_frames = 100;     // frames per test sequence
  double max_range_m = 5.0;  // Kinect-like range: farther surfaces (and the void) give depth 65535
  int threads = 0;           // 0 = all hardware threads
  int png_level = -1;        // encode_png's level: -1 = its fast default; 0..9 = adaptive filters, smaller, slower

  void check() const;
};

// One rendered view. depth_mm is registered to colour (same camera), 65535 where there is no return.
struct SynthView {
  cv::Mat color;     // CV_8UC3 RGB
  cv::Mat depth_mm;  // CV_16UC1
  cv::Mat depth_m;   // CV_32FC1 exact ray depth along the optical axis, +inf where nothing is hit
};

class SynthWorld {
 public:
  // Throws scr::Error for an unknown preset.
  static SynthWorld make(const std::string& preset, uint64_t seed);
  ~SynthWorld();
  SynthWorld(SynthWorld&&) noexcept;
  SynthWorld& operator=(SynthWorld&&) noexcept;

  SynthView render(const PinholeCamera& camera, const Rigid3& world_from_cam, double max_range_m = 5.0) const;
  // A smooth hand-held-like path of n world_from_cam poses; `path_index` selects an independent path.
  std::vector<Rigid3> camera_path(int path_index, int n) const;
  const std::string& preset() const;

 private:
  struct Impl;
  explicit SynthWorld(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

struct SynthReport {
  int frames = 0;
  double seconds = 0;
};

// Renders the whole scene into out_dir (created; existing frames are overwritten). `progress(done, total)`
// is called from worker threads after each frame.
SynthReport render_synthetic_scene(const SynthOptions& options, const fs::path& out_dir,
                                   const std::function<void(int, int)>& progress = {});

}  // namespace scr
