// A scene: the frames of a dataset folder in one of the layouts of scene_layout.h (7-Scenes and the synthetic
// scenes of `scr synth`, 12-Scenes, TUM RGB-D), split into training and test frames, with its cameras and its
// ground-truth poses: the dataset's own, or those of pose files (the pseudo ground truth of Brachmann et al.,
// ICCV 2021: SceneOptions::pose_files, `--poses`). Frame numbers need not start at 0. A scene folder is never
// written to.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "data/compact_coords.h"
#include "data/coordinate_cache.h"
#include "data/frame.h"
#include "data/pose_list.h"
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
  // Pose lists (data/pose_list.h: "image qw qx qy qz tx ty tz [f]", world-to-camera, the colour camera) that
  // replace the dataset's poses for training and evaluation; empty = the scene config's "poses", else the
  // dataset's own. An f column replaces the frame's focal length (fx = fy = f). Frames the files do not name are
  // left out of the splits (a warning counts them). See GroundTruth.
  std::vector<fs::path> pose_files;

  void check() const;
};

// Which poses a scene's frames carry.
struct GroundTruth {
  std::vector<fs::path> pose_files;  // empty: the layout's own poses
  std::string own_poses;             // what the layout's own poses are
  int frames_left_out = 0;           // frames of the splits no pose file names (left out of the splits)
  bool focal_from_files = false;     // a pose file gave f: it is the frame's focal length
  // "the dataset's pose files (...)" or "pose file /x/sfm.txt (the colour camera's world-to-camera; its f is the
  // focal length)".
  std::string label() const;
  // {"source": "dataset" | "pose_files", "description": label(), "files": [...], "frames_left_out": N}
  Json to_json() const;
};

class Scene {
 public:
  // Finds the layout, reads the config (the layout's cameras, then scr_scene.json or options.config_file over
  // them), lists the frames and reads the pose files. Throws scr::Error naming the file (a folder of no known
  // layout: naming what was looked for).
  static Scene open(const fs::path& dir, const SceneOptions& options = {});

  const fs::path& dir() const { return dir_; }
  std::string name() const { return dir_.filename().string(); }
  const std::string& layout() const { return layout_; }  // "7-Scenes", "12-Scenes", "TUM RGB-D"
  const SceneConfig& config() const { return config_; }
  const SceneOptions& options() const { return options_; }
  const GroundTruth& ground_truth() const { return ground_truth_; }
  // The frame camera at full resolution: the colour camera (kCalibrated) or the depth camera, to which the
  // colour image is registered (kNone). A frame may override it (see scene_config.h).
  const PinholeCamera& full_camera() const;
  // The same at the output resolution.
  PinholeCamera camera() const;
  const std::vector<FrameId>& frames(Split split) const { return split == Split::kTrain ? train_ : test_; }
  const std::vector<std::string>& sequences(Split split) const {
    return split == Split::kTrain ? train_seqs_ : test_seqs_;
  }
  // Where a frame's files are (they may not exist). `pose` is empty where the pose is not a file of its own
  // (TUM's groundtruth.txt, a pose file); `intrinsics` empty where the layout has none. A frame outside the
  // splits has paths where the layout names files by the frame (7-Scenes, 12-Scenes); elsewhere it is an error.
  struct FramePaths {
    fs::path color, depth, pose, intrinsics;
  };
  FramePaths paths(const FrameId& id) const;
  // The colour image's path relative to the scene folder, '/'-separated ("seq-01/frame-000150.color.png",
  // "rgb/1305031102.175304.png"): the image name of pose files (pose_list.h) and of scr eval's poses.txt.
  std::string image_name(const FrameId& id) const;

  // The whole frame at the output resolution. Throws scr::Error naming the file and the problem. Its coordinates
  // are those of load_compact (compact_coords.h: 1/4 mm of depth, 1/14 px), cached or not.
  Frame load(const FrameId& id) const;
  // The same in the compact form training holds in memory (expand() gives load()'s frame).
  CompactFrame load_compact(const FrameId& id) const;
  // As load() and load_compact(), but with skip_bad_frames a failure is logged as a warning and nothing is
  // returned.
  std::optional<Frame> load_or_skip(const FrameId& id) const;
  std::optional<CompactFrame> load_compact_or_skip(const FrameId& id) const;
  // Only the colour camera's pose (cheap), and only the raw depth image (CV_16UC1, depth camera).
  Rigid3 load_world_from_cam(const FrameId& id) const;
  cv::Mat load_depth(const FrameId& id) const;
  // full_camera() for this frame: its intrinsics file if present, then a pose file's f as fx = fy.
  PinholeCamera full_camera(const FrameId& id) const;

 private:
  Scene() = default;
  struct FrameRecord {
    FramePaths paths;
    std::optional<Rigid3> world_from_color;  // inline: a layout's (TUM) or a pose file's
    double focal_px = 0;                     // a pose file's f (0: none)
  };
  FrameRecord record(const FrameId& id) const;
  void apply_pose_files(const std::vector<fs::path>& files);
  std::string cache_key(const FrameId& id, const FrameRecord& r, const PinholeCamera& out) const;
  fs::path dir_;
  SceneOptions options_;
  SceneConfig config_;
  std::string layout_;
  GroundTruth ground_truth_;
  std::map<FrameId, FrameRecord> records_;               // the frames of both splits
  std::function<FrameRecord(const FrameId&)> unlisted_;  // others, where the layout names files by the frame
  std::map<std::string, PoseListEntry> pose_overrides_;  // pose files' entries by pose_list_key
  std::string cache_tag_;                                // "" or "-gt<hash of the pose files>"
  std::vector<FrameId> train_, test_;
  std::vector<std::string> train_seqs_, test_seqs_;
  CoordinateCache cache_;
};

}  // namespace scr
