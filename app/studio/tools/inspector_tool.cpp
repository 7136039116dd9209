// The failure inspector: the test split evaluated on a worker (the engine's evaluate_model, through
// ui/work/tool_jobs.h), a table sortable worst first whose rows open their frame, Figures 3 and 4, their export.
#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "core/error.h"
#include "data/coordinate_cache.h"
#include "panels/inspector_panel.h"
#include "studio_tool.h"
#include "vis/inspector_table.h"
#include "work/latest_worker.h"
#include "work/tool_jobs.h"

namespace scr::studio {
namespace {

class InspectorTool final : public StudioTool {
 public:
  explicit InspectorTool(StudioContext& ctx)
      : StudioTool(ctx), worker_([](const ui::EvaluationRequest& r, const std::function<bool()>& cancelled) {
          return ui::run_evaluation(r, cancelled);
        }) {}

  ui::Tool id() const override { return ui::Tool::kInspector; }

  void start() override {
    const fs::path& e = ctx_.options.inspector.export_figures;
    const fs::path figures = e.empty() ? default_cache_dir() / "studio" / "figures" : e;
    std::snprintf(state_.export_dir, sizeof state_.export_dir, "%s", figures.c_str());
  }

  void on_scene_opened() override {
    floor_ = request_id_;  // results of earlier requests belong to the old scene
    run_.reset();
    rows_.clear();
    state_.selected.clear();
    state_.sort_note = "test-split order";
  }

  void update() override {
    uint64_t v = 0;
    if (worker_.version() != version_) {
      auto e = worker_.result(&v);
      version_ = v;
      if (e && e->request_id > floor_) take(e);
    }
    if (ctx_.options.inspector.evaluate && !started_ && ctx_.scene && ctx_.source_ready()) evaluate();
  }

  void draw() override {
    ui::InspectorView view;
    view.rows = &rows_;
    view.run = run_.get();
    view.busy = worker_.busy();
    if (progress_) {
      view.done = progress_->done;
      view.total = progress_->total;
    }
    view.has_scene = ctx_.scene.has_value();
    view.has_model = ctx_.model != nullptr;
    view.figure_translation = &fig_translation_;
    view.figure_rotation = &fig_rotation_;
    view.figure_coordinates = &fig_coordinates_;
    view.notice = notice_;
    drawn_ = {};
    const ui::InspectorAction a = ui::draw_inspector(view, state_, ctx_.source, &drawn_);
    // The figures are plots drawn at the size they are shown (their text then reads 1:1), again when it changes.
    const int w = static_cast<int>(drawn_.figure_width);
    if (run_ && w >= 120 && std::abs(w - figures_width_) > 16) upload_figures(w);
    if (a.evaluate) evaluate();
    if (a.cancel) {
      ui::EvaluationRequest c;
      c.cancel = true;
      c.request_id = ++request_id_;
      worker_.request(std::move(c));
    }
    if (a.worst_first) sort_worst_first();
    if (a.open_row) open_row(*a.open_row);
    if (a.export_dir && run_) {
      try {
        std::vector<fs::path> files = ui::export_figures(*a.export_dir, *run_);
        notice_ = "wrote " + std::to_string(files.size()) + " PNG files to " + *a.export_dir;
        ctx_.notify(notice_, false);
      } catch (const std::exception& e) {
        notice_ = std::string("export: ") + e.what();
        ctx_.notify(notice_, true);
      }
    }
  }

  bool ready() const override {
    const InspectorToolOptions& o = ctx_.options.inspector;
    if (!ctx_.scene || !o.evaluate) return true;
    if (!ctx_.source.oracle && ctx_.model_pending()) return false;
    if (ctx_.source_ready() && (!started_ || !run_ || run_->request_id != request_id_)) return false;
    if (o.row >= 0 && run_ && !inspect_row_done_) return false;
    if (!o.export_figures.empty() && run_ && run_->error.empty() && !export_done_) return false;
    return true;
  }
  std::string waiting_for() const override { return worker_.busy() ? " evaluation" : ""; }

  void add_lines(ui::LineSet& lines, float depth) const override {
    if (!shown() || state_.selected.empty() || !ctx_.scene) return;
    for (const ui::InspectorRow& r : rows_)
      if (r.id.name() == state_.selected && r.success)
        ui::add_frustum(lines, r.world_from_cam_est, ctx_.scene->full_camera(), depth, {255, 140, 0});
  }

  void write_state(Json& j) const override {
    Json in;
    in["sort"] = state_.sort_note;
    in["selected"] = state_.selected;
    in["first_row_rect"] = rect_json(drawn_.first_row);
    if (run_) {
      in["source"] = run_->source_label;
      in["complete"] = run_->complete;
      in["error"] = run_->error;
      in["within_share"] = run_->summary.within_share;
      in["has_coordinates"] = run_->has_coordinates;
    }
    Json rows = Json::array();
    for (const ui::InspectorRow& r : rows_)
      rows.push_back({{"frame", r.id.name()},
                      {"success", r.success},
                      {"rotation_deg", finite_or_null(r.rotation_deg)},
                      {"translation_m", finite_or_null(r.translation_m)},
                      {"inliers", r.inliers},
                      {"badness", finite_or_null(ui::badness(r))}});
    in["rows"] = rows;
    in["notice"] = notice_;
    j["inspector"] = in;
  }

 private:
  void evaluate() {
    started_ = true;
    if (!ctx_.scene) return;
    progress_ = std::make_shared<ui::JobProgress>();
    ui::EvaluationRequest r;
    r.model = ctx_.model;
    r.scene_dir = ctx_.scene->dir();
    r.scene_options = ctx_.scene->options();
    r.source = ctx_.source;
    r.solver = ctx_.solver;
    r.seed = ctx_.solver_seed;
    r.max_frames = state_.max_frames;
    r.progress = progress_;
    r.request_id = ++request_id_;
    worker_.request(std::move(r));
    notice_.clear();
  }

  void upload_figures(int width) {
    if (!run_ || !run_->error.empty()) return;
    const ui::InspectorFigures f = ui::inspector_figures(*run_, width, std::max(160, width * 5 / 8));
    fig_translation_.upload(f.translation);
    fig_rotation_.upload(f.rotation);
    if (!f.coordinates.empty()) fig_coordinates_.upload(f.coordinates);
    figures_width_ = width;
  }

  void take(std::shared_ptr<const ui::InspectorRun> e) {
    run_ = e;
    rows_ = e->rows;
    state_.sort_note = "test-split order";
    figures_width_ = 0;  // drawn at the size they are shown, after the next draw (upload_figures)
    upload_figures(640);
    const InspectorToolOptions& o = ctx_.options.inspector;
    if (o.row >= 0 && !inspect_row_done_) {
      sort_worst_first();
      open_row(o.row);
      inspect_row_done_ = true;
    }
    if (!o.export_figures.empty() && !export_done_ && e->error.empty()) {
      try {
        ui::export_figures(o.export_figures, *e);
        notice_ = "wrote the figures to " + o.export_figures.string();
      } catch (const std::exception& ex) {
        notice_ = std::string("export: ") + ex.what();
        ctx_.notify(notice_, true);
      }
      export_done_ = true;
    }
  }

  void sort_worst_first() {
    ui::sort_worst_first(rows_);
    state_.sort_note = "worst first";
  }

  void open_row(int row) {
    if (row < 0 || row >= static_cast<int>(rows_.size())) return;
    const ui::InspectorRow& r = rows_[row];
    state_.selected = r.id.name();
    ctx_.host->browse_to(r.id, true);
    ctx_.host->refresh_lines();
  }

  ui::InspectorState state_;
  ui::LatestWorker<ui::EvaluationRequest, ui::InspectorRun> worker_;
  std::shared_ptr<ui::JobProgress> progress_;
  uint64_t version_ = 0, request_id_ = 0, floor_ = 0;  // results up to floor_ belong to a closed scene
  bool started_ = false, inspect_row_done_ = false, export_done_ = false;
  std::shared_ptr<const ui::InspectorRun> run_;
  std::vector<ui::InspectorRow> rows_;
  ui::GlTexture fig_translation_, fig_rotation_, fig_coordinates_;
  int figures_width_ = 0;  // the width the figures were last drawn at (pixels)
  ui::InspectorDrawn drawn_;
  std::string notice_;
};

}  // namespace

std::unique_ptr<StudioTool> make_inspector_tool(StudioContext& ctx) { return std::make_unique<InspectorTool>(ctx); }

}  // namespace scr::studio
