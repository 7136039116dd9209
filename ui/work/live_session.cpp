#include "work/live_session.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "data/image_io.h"
#include "reloc/relocalizer.h"

namespace scr::ui {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

cv::Mat small_copy(const cv::Mat& color) {
  if (color.cols <= 160) return color.clone();
  cv::Mat out;
  cv::resize(color, out, cv::Size(160, std::max(1, color.rows * 160 / color.cols)), 0, 0, cv::INTER_AREA);
  return out;
}

}  // namespace

std::vector<FrameId> LiveSession::sequence_frames(const fs::path& scene_dir, const std::string& sequence,
                                                  const SceneOptions& options) {
  Scene s = Scene::open(scene_dir, options);
  std::vector<FrameId> out;
  for (const FrameId& id : s.frames(Split::kTest))
    if (id.sequence == sequence) out.push_back(id);
  if (out.empty()) throw Error("live: '" + sequence + "' is not a test sequence of " + scene_dir.string());
  return out;
}

LiveSession::LiveSession(LiveRequest request) : request_(std::move(request)) {
  Scene s = Scene::open(request_.scene_dir, request_.scene_options);
  const auto& test = s.frames(Split::kTest);
  for (size_t i = 0; i < test.size(); ++i)
    if (test[i].sequence == request_.sequence) {
      frames_.push_back(test[i]);
      split_index_.push_back(static_cast<int>(i));
    }
  if (frames_.empty()) throw Error("live: '" + request_.sequence + "' is not a test sequence of this scene");
  if (!request_.source.oracle && (!request_.model || request_.model->empty()))
    throw Error("live: no model loaded (load one, or choose ground truth as the source)");
  request_.solver.trace = false;
  request_.solver.check();
  next_ = std::clamp(request_.start, 0, frame_count() - 1);
}

LiveSession::~LiveSession() { stop(); }

void LiveSession::start() {
  job_.start([this](Job& job) { body(job); });
}

void LiveSession::pause() { job_.pause(); }

void LiveSession::resume() {
  ++pace_generation_;
  job_.resume();
}

void LiveSession::stop() {
  job_.request_stop();
  job_.join();
}

void LiveSession::seek(int position) {
  {
    std::lock_guard<std::mutex> lock(seek_mutex_);
    next_ = std::clamp(position, 0, frame_count() - 1);
    ++seek_generation_;
  }
  ++pace_generation_;
}

void LiveSession::body(Job& job) {
  const LiveRequest& r = request_;
  Scene native = Scene::open(r.scene_dir, r.scene_options);
  const OracleOptions oracle = oracle_options(r.source, r.solver, r.seed);
  if (r.source.oracle) oracle.check();
  const auto session_start = Clock::now();
  auto seconds = [&](Clock::time_point t) { return std::chrono::duration<double>(t - session_start).count(); };
  uint64_t pace_seen = pace_generation_.load() + 1;  // forces a pacing reset on the first frame
  Clock::time_point pace_t0;
  int pace_p0 = 0;
  const int n = frame_count();
  for (;;) {
    job.wait_while_paused();
    if (job.should_stop()) return;
    int pos = 0;
    uint64_t seek_seen = 0;
    {
      std::lock_guard<std::mutex> lock(seek_mutex_);
      pos = next_;
      seek_seen = seek_generation_;
    }
    if (pos >= n) return;
    if (pace_generation_.load() != pace_seen) {
      pace_seen = pace_generation_.load();
      pace_t0 = Clock::now();
      pace_p0 = pos;
    }
    if (r.realtime) {
      const double since = std::chrono::duration<double>(Clock::now() - pace_t0).count();
      const double due = (pos - pace_p0) / r.capture_hz;
      if (since < due) {
        std::this_thread::sleep_for(std::chrono::duration<double>(std::min(0.02, due - since)));
        continue;
      }
      // Late: a live camera would be at the frame due now; the ones in between are dropped.
      const int due_pos = pace_p0 + static_cast<int>(std::floor(since * r.capture_hz));
      if (due_pos > pos) {
        const int to = std::min(due_pos, n - 1);
        dropped_ += to - pos;
        pos = to;
      }
    }
    LiveFrame out;
    out.position = pos;
    out.split_index = split_index_[pos];
    out.id = frames_[pos];
    const auto t0 = Clock::now();
    out.started_s = seconds(t0);
    try {
      out.camera = native.full_camera(out.id);
      if (r.source.oracle) {
        Frame f = native.load(out.id);
        out.load_ms = ms_since(t0);
        out.color = small_copy(f.color);
        const SolverResult s =
            run_frame(frame_input(f, out.camera), r.source, {}, r.solver, oracle.grid, r.seed).solver;
        out.solver_ms = s.timings.total_ms;
        out.evaluation = evaluate_frame(out.id.name(), s.success, s.world_from_cam, f.world_from_cam, s.inlier_count,
                                        s.timings.total_ms, oracle.thresholds);
        out.evaluation.correspondences = s.usable_correspondences;
      } else {
        // What a live camera gives: the colour image (resized to the network's input as Scene::load does, so
        // the result is evaluate_model's) - no depth, no ground-truth coordinates; the pose file for the display.
        cv::Mat color = read_color_image(native.paths(out.id).color), input;
        const int w = r.model->config().input_width, h = r.model->config().input_height;
        if (color.cols != w || color.rows != h)
          cv::resize(color, input, cv::Size(w, h), 0, 0, cv::INTER_AREA);
        else
          input = color;
        const Rigid3 world_from_cam_gt = native.load_world_from_cam(out.id);
        out.load_ms = ms_since(t0);
        out.color = small_copy(input);
        LocalizeResult l =
            localize_image(*r.model, input, out.camera, r.solver, GridOptions{}, r.seed, frame_key(out.id));
        out.network_ms = l.network_ms;
        out.solver_ms = l.solver.timings.total_ms;
        out.evaluation = evaluate_frame(out.id.name(), l.solver.success, l.solver.world_from_cam, world_from_cam_gt,
                                        l.solver.inlier_count, l.solver.timings.total_ms + l.network_ms);
        out.evaluation.correspondences = l.solver.usable_correspondences;
      }
    } catch (const std::exception& e) {
      out.error = e.what();
      out.evaluation = evaluate_frame(out.id.name(), false, Rigid3(), Rigid3(), 0, 0);
    }
    out.finished_s = seconds(Clock::now());
    results_.push(std::move(out));
    // A seek while this frame ran wins over the next position.
    {
      std::lock_guard<std::mutex> lock(seek_mutex_);
      if (seek_generation_ == seek_seen) next_ = pos + 1;
    }
  }
}

LiveStats live_stats(const std::vector<std::optional<LiveFrame>>& results) {
  LiveStats s;
  std::vector<double> rot, trans;
  double first = INFINITY, last = -INFINITY, busy = 0;
  for (const auto& r : results) {
    if (!r) continue;
    ++s.frames;
    s.within += r->evaluation.within;
    s.solved += r->evaluation.success;
    rot.push_back(r->evaluation.rotation_deg);
    trans.push_back(r->evaluation.translation_m);
    s.mean_network_ms += r->network_ms;
    s.mean_solver_ms += r->solver_ms;
    s.mean_load_ms += r->load_ms;
    busy += r->finished_s - r->started_s;
    first = std::min(first, r->started_s);
    last = std::max(last, r->finished_s);
  }
  if (s.frames == 0) return s;
  s.mean_network_ms /= s.frames;
  s.mean_solver_ms /= s.frames;
  s.mean_load_ms /= s.frames;
  s.median_rotation_deg = median(rot);
  s.median_translation_m = median(trans);
  if (last > first) s.fps = s.frames / (last - first);
  if (busy > 0) s.pipeline_fps = s.frames / busy;
  int recent = 0;
  double recent_first = INFINITY;
  for (const auto& r : results)
    if (r && r->finished_s >= last - 2.0) {
      ++recent;
      recent_first = std::min(recent_first, r->started_s);
    }
  if (last > recent_first) s.recent_fps = recent / (last - recent_first);
  return s;
}

}  // namespace scr::ui
