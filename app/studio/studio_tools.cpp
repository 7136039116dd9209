// scr-studio II: the tools' wiring (augmentation lab, RANSAC player, failure inspector, live localisation) -
// what each requests from its worker, what it takes back on the GUI thread, what it adds to the 3D view, when a
// screenshot run may take its picture, and the --state-json record. The panels themselves are in ui/.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "data/coordinate_cache.h"
#include "image_vis.h"
#include "studio_app.h"

namespace scr::studio {
namespace {

Json rect_json(const ui::ScreenRect& r) { return Json::array({r.x, r.y, r.w, r.h}); }

Json finite_or_null(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

ui::Rgb8 rgb8(const std::array<uint8_t, 3>& c) { return {c[0], c[1], c[2]}; }

}  // namespace

bool StudioApp::tool_shown(ui::Tool tool) const {
  return options_.panel.kind == ui::PanelChoice::Kind::kAll ? active_tool_ == tool : options_.panel.is(tool);
}

bool StudioApp::view3d_shown() const {
  using Kind = ui::PanelChoice::Kind;
  return options_.panel.kind == Kind::kAll || options_.panel.kind == Kind::k3d || options_.panel.tool_view();
}

void StudioApp::init_tools() {
  active_tool_ = options_.panel.kind == ui::PanelChoice::Kind::kTool ? options_.panel.tool : options_.tool;
  source_ = options_.source;
  aug_state_.options = training_state_.options.augmentation;  // after --train-config (StudioApp's constructor)
  for (const std::string& setting : options_.aug_settings) {
    try {
      ui::set_augment_option(aug_state_.options, setting);
    } catch (const std::exception& e) {  // valid over the cpu preset (main checks) but not over this config's
      notify("--aug " + setting + ": " + e.what(), true);
    }
  }
  aug_state_.seed = options_.aug_seed;
  aug_state_.count = options_.aug_count;
  aug_state_.mode = options_.aug_mode;
  aug_state_.mask_overlay = options_.aug_mask;
  const fs::path save =
      options_.aug_save.empty() ? default_cache_dir() / "studio" / "augmentation.json" : options_.aug_save;
  std::snprintf(aug_state_.save_path, sizeof aug_state_.save_path, "%s", save.c_str());
  ransac_state_.solver = options_.solver;
  ransac_state_.seed = options_.solver_seed;
  ransac_state_.step = std::max(0, options_.ransac_step);
  const fs::path figures =
      options_.export_figures.empty() ? default_cache_dir() / "studio" / "figures" : options_.export_figures;
  std::snprintf(inspector_state_.export_dir, sizeof inspector_state_.export_dir, "%s", figures.c_str());
  live_state_.realtime = options_.live == "realtime";
  if (options_.panel.is(ui::Tool::kLive)) {
    // The trajectories are the point of this view: the browsed frame's points start hidden (toggles above it).
    view3d_.settings.show_ground_truth = false;
    view3d_.settings.show_predicted = false;
  }
  if (options_.aug_use) {
    training_state_.options.augmentation = aug_state_.options;
    training_state_.options.augment = true;
    aug_notice_ = "the training panel's options use these ranges";
  }
  if (!options_.aug_save.empty()) {
    try {
      ui::save_augment_config(options_.aug_save, aug_state_.options);
      aug_notice_ = "saved " + options_.aug_save.string();
    } catch (const std::exception& e) {
      aug_notice_ = std::string("save: ") + e.what();
      notify(aug_notice_, true);
    }
  }
}

void StudioApp::reset_tools() {
  if (live_) live_->stop();
  live_.reset();
  live_results_.clear();
  live_frame_count_ = 0;
  live_state_ = {};
  live_state_.realtime = options_.live == "realtime";
  live_tex_position_ = -1;
  aug_preview_.reset();
  aug_dirty_ = ransac_dirty_ = true;
  aug_floor_ = aug_request_id_;
  ransac_floor_ = ransac_request_id_;
  eval_floor_ = eval_request_id_;
  ransac_run_.reset();
  eval_run_.reset();
  inspector_rows_.clear();
  inspector_state_.selected.clear();
  inspector_state_.sort_note = "test-split order";
}

void StudioApp::on_tool_frame_changed() {
  aug_dirty_ = true;
  ransac_dirty_ = true;
}

void StudioApp::update_tools() {
  const bool source_ready = source_.oracle || model_;
  if (source_.label() != ransac_source_) ransac_dirty_ = true;  // changed in another tool's editor
  if (tool_shown(ui::Tool::kAugment) && aug_dirty_ && frame_ && frame_->frame) request_augment_preview();
  if (tool_shown(ui::Tool::kRansac) && ransac_dirty_ && scene_ && requested_frame_ && source_ready) request_ransac();
  if (options_.evaluate && !eval_started_ && scene_ && source_ready) start_evaluation();
  if (!options_.live.empty() && !live_started_ && scene_ && source_ready) {
    test_sequences_.clear();
    for (const ui::SequenceFrames& q : summary_.test) test_sequences_.push_back(q.sequence);
    for (size_t i = 0; i < test_sequences_.size(); ++i)
      if (test_sequences_[i] == options_.live_sequence) live_state_.sequence = static_cast<int>(i);
    start_live(0);
  }
}

// --- Augmentation lab ---------------------------------------------------------------------------------------

void StudioApp::request_augment_preview() {
  aug_dirty_ = false;
  if (!frame_ || !frame_->frame) return;
  ui::AugmentPreviewRequest r;
  r.frame = std::shared_ptr<const Frame>(frame_, &*frame_->frame);
  r.options = aug_state_.options;
  r.mode = static_cast<ui::PreviewMode>(aug_state_.mode);
  r.seed = aug_state_.seed;
  r.count = aug_state_.count;
  r.request_id = ++aug_request_id_;
  aug_worker_.request(std::move(r));
}

void StudioApp::upload_augment_tiles() {
  if (!aug_preview_) return;
  const auto& samples = aug_preview_->samples;
  while (aug_color_tex_.size() < samples.size()) {
    aug_color_tex_.push_back(std::make_unique<ui::GlTexture>());
    aug_coords_tex_.push_back(std::make_unique<ui::GlTexture>());
  }
  const ui::Bounds3 bounds = coordinate_bounds();
  for (size_t k = 0; k < samples.size(); ++k) {
    const ui::AugmentSample& s = samples[k];
    aug_color_tex_[k]->upload(aug_state_.mask_overlay ? ui::mask_overlay(s.color, s.mask) : s.color);
    aug_coords_tex_[k]->upload(ui::coords_to_rgb(s.coords, bounds));
  }
}

void StudioApp::draw_augment_tool() {
  ui::AugmentLabView view;
  if (frame_ && frame_->frame) {
    view.frame_name = frame_->id.name();
    view.image_width = frame_->frame->width();
    view.image_height = frame_->frame->height();
  }
  if (aug_preview_) {
    for (size_t k = 0; k < aug_preview_->samples.size() && k < aug_color_tex_.size(); ++k) {
      const ui::AugmentSample& s = aug_preview_->samples[k];
      view.tiles.push_back({aug_color_tex_[k].get(), aug_coords_tex_[k].get(), s.label, s.params.mode});
      view.image_width = s.color.cols;
      view.image_height = s.color.rows;
    }
    view.error = aug_preview_->error;
  }
  view.busy = aug_worker_.busy();
  view.notice = aug_notice_;
  view.training_matches =
      training_state_.options.augment && training_state_.options.augmentation.to_json() == aug_state_.options.to_json();
  aug_drawn_.clear();
  const ui::AugmentLabAction a = ui::draw_augment_lab(view, aug_state_, &aug_drawn_);
  if (a.changed) request_augment_preview();
  if (a.overlay_changed) upload_augment_tiles();
  if (a.use_for_training) {
    training_state_.options.augmentation = aug_state_.options;
    training_state_.options.augment = true;
    training_state_.options.preset = "custom";
    aug_notice_ = "the training panel's options now use these ranges (Start uses them)";
  }
  if (a.save) {
    try {
      ui::save_augment_config(*a.save, aug_state_.options);
      aug_notice_ = "saved " + *a.save + "  (scr train --scene DIR --out MODEL --config " + *a.save + ")";
      notify(aug_notice_, false);
    } catch (const std::exception& e) {
      aug_notice_ = std::string("save: ") + e.what();
      notify(aug_notice_, true);
    }
  }
}

// --- RANSAC player ------------------------------------------------------------------------------------------

void StudioApp::request_ransac() {
  ransac_dirty_ = false;
  if (!scene_ || !requested_frame_) return;
  if (!source_.oracle && !model_) return;
  ui::RansacRequest r;
  r.model = model_;
  r.scene_dir = scene_->dir();
  r.id = *requested_frame_;
  r.source = source_;
  r.solver = ransac_state_.solver;
  r.seed = ransac_state_.seed;
  r.request_id = ++ransac_request_id_;
  ransac_source_ = source_.label();
  ransac_worker_.request(std::move(r));
}

void StudioApp::draw_ransac_tool() {
  ui::RansacPlayerView view;
  view.run = ransac_run_.get();
  view.color_tex = &ransac_tex_;
  view.busy = ransac_worker_.busy();
  view.has_model = model_ != nullptr;
  view.dt_s = last_dt_s_;
  if (!scene_)
    view.hint = "Open a scene: the player runs the solver on the browsed frame.";
  else if (!source_.oracle && !model_)
    view.hint = "Load a model (Training > Models, or --model), or choose ground truth as the source.";
  ransac_drawn_ = {};
  const ui::RansacPlayerAction a = ui::draw_ransac_player(view, ransac_state_, source_, &ransac_drawn_);
  if (a.rerun) {
    ransac_dirty_ = true;
    request_ransac();
  }
  if (a.step_changed) refresh_lines();
}

// --- Failure inspector --------------------------------------------------------------------------------------

void StudioApp::start_evaluation() {
  eval_started_ = true;
  if (!scene_) return;
  eval_progress_ = std::make_shared<ui::JobProgress>();
  ui::EvaluationRequest r;
  r.model = model_;
  r.scene_dir = scene_->dir();
  r.source = source_;
  r.solver = ransac_state_.solver;
  r.seed = ransac_state_.seed;
  r.max_frames = inspector_state_.max_frames;
  r.progress = eval_progress_;
  r.request_id = ++eval_request_id_;
  eval_worker_.request(std::move(r));
  inspector_notice_.clear();
}

void StudioApp::open_inspector_row(int row) {
  if (row < 0 || row >= static_cast<int>(inspector_rows_.size())) return;
  const ui::InspectorRow& r = inspector_rows_[row];
  inspector_state_.selected = r.id.name();
  if (select_frame(summary_, browser_, r.id)) {
    browsed_since_training_ = true;
    on_frame_selected();
  }
  refresh_lines();
}

void StudioApp::draw_inspector_tool() {
  ui::InspectorView view;
  view.rows = &inspector_rows_;
  view.run = eval_run_.get();
  view.busy = eval_worker_.busy();
  if (eval_progress_) {
    view.done = eval_progress_->done;
    view.total = eval_progress_->total;
  }
  view.has_scene = scene_.has_value();
  view.has_model = model_ != nullptr;
  view.figure_translation = &fig_translation_;
  view.figure_rotation = &fig_rotation_;
  view.figure_coordinates = &fig_coordinates_;
  view.notice = inspector_notice_;
  inspector_drawn_ = {};
  const ui::InspectorAction a = ui::draw_inspector(view, inspector_state_, source_, &inspector_drawn_);
  if (a.evaluate) start_evaluation();
  if (a.cancel) {
    ui::EvaluationRequest c;
    c.cancel = true;
    c.request_id = ++eval_request_id_;
    eval_worker_.request(std::move(c));
  }
  if (a.worst_first) {
    ui::sort_worst_first(inspector_rows_);
    inspector_state_.sort_note = "worst first";
  }
  if (a.open_row) open_inspector_row(*a.open_row);
  if (a.export_dir && eval_run_) {
    try {
      std::vector<fs::path> files = ui::export_figures(*a.export_dir, *eval_run_);
      inspector_notice_ = "wrote " + std::to_string(files.size()) + " PNG files to " + *a.export_dir;
      notify(inspector_notice_, false);
    } catch (const std::exception& e) {
      inspector_notice_ = std::string("export: ") + e.what();
      notify(inspector_notice_, true);
    }
  }
}

// --- Live localisation --------------------------------------------------------------------------------------

void StudioApp::start_live(int start) {
  live_started_ = true;
  live_done_ = false;
  live_error_.clear();
  if (live_) live_->stop();
  live_.reset();
  try {
    if (!scene_) throw Error("open a scene first");
    if (test_sequences_.empty()) throw Error("the scene has no test sequence");
    ui::LiveRequest r;
    r.model = model_;
    r.scene_dir = scene_->dir();
    r.source = source_;
    r.solver = ransac_state_.solver;
    r.seed = ransac_state_.seed;
    r.sequence = test_sequences_[std::clamp(live_state_.sequence, 0, static_cast<int>(test_sequences_.size()) - 1)];
    r.realtime = live_state_.realtime;
    r.start = start;
    live_ = std::make_unique<ui::LiveSession>(r);
    live_frame_count_ = live_->frame_count();
    if (start == 0 || static_cast<int>(live_results_.size()) != live_frame_count_)
      live_results_.assign(live_frame_count_, std::nullopt);
    live_state_.position = start;
    live_->start();
  } catch (const std::exception& e) {
    live_error_ = e.what();
    live_.reset();
    live_done_ = true;
  }
}

void StudioApp::drain_live() {
  if (!live_) return;
  const bool was_running = live_->running();
  bool any = false;
  while (auto f = live_->poll()) {
    const int p = f->position;
    if (p < 0 || p >= static_cast<int>(live_results_.size())) continue;
    if (!live_->paused()) live_state_.position = p;
    live_results_[p] = std::move(*f);
    any = true;
  }
  if (!was_running && !live_->error().empty()) live_error_ = live_->error();
  const auto now = Clock::now();
  if (any && live_state_.position != live_tex_position_ && live_results_[live_state_.position] &&
      !live_results_[live_state_.position]->color.empty()) {
    live_tex_.upload(live_results_[live_state_.position]->color);
    live_tex_position_ = live_state_.position;
  }
  // The 3D view follows at 10 Hz while playing, and once more when the run has ended.
  if ((any && now - live_lines_at_ > std::chrono::milliseconds(100)) || (!was_running && !live_done_)) {
    live_lines_at_ = now;
    if (tool_shown(ui::Tool::kLive)) refresh_lines();
  }
  if (!was_running && !live_done_) {
    live_done_ = true;
    // The run ended: its last frame opens in every panel.
    const int p = live_state_.position;
    if (p >= 0 && p < static_cast<int>(live_->frames().size()) && live_results_[p] &&
        select_frame(summary_, browser_, live_->frames()[p])) {
      browsed_since_training_ = true;
      on_frame_selected();
    }
  }
}

void StudioApp::draw_live_tool() {
  test_sequences_.clear();
  for (const ui::SequenceFrames& q : summary_.test) test_sequences_.push_back(q.sequence);
  ui::LiveView view;
  view.sequences = &test_sequences_;
  const int seq = std::clamp(live_state_.sequence, 0, std::max(0, static_cast<int>(summary_.test.size()) - 1));
  view.frame_count = live_                   ? live_frame_count_
                     : summary_.test.empty() ? 0
                                             : static_cast<int>(summary_.test[seq].frames.size());
  view.results = &live_results_;
  view.running = live_ && live_->running();
  view.paused = live_ && live_->paused();
  view.finished = live_ && live_->finished();
  view.can_start = scene_ && !test_sequences_.empty() && (source_.oracle || model_);
  view.hint = !scene_                    ? "open a scene"
              : source_.oracle || model_ ? ""
                                         : "load a model, or choose ground truth as the source";
  view.error = live_error_;
  view.stats = ui::live_stats(live_results_);
  view.dropped = live_ ? live_->dropped() : 0;
  view.current = live_tex_.empty() ? nullptr : &live_tex_;
  const ui::LiveAction a = ui::draw_live_panel(view, live_state_, source_, model_ != nullptr);
  if (a.sequence_changed) {
    live_results_.clear();
    live_frame_count_ = 0;
    live_state_.position = 0;
    if (live_) live_.reset();
    refresh_lines();
  }
  if (a.play) start_live(live_ && live_->finished() ? 0 : live_state_.position);
  if (a.pause && live_) live_->pause();
  if (a.resume && live_) {
    live_->seek(live_state_.position);
    live_->resume();
  }
  if (a.stop && live_) live_->stop();
  if (a.scrub) {
    if (live_ && live_->running() && !live_->paused()) live_->seek(*a.scrub);
    const int p = *a.scrub;
    if (p >= 0 && p < static_cast<int>(live_results_.size()) && live_results_[p] && !live_results_[p]->color.empty()) {
      live_tex_.upload(live_results_[p]->color);
      live_tex_position_ = p;
    }
    refresh_lines();
    // Paused (or stopped): the scrubbed frame opens in every panel.
    if (a.scrub_released && !(live_ && live_->running() && !live_->paused()) && live_ &&
        p < static_cast<int>(live_->frames().size()) && select_frame(summary_, browser_, live_->frames()[p])) {
      browsed_since_training_ = true;
      on_frame_selected();
    }
  }
}

// --- Shared: results, 3D lines, readiness, dispatch, state --------------------------------------------------

void StudioApp::take_tool_results() {
  uint64_t v = 0;
  if (aug_worker_.version() != aug_version_) {
    auto p = aug_worker_.result(&v);
    aug_version_ = v;
    if (p && p->request_id > aug_floor_) {
      aug_preview_ = p;
      upload_augment_tiles();
    }
  }
  if (ransac_worker_.version() != ransac_version_) {
    auto r = ransac_worker_.result(&v);
    ransac_version_ = v;
    if (r && r->request_id > ransac_floor_) {
      ransac_run_ = r;
      if (!r->color.empty()) ransac_tex_.upload(r->color);
      refresh_lines();
    }
  }
  if (eval_worker_.version() != eval_version_) {
    auto e = eval_worker_.result(&v);
    eval_version_ = v;
    if (e && e->request_id > eval_floor_) {
      eval_run_ = e;
      inspector_rows_ = e->rows;
      inspector_state_.sort_note = "test-split order";
      if (e->error.empty()) {
        const ui::InspectorFigures f = ui::inspector_figures(*e);
        fig_translation_.upload(f.translation);
        fig_rotation_.upload(f.rotation);
        if (!f.coordinates.empty()) fig_coordinates_.upload(f.coordinates);
      }
      if (options_.inspect_row >= 0 && !inspect_row_done_) {
        ui::sort_worst_first(inspector_rows_);
        inspector_state_.sort_note = "worst first";
        open_inspector_row(options_.inspect_row);
        inspect_row_done_ = true;
      }
      if (!options_.export_figures.empty() && !export_done_ && e->error.empty()) {
        try {
          ui::export_figures(options_.export_figures, *e);
          inspector_notice_ = "wrote the figures to " + options_.export_figures.string();
        } catch (const std::exception& ex) {
          inspector_notice_ = std::string("export: ") + ex.what();
          notify(inspector_notice_, true);
        }
        export_done_ = true;
      }
    }
  }
}

void StudioApp::add_tool_lines(ui::LineSet& lines, float depth) const {
  if (tool_shown(ui::Tool::kRansac) && ransac_run_ && ransac_run_->error.empty()) {
    const ui::RansacRun& run = *ransac_run_;
    const SolverTrace& t = run.result.trace;
    std::vector<int> order;
    for (size_t k = 0; k < t.hypotheses.size(); ++k)
      if (t.hypotheses[k].valid) order.push_back(static_cast<int>(k));
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return t.hypotheses[a].score > t.hypotheses[b].score; });
    order.resize(std::min<size_t>(order.size(), static_cast<size_t>(std::max(0, ransac_state_.frustums))));
    const float max_score = static_cast<float>(std::max(1, run.max_score));
    // Weaker hypotheses first, so the better ones are drawn over them.
    for (auto it = order.rbegin(); it != order.rend(); ++it) {
      const HypothesisTrace& h = t.hypotheses[*it];
      if (*it == t.winner) continue;
      const cv::Vec3b c = ui::heat_color(h.score / max_score);
      ui::add_frustum(lines, h.cam_from_world.inverse(), run.image_camera, 0.7f * depth, {c[0], c[1], c[2]});
    }
    const ui::PlayerStep s = ui::player_step(run, ransac_state_.step);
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
  if (tool_shown(ui::Tool::kLive) && !live_results_.empty()) {
    const int upto = std::clamp(live_state_.position, 0, static_cast<int>(live_results_.size()) - 1);
    std::vector<Eigen::Vector3f> truth, estimate;
    for (int p = 0; p <= upto; ++p) {
      const auto& r = live_results_[p];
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
    if (const auto& r = live_results_[upto]) {
      ui::add_frustum(lines, r->evaluation.world_from_cam_gt, r->camera, depth, rgb8(ui::kLiveTruthRgb));
      if (r->evaluation.success)
        ui::add_frustum(lines, r->evaluation.world_from_cam_est, r->camera, depth, rgb8(ui::kLiveEstimateRgb));
    }
  }
  if (tool_shown(ui::Tool::kInspector) && !inspector_state_.selected.empty())
    for (const ui::InspectorRow& r : inspector_rows_)
      if (r.id.name() == inspector_state_.selected && r.success && scene_)
        ui::add_frustum(lines, r.world_from_cam_est, scene_->full_camera(), depth, {255, 140, 0});
}

bool StudioApp::tools_ready() const {
  if (!scene_) return true;
  const bool model_pending = !options_.model_dir.empty() && !model_ && model_error_.empty();
  const bool source_ready = source_.oracle || model_;
  if (tool_shown(ui::Tool::kAugment) && frame_ && frame_->frame &&
      (aug_dirty_ || !aug_preview_ || aug_preview_->request_id != aug_request_id_))
    return false;
  if (tool_shown(ui::Tool::kRansac) && requested_frame_) {
    if (!source_.oracle && model_pending) return false;
    if (source_ready && (ransac_dirty_ || !ransac_run_ || ransac_run_->request_id != ransac_request_id_)) return false;
  }
  if (options_.evaluate) {
    if (!source_.oracle && model_pending) return false;
    if (source_ready && (!eval_started_ || !eval_run_ || eval_run_->request_id != eval_request_id_)) return false;
    if (options_.inspect_row >= 0 && eval_run_ && !inspect_row_done_) return false;
    if (!options_.export_figures.empty() && eval_run_ && eval_run_->error.empty() && !export_done_) return false;
  }
  if (!options_.live.empty()) {
    if (!source_.oracle && model_pending) return false;
    if (source_ready && (!live_started_ || (live_ && !live_done_))) return false;
  }
  return true;
}

std::string StudioApp::tools_waiting_for() const {
  std::string w;
  if (tool_shown(ui::Tool::kAugment) && aug_worker_.busy()) w += " augmentation-preview";
  if (tool_shown(ui::Tool::kRansac) && ransac_worker_.busy()) w += " ransac";
  if (eval_worker_.busy()) w += " evaluation";
  if (live_ && live_->running()) w += " live";
  return w;
}

void StudioApp::draw_tool(ui::Tool tool) {
  switch (tool) {
    case ui::Tool::kTraining:
      return draw_training_tool();
    case ui::Tool::kAugment:
      return draw_augment_tool();
    case ui::Tool::kRansac:
      return draw_ransac_tool();
    case ui::Tool::kInspector:
      return draw_inspector_tool();
    case ui::Tool::kLive:
      return draw_live_tool();
  }
}

Json StudioApp::state_json() const {
  Json j;
  j["panel"] = options_.panel.name();
  j["tool"] = ui::tool_info(active_tool_).name;
  j["frame"] = requested_frame_ ? requested_frame_->name() : "";
  j["source"] = source_.label();
  {
    Json a;
    a["options"] = aug_state_.options.to_json();
    a["seed"] = aug_state_.seed;
    a["count"] = aug_state_.count;
    a["mode"] = aug_state_.mode;
    a["mask_overlay"] = aug_state_.mask_overlay;
    a["training_augment"] = training_state_.options.augment;
    a["training_augmentation"] = training_state_.options.augmentation.to_json();
    a["notice"] = aug_notice_;
    Json samples = Json::array();
    if (aug_preview_) {
      a["frame"] = aug_preview_->id.name();
      a["preview_seed"] = aug_preview_->seed;
      a["error"] = aug_preview_->error;
      for (size_t k = 0; k < aug_preview_->samples.size(); ++k) {
        const ui::AugmentSample& s = aug_preview_->samples[k];
        Json sj = {{"mode", to_string(s.params.mode)},
                   {"params", s.params.to_json()},
                   {"label", s.label},
                   {"seed", ui::preview_sample_seed(aug_preview_->seed, static_cast<int>(k))}};
        if (k < aug_drawn_.size()) {
          sj["color_rect"] = rect_json(aug_drawn_[k].color);
          sj["coords_rect"] = rect_json(aug_drawn_[k].coords);
          sj["scale"] = aug_drawn_[k].scale;
        }
        samples.push_back(sj);
      }
    }
    a["samples"] = samples;
    j["augment"] = a;
  }
  if (ransac_run_) {
    const ui::RansacRun& run = *ransac_run_;
    Json r;
    r["frame"] = run.id.name();
    r["index"] = run.index;
    r["source"] = run.source_label;
    r["seed"] = run.seed;
    r["error"] = run.error;
    Json solver = Json::object();  // every field of solver_fields(), by its key
    for (const SolverField& f : solver_fields()) {
      if (f.integer)
        solver[f.key] = static_cast<int>(f.get(run.solver));
      else
        solver[f.key] = f.get(run.solver);
    }
    r["solver"] = solver;
    r["step"] = ransac_state_.step;
    r["steps"] = run.error.empty() ? ui::player_step_count(run) : 0;
    if (run.error.empty()) {
      const ui::PlayerStep s = ui::player_step(run, ransac_state_.step);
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
      for (const auto& p : ransac_drawn_.sample_screen) screen.push_back({p[0], p[1]});
      r["sample_screen"] = screen;
      r["image_rect"] = rect_json(ransac_drawn_.image);
      r["scale"] = ransac_drawn_.scale;
      r["inliers_drawn"] = ransac_drawn_.inliers_drawn;
      r["outliers_drawn"] = ransac_drawn_.outliers_drawn;
      r["final_rotation_deg"] = finite_or_null(run.final_error.rotation_deg);
      r["final_translation_m"] = finite_or_null(run.final_error.translation_m);
    }
    j["ransac"] = r;
  }
  {
    Json in;
    in["sort"] = inspector_state_.sort_note;
    in["selected"] = inspector_state_.selected;
    in["first_row_rect"] = rect_json(inspector_drawn_.first_row);
    if (eval_run_) {
      in["source"] = eval_run_->source_label;
      in["complete"] = eval_run_->complete;
      in["error"] = eval_run_->error;
      in["within_share"] = eval_run_->summary.within_share;
      in["has_coordinates"] = eval_run_->has_coordinates;
    }
    Json rows = Json::array();
    for (const ui::InspectorRow& r : inspector_rows_)
      rows.push_back({{"frame", r.id.name()},
                      {"success", r.success},
                      {"rotation_deg", finite_or_null(r.rotation_deg)},
                      {"translation_m", finite_or_null(r.translation_m)},
                      {"inliers", r.inliers},
                      {"badness", finite_or_null(ui::badness(r))}});
    in["rows"] = rows;
    in["notice"] = inspector_notice_;
    j["inspector"] = in;
  }
  {
    Json l;
    const ui::LiveStats s = ui::live_stats(live_results_);
    l["started"] = live_started_;
    l["error"] = live_error_;
    l["sequence"] = live_ ? live_->request().sequence : "";
    l["realtime"] = live_state_.realtime;
    l["frames"] = live_frame_count_;
    l["done"] = s.frames;
    l["position"] = live_state_.position;
    l["fps"] = s.fps;
    l["pipeline_fps"] = s.pipeline_fps;
    l["within"] = s.within;
    l["dropped"] = live_ ? live_->dropped() : 0;
    l["load_ms"] = s.mean_load_ms;
    l["network_ms"] = s.mean_network_ms;
    l["solver_ms"] = s.mean_solver_ms;
    Json results = Json::array();
    for (const auto& r : live_results_) {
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
  return j;
}

std::string StudioApp::exit_report() const {
  if (!live_started_) return "";
  const ui::LiveStats s = ui::live_stats(live_results_);
  char buf[600];
  std::snprintf(buf, sizeof buf,
                "live: %d of %d frames of %s (%s, %s): %.2f fps (pipeline %.2f fps; per frame load %.1f ms, network "
                "%.1f ms, solver %.1f ms); %d within 5 cm / 5 deg, median %.2f deg / %.1f cm; %d dropped%s%s\n",
                s.frames, live_frame_count_, live_ ? live_->request().sequence.c_str() : "-", source_.label().c_str(),
                live_state_.realtime ? "real time" : "as fast as possible", s.fps, s.pipeline_fps, s.mean_load_ms,
                s.mean_network_ms, s.mean_solver_ms, s.within, s.median_rotation_deg, s.median_translation_m * 100,
                live_ ? live_->dropped() : 0, live_error_.empty() ? "" : "; error: ", live_error_.c_str());
  return buf;
}

}  // namespace scr::studio
