// A scene in the 7-Scenes layout: <dir>/seq-XX/frame-NNNNNN.{color.png|color.jpg,depth.png,pose.txt},
// TrainSplit.txt / TestSplit.txt. Frame numbers need not start at 0. Real 7-Scenes scenes and the synthetic
// scenes of `scr synth` are read the same way; a scene folder is never written to.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "data/coordinate_cache.h"
#include "data/frame.h"
#include "data/scene_config.h"
#include "data/seven_scenes_files.h"

namespace scr {

enum class Split { kTrain, kTest };
std::string to_string(Split split);
Split split_from_string(const std::string& s);  // "train" | "test"; throws "unknown split"

struct SceneOptions {
  fs::path config_file;          // default: <scene>/scr_scene.json when present, else 7-Scenes defaults
  std::string registration;      // "" = the config's; "calibrated" | "none" overrides it
  int width = 0;                 // output resolution (colour, coordinates, camera); 0 = native
  int height = 0;                // must be set together with width
  bool use_cache = true;         // cache scene coordinates (see coordinate_cache.h)
  fs::path cache_dir;            // empty = default_cache_dir() ($XDG_CACHE_HOME/scr)
  bool skip_bad_frames = false;  // a frame that fails to load (or a missing sequence) is a warning, not an error
  PoseFileOptions pose;          // rotation tolerance of pose files

  void check() const;
};

class Scene {
 public:
  // Reads the config and both split files and lists the frames. Throws scr::Error naming the file.
  static Scene open(const fs::path& dir, const SceneOptions& options = {});

  const fs::path& dir() const { return dir_; }
  std::string name() const { return dir_.filename().string(); }
  const SceneConfig& config() const { return config_; }
  const SceneOptions& options() const { return options_; }
  // The frame camera at full resolution: the colour camera (kCalibrated) or the depth camera, to which the
  // colour image is registered (kNone). A frame may override it (see scene_config.h).
  const PinholeCamera& full_camera() const;
  // The same at the output resolution.
  PinholeCamera camera() const;
  const std::vector<FrameId>& frames(Split split) const { return split == Split::kTrain ? train_ : test_; }
  const std::vector<std::string>& sequences(Split split) const {
    return split == Split::kTrain ? train_seqs_ : test_seqs_;
  }
  // Where a frame's files are (they may not exist).
  struct FramePaths {
    fs::path color, depth, pose, intrinsics;
  };
  FramePaths paths(const FrameId& id) const;

  // The whole frame at the output resolution. Throws scr::Error naming the file and the problem.
  Frame load(const FrameId& id) const;
  // As load(), but with skip_bad_frames a failure is logged as a warning and nothing is returned.
  std::optional<Frame> load_or_skip(const FrameId& id) const;
  // Only the colour camera's pose (cheap), and only the raw depth image (CV_16UC1, depth camera).
  Rigid3 load_world_from_cam(const FrameId& id) const;
  cv::Mat load_depth(const FrameId& id) const;
  // full_camera() for this frame (its intrinsics file if present).
  PinholeCamera full_camera(const FrameId& id) const;

 private:
  Scene() = default;
  std::string cache_key(const FrameId& id, const PinholeCamera& out) const;
  fs::path dir_;
  SceneOptions options_;
  SceneConfig config_;
  std::string color_ext_;
  std::vector<FrameId> train_, test_;
  std::vector<std::string> train_seqs_, test_seqs_;
  CoordinateCache cache_;
};

}  // namespace scr
