// Live localisation: a test sequence played through the engine's per-frame pipeline (ui/work/live_session.h), as
// fast as possible or at the camera's rate, with both trajectories drawn in 3D as they grow.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "panels/live_panel.h"
#include "studio_tool.h"
#include "work/live_session.h"

namespace scr::studio {
namespace {

using Clock = std::chrono::steady_clock;

class LiveTool final : public StudioTool {
 public:
  explicit LiveTool(StudioContext& ctx) : StudioTool(ctx) {}
  ~LiveTool() override { shut_down(); }

  ui::Tool id() const override { return ui::Tool::kLive; }

  void start() override { state_.realtime = ctx_.options.live.mode == "realtime"; }

  void on_scene_opened() override {
    shut_down();
    session_.reset();
    results_.clear();
    frame_count_ = 0;
    state_ = {};
    state_.realtime = ctx_.options.live.mode == "realtime";
    tex_position_ = -1;
  }

  void update() override {
    drain();
    const LiveToolOptions& o = ctx_.options.live;
    if (!o.mode.empty() && !started_ && ctx_.scene && ctx_.source_ready()) {
      list_sequences();
      for (size_t i = 0; i < sequences_.size(); ++i)
        if (sequences_[i] == o.sequence) state_.sequence = static_cast<int>(i);
      play(0);
    }
  }

  void draw() override {
    list_sequences();
    const auto& test = ctx_.summary.test;
    ui::LiveView view;
    view.sequences = &sequences_;
    const int seq = std::clamp(state_.sequence, 0, std::max(0, static_cast<int>(test.size()) - 1));
    view.frame_count = session_ ? frame_count_ : test.empty() ? 0 : static_cast<int>(test[seq].frames.size());
    view.results = &results_;
    view.running = session_ && session_->running();
    view.paused = session_ && session_->paused();
    view.finished = session_ && session_->finished();
    view.can_start = ctx_.scene && !sequences_.empty() && ctx_.source_ready();
    view.hint = !ctx_.scene           ? "open a scene"
                : ctx_.source_ready() ? ""
                                      : "load a model, or choose ground truth as the source";
    view.error = error_;
    view.stats = ui::live_stats(results_);
    view.dropped = session_ ? session_->dropped() : 0;
    view.current = tex_.empty() ? nullptr : &tex_;
    const ui::LiveAction a = ui::draw_live_panel(view, state_, ctx_.source, ctx_.model != nullptr);
    if (a.sequence_changed) {
      results_.clear();
      frame_count_ = 0;
      state_.position = 0;
      if (session_) session_.reset();
      ctx_.host->refresh_lines();
    }
    if (a.play) play(session_ && session_->finished() ? 0 : state_.position);
    if (a.pause && session_) session_->pause();
    if (a.resume && session_) {
      session_->seek(state_.position);
      session_->resume();
    }
    if (a.stop && session_) session_->stop();
    if (a.scrub) scrub(*a.scrub, a.scrub_released);
  }

  bool animating() const override { return session_ && session_->running(); }

  bool ready() const override {
    if (!ctx_.scene || ctx_.options.live.mode.empty()) return true;
    if (!ctx_.source.oracle && ctx_.model_pending()) return false;
    return !ctx_.source_ready() || (started_ && !(session_ && !done_));
  }
  std::string waiting_for() const override { return session_ && session_->running() ? " live" : ""; }

  void add_lines(ui::LineSet& lines, float depth) const override {
    if (!shown() || results_.empty()) return;
    const int upto = std::clamp(state_.position, 0, static_cast<int>(results_.size()) - 1);
    std::vector<Eigen::Vector3f> truth, estimate;
    for (int p = 0; p <= upto; ++p) {
      const auto& r = results_[p];
      if (!r) continue;
      truth.push_back(r->evaluation.world_from_cam_gt.translation.cast<float>());
      if (r->evaluation.success) {
        estimate.push_back(r->evaluation.world_from_cam_est.translation.cast<float>());
      } else {
        ui::add_polyline(lines, estimate, rgb8(ui::kLiveEstimateRgb));  // a failure breaks the estimated path
        estimate.clear();
      }
    }
    ui::add_polyline(lines, truth, rgb8(ui::kLiveTruthRgb));
    ui::add_polyline(lines, estimate, rgb8(ui::kLiveEstimateRgb));
    if (const auto& r = results_[upto]) {
      ui::add_frustum(lines, r->evaluation.world_from_cam_gt, r->camera, depth, rgb8(ui::kLiveTruthRgb));
      if (r->evaluation.success)
        ui::add_frustum(lines, r->evaluation.world_from_cam_est, r->camera, depth, rgb8(ui::kLiveEstimateRgb));
    }
  }

  void write_state(Json& j) const override {
    Json l;
    const ui::LiveStats s = ui::live_stats(results_);
    l["started"] = started_;
    l["error"] = error_;
    l["sequence"] = session_ ? session_->request().sequence : "";
    l["realtime"] = state_.realtime;
    l["frames"] = frame_count_;
    l["done"] = s.frames;
    l["position"] = state_.position;
    l["fps"] = s.fps;
    l["pipeline_fps"] = s.pipeline_fps;
    l["within"] = s.within;
    l["dropped"] = session_ ? session_->dropped() : 0;
    l["load_ms"] = s.mean_load_ms;
    l["network_ms"] = s.mean_network_ms;
    l["solver_ms"] = s.mean_solver_ms;
    Json results = Json::array();
    for (const auto& r : results_) {
      if (!r) continue;
      results.push_back({{"position", r->position},
                         {"frame", r->id.name()},
                         {"success", r->evaluation.success},
                         {"rotation_deg", finite_or_null(r->evaluation.rotation_deg)},
                         {"translation_m", finite_or_null(r->evaluation.translation_m)},
                         {"inliers", r->evaluation.inliers}});
    }
    l["results"] = results;
    j["live"] = l;
  }

  std::string exit_report() const override {
    if (!started_) return "";
    const ui::LiveStats s = ui::live_stats(results_);
    char buf[600];
    std::snprintf(buf, sizeof buf,
                  "live: %d of %d frames of %s (%s, %s): %.2f fps (pipeline %.2f fps; per frame load %.1f ms, network "
                  "%.1f ms, solver %.1f ms); %d within 5 cm / 5 deg, median %.2f deg / %.1f cm; %d dropped%s%s\n",
                  s.frames, frame_count_, session_ ? session_->request().sequence.c_str() : "-",
                  ctx_.source.label().c_str(), state_.realtime ? "real time" : "as fast as possible", s.fps,
                  s.pipeline_fps, s.mean_load_ms, s.mean_network_ms, s.mean_solver_ms, s.within, s.median_rotation_deg,
                  s.median_translation_m * 100, session_ ? session_->dropped() : 0,
                  error_.empty() ? "" : "; error: ", error_.c_str());
    return buf;
  }

  void shut_down() override {
    if (session_) session_->stop();
  }

 private:
  void list_sequences() {
    sequences_.clear();
    for (const ui::SequenceFrames& q : ctx_.summary.test) sequences_.push_back(q.sequence);
  }

  void play(int start) {
    started_ = true;
    done_ = false;
    error_.clear();
    if (session_) session_->stop();
    session_.reset();
    try {
      if (!ctx_.scene) throw Error("open a scene first");
      if (sequences_.empty()) throw Error("the scene has no test sequence");
      ui::LiveRequest r;
      r.model = ctx_.model;
      r.scene_dir = ctx_.scene->dir();
      r.scene_options = ctx_.scene->options();
      r.source = ctx_.source;
      r.solver = ctx_.solver;
      r.seed = ctx_.solver_seed;
      r.sequence = sequences_[std::clamp(state_.sequence, 0, static_cast<int>(sequences_.size()) - 1)];
      r.realtime = state_.realtime;
      r.start = start;
      session_ = std::make_unique<ui::LiveSession>(r);
      frame_count_ = session_->frame_count();
      if (start == 0 || static_cast<int>(results_.size()) != frame_count_) results_.assign(frame_count_, std::nullopt);
      state_.position = start;
      session_->start();
    } catch (const std::exception& e) {
      error_ = e.what();
      session_.reset();
      done_ = true;
    }
  }

  void show_texture(int p) {
    if (p >= 0 && p < static_cast<int>(results_.size()) && results_[p] && !results_[p]->color.empty()) {
      tex_.upload(results_[p]->color);
      tex_position_ = p;
    }
  }

  void drain() {
    if (!session_) return;
    const bool was_running = session_->running();
    bool any = false;
    while (auto f = session_->poll()) {
      const int p = f->position;
      if (p < 0 || p >= static_cast<int>(results_.size())) continue;
      if (!session_->paused()) state_.position = p;
      results_[p] = std::move(*f);
      any = true;
    }
    if (!was_running && !session_->error().empty()) error_ = session_->error();
    const auto now = Clock::now();
    if (any && state_.position != tex_position_) show_texture(state_.position);
    // The 3D view follows at 10 Hz while playing, and once more when the run has ended.
    if ((any && now - lines_at_ > std::chrono::milliseconds(100)) || (!was_running && !done_)) {
      lines_at_ = now;
      if (shown()) ctx_.host->refresh_lines();
    }
    if (!was_running && !done_) {
      done_ = true;
      // The run ended: its last frame opens in every panel.
      const int p = state_.position;
      if (p >= 0 && p < static_cast<int>(session_->frames().size()) && results_[p])
        ctx_.host->browse_to(session_->frames()[p], true);
    }
  }

  void scrub(int p, bool released) {
    if (session_ && session_->running() && !session_->paused()) session_->seek(p);
    show_texture(p);
    ctx_.host->refresh_lines();
    // Paused (or stopped): the scrubbed frame opens in every panel.
    if (released && session_ && !(session_->running() && !session_->paused()) &&
        p < static_cast<int>(session_->frames().size()))
      ctx_.host->browse_to(session_->frames()[p], true);
  }

  ui::LivePanelState state_;
  std::unique_ptr<ui::LiveSession> session_;
  std::vector<std::optional<ui::LiveFrame>> results_;
  std::vector<std::string> sequences_;  // the scene's test sequences, for the panel's list
  int frame_count_ = 0;
  std::string error_;
  ui::GlTexture tex_;
  int tex_position_ = -1;
  bool started_ = false;
  bool done_ = false;  // the session ended and all its results were taken
  Clock::time_point lines_at_{};
};

}  // namespace

std::unique_ptr<StudioTool> make_live_tool(StudioContext& ctx) { return std::make_unique<LiveTool>(ctx); }

}  // namespace scr::studio
