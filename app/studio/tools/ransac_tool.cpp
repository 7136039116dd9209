// The RANSAC player: the browsed frame's solve with its trace (ui/work/tool_jobs.h runs it on a worker through
// the engine's per-frame pipeline), stepped through hypothesis by hypothesis, with their frustums in 3D.
#include <algorithm>
#include <cmath>

#include "panels/ransac_panel.h"
#include "studio_tool.h"
#include "vis/image_vis.h"
#include "work/latest_worker.h"
#include "work/tool_jobs.h"

namespace scr::studio {
namespace {

class RansacTool final : public StudioTool {
 public:
  explicit RansacTool(StudioContext& ctx)
      : StudioTool(ctx),
        worker_(
            [scenes = std::make_shared<ui::RansacScenes>()](const ui::RansacRequest& r, const std::function<bool()>&) {
              return ui::run_ransac_request(*scenes, r);
            }) {}

  ui::Tool id() const override { return ui::Tool::kRansac; }

  void start() override { state_.step = std::max(0, ctx_.options.ransac.step); }

  void on_scene_opened() override {
    run_.reset();
    dirty_ = true;
    floor_ = request_id_;  // results of earlier requests belong to the old scene
  }
  void on_frame_shown() override { dirty_ = true; }
  void on_model_loaded() override { dirty_ = true; }

  void update() override {
    uint64_t v = 0;
    if (worker_.version() != version_) {
      auto r = worker_.result(&v);
      version_ = v;
      if (r && r->request_id > floor_) {
        run_ = r;
        if (!r->color.empty()) tex_.upload(r->color);
        ctx_.host->refresh_lines();
      }
    }
    if (ctx_.source.label() != source_label_) dirty_ = true;  // changed in another tool's editor
    if (shown() && dirty_ && ctx_.scene && ctx_.requested_frame && ctx_.source_ready()) request();
  }

  void draw() override {
    ui::RansacPlayerView view;
    view.run = run_.get();
    view.color_tex = &tex_;
    view.busy = worker_.busy();
    view.has_model = ctx_.model != nullptr;
    view.dt_s = ctx_.dt_s;
    if (!ctx_.scene)
      view.hint = "Open a scene: the player runs the solver on the browsed frame.";
    else if (!ctx_.source_ready())
      view.hint = "Load a model (Training > Models, or --model), or choose ground truth as the source.";
    drawn_ = {};
    const ui::RansacPlayerAction a =
        ui::draw_ransac_player(view, state_, ctx_.source, ctx_.solver, ctx_.solver_seed, &drawn_);
    if (a.rerun) request();
    if (a.step_changed) ctx_.host->refresh_lines();
  }

  bool animating() const override { return state_.playing; }

  bool ready() const override {
    if (!ctx_.scene || !shown() || !ctx_.requested_frame) return true;
    if (!ctx_.source.oracle && ctx_.model_pending()) return false;
    return !ctx_.source_ready() || (!dirty_ && run_ && run_->request_id == request_id_);
  }
  std::string waiting_for() const override { return shown() && worker_.busy() ? " ransac" : ""; }

  void add_lines(ui::LineSet& lines, float depth) const override {
    if (!shown() || !run_ || !run_->error.empty()) return;
    const ui::RansacRun& run = *run_;
    const SolverTrace& t = run.result.trace;
    std::vector<int> order;
    for (size_t k = 0; k < t.hypotheses.size(); ++k)
      if (t.hypotheses[k].valid) order.push_back(static_cast<int>(k));
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return t.hypotheses[a].score > t.hypotheses[b].score; });
    order.resize(std::min<size_t>(order.size(), static_cast<size_t>(std::max(0, state_.frustums))));
    const float max_score = static_cast<float>(std::max(1, run.max_score));
    // Weaker hypotheses first, so the better ones are drawn over them.
    for (auto it = order.rbegin(); it != order.rend(); ++it) {
      const HypothesisTrace& h = t.hypotheses[*it];
      if (*it == t.winner) continue;
      const cv::Vec3b c = ui::heat_color(h.score / max_score);
      ui::add_frustum(lines, h.cam_from_world.inverse(), run.image_camera, 0.7f * depth, {c[0], c[1], c[2]});
    }
    const ui::PlayerStep s = ui::player_step(run, state_.step);
    if (s.kind == ui::PlayerStep::Kind::kHypothesis && t.hypotheses[s.index].valid && s.index != t.winner)
      ui::add_frustum(lines, t.hypotheses[s.index].cam_from_world.inverse(), run.image_camera, 0.8f * depth,
                      {255, 255, 255});
    if (s.kind == ui::PlayerStep::Kind::kRefinement)
      ui::add_frustum(lines, t.refinement[s.index].cam_from_world.inverse(), run.image_camera, depth, {255, 255, 255});
    if (t.winner >= 0)
      ui::add_frustum(lines, t.hypotheses[t.winner].cam_from_world.inverse(), run.image_camera, depth,
                      rgb8(ui::kWinnerRgb));
    if (run.result.success && s.kind == ui::PlayerStep::Kind::kFinal)
      ui::add_frustum(lines, run.result.world_from_cam, run.image_camera, depth, {255, 60, 60});
    ui::add_frustum(lines, run.world_from_cam_gt, run.image_camera, depth, {60, 235, 90});
  }

  void write_state(Json& j) const override {
    if (!run_) return;
    const ui::RansacRun& run = *run_;
    Json r;
    r["frame"] = run.id.name();
    r["index"] = run.index;
    r["source"] = run.source_label;
    r["seed"] = run.seed;
    r["error"] = run.error;
    r["solver"] = fields_to_json(solver_fields(), run.solver);  // every field of solver_fields(), by its key
    r["step"] = state_.step;
    r["steps"] = run.error.empty() ? ui::player_step_count(run) : 0;
    if (run.error.empty()) {
      const ui::PlayerStep s = ui::player_step(run, state_.step);
      r["kind"] = s.kind == ui::PlayerStep::Kind::kHypothesis   ? "hypothesis"
                  : s.kind == ui::PlayerStep::Kind::kRefinement ? "refinement"
                                                                : "final";
      r["step_index"] = s.index;
      const SolverTrace& t = run.result.trace;
      r["winner"] = t.winner;
      r["success"] = run.result.success;
      r["final_inliers"] = run.result.inlier_count;
      Json scores = Json::array();
      for (const HypothesisTrace& h : t.hypotheses) scores.push_back(h.score);
      r["scores"] = scores;
      if (s.kind == ui::PlayerStep::Kind::kHypothesis) {
        const HypothesisTrace& h = t.hypotheses[s.index];
        r["score"] = h.score;
        r["valid"] = h.valid;
        Json sample = Json::array(), pixels = Json::array();
        for (int i : h.sample) {
          sample.push_back(i);
          if (i >= 0) pixels.push_back({run.correspondences[i].pixel.x(), run.correspondences[i].pixel.y()});
        }
        r["sample"] = sample;
        r["sample_pixels"] = pixels;
      }
      Json screen = Json::array();
      for (const auto& p : drawn_.sample_screen) screen.push_back({p[0], p[1]});
      r["sample_screen"] = screen;
      r["image_rect"] = rect_json(drawn_.image);
      r["scale"] = drawn_.scale;
      r["inliers_drawn"] = drawn_.inliers_drawn;
      r["outliers_drawn"] = drawn_.outliers_drawn;
      r["final_rotation_deg"] = finite_or_null(run.final_error.rotation_deg);
      r["final_translation_m"] = finite_or_null(run.final_error.translation_m);
    }
    j["ransac"] = r;
  }

 private:
  void request() {
    dirty_ = false;
    if (!ctx_.scene || !ctx_.requested_frame || !ctx_.source_ready()) return;
    ui::RansacRequest r;
    r.model = ctx_.model;
    r.scene_dir = ctx_.scene->dir();
    r.scene_options = ctx_.scene->options();
    r.id = *ctx_.requested_frame;
    r.source = ctx_.source;
    r.solver = ctx_.solver;
    r.seed = ctx_.solver_seed;
    r.request_id = ++request_id_;
    source_label_ = ctx_.source.label();
    worker_.request(std::move(r));
  }

  ui::RansacPlayerState state_;
  ui::LatestWorker<ui::RansacRequest, ui::RansacRun> worker_;
  uint64_t version_ = 0, request_id_ = 0, floor_ = 0;  // results up to floor_ belong to a closed scene
  bool dirty_ = true;
  std::shared_ptr<const ui::RansacRun> run_;
  std::string source_label_;  // the source of the last request
  ui::GlTexture tex_;
  ui::RansacDrawn drawn_;
};

}  // namespace

std::unique_ptr<StudioTool> make_ransac_tool(StudioContext& ctx) { return std::make_unique<RansacTool>(ctx); }

}  // namespace scr::studio
