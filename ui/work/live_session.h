// Live localisation for the Studio: a worker (engine Job) plays one test sequence frame by frame - per frame the
// colour image read and resized to the network's input, network + solver (or the oracle's ground truth with
// noise, which needs the depth too) - as fast as it can or at the capture rate (30 Hz,
// dropping the frames it cannot keep up with, as a live camera would), and hands each frame's result to the GUI
// as plain data through a queue. Pause, resume, seek (scrub) and stop come from the GUI thread. A frame's
// result is the one `scr eval` / `scr localize --oracle` computes for it (same loading, seeds, solver).
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/job.h"
#include "core/queue.h"
#include "data/scene.h"
#include "eval/pose_metrics.h"
#include "net/model.h"
#include "vis/ransac_trace.h"

namespace scr::ui {

struct LiveRequest {
  std::shared_ptr<const Model> model;  // model source
  fs::path scene_dir;
  SceneOptions scene_options;  // as the Studio opened the scene (its pose files)
  CoordinateSource source;
  SolverOptions solver;
  uint64_t seed = 1;
  std::string sequence;      // the test sequence to play, e.g. "seq-03"
  bool realtime = false;     // false: as fast as possible; true: at capture_hz, dropping late frames
  double capture_hz = 30.0;  // the Kinect's 30 Hz (7-Scenes)
  int start = 0;             // first position in the sequence
};

struct LiveFrame {
  int position = 0;     // in the sequence
  int split_index = 0;  // in the test split (for display; the seeds follow from the frame: frame_seeds)
  FrameId id;
  FrameEvaluation evaluation;  // success, errors, within, inliers, time; both poses
  PinholeCamera camera;        // the full-resolution camera the pose refers to
  double load_ms = 0, network_ms = 0, solver_ms = 0;
  double started_s = 0, finished_s = 0;  // since the session started
  cv::Mat color;                         // CV_8UC3, at most 160 px wide (the panel's picture)
  std::string error;                     // the frame could not be read
};

class LiveSession {
 public:
  explicit LiveSession(LiveRequest request);
  ~LiveSession();
  LiveSession(const LiveSession&) = delete;
  LiveSession& operator=(const LiveSession&) = delete;

  // Lists the sequence's frames (throws scr::Error for an unknown sequence or a scene that cannot be opened).
  static std::vector<FrameId> sequence_frames(const fs::path& scene_dir, const std::string& sequence,
                                              const SceneOptions& options = {});

  void start();
  void pause();
  void resume();
  void stop();
  // The next frame localised is `position` (the pacing restarts there).
  void seek(int position);
  bool running() const { return job_.running(); }
  bool paused() const { return job_.state() == Job::State::kPaused; }
  bool finished() const { return job_.state() == Job::State::kFinished; }
  std::string error() const { return job_.error(); }
  int frame_count() const { return static_cast<int>(frames_.size()); }
  const std::vector<FrameId>& frames() const { return frames_; }
  const LiveRequest& request() const { return request_; }
  int dropped() const { return dropped_.load(); }

  std::optional<LiveFrame> poll() { return results_.try_pop(); }

 private:
  void body(Job& job);

  LiveRequest request_;
  std::vector<FrameId> frames_;
  std::vector<int> split_index_;
  std::mutex seek_mutex_;
  int next_ = 0;                  // guarded by seek_mutex_
  uint64_t seek_generation_ = 0;  // guarded by seek_mutex_
  std::atomic<uint64_t> pace_generation_{0};
  std::atomic<int> dropped_{0};
  ThreadSafeQueue<LiveFrame> results_;
  Job job_;  // last: stopped and joined first
};

// Running figures over the frames localised so far (the GUI's read-out and the --state-json record).
struct LiveStats {
  int frames = 0;  // localised
  int within = 0;  // within 5 cm / 5 degrees
  int solved = 0;
  double median_rotation_deg = 0, median_translation_m = 0;  // failures count as +inf
  double fps = 0;           // frames per second over the run (first start to last finish, pauses included)
  double recent_fps = 0;    // over the last 2 seconds of the run
  double pipeline_fps = 0;  // frames / the time spent localising them (load + network + solver)
  double mean_network_ms = 0, mean_solver_ms = 0, mean_load_ms = 0;
};
LiveStats live_stats(const std::vector<std::optional<LiveFrame>>& results);

}  // namespace scr::ui
