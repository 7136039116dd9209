#include "studio_app.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/log.h"
#include "core/text.h"
#include "eval/pose_metrics.h"
#include "export/ply.h"
#include "export/point_cloud.h"
#include "panels/status_bar.h"
#include "reloc/relocalizer.h"
#include "vis/recent_scenes.h"

namespace scr::studio {
namespace {

std::string summarise_camera(const PinholeCamera& c) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%dx%d fx %.1f fy %.1f cx %.1f cy %.1f", c.width, c.height, c.fx, c.fy, c.cx, c.cy);
  return buf;
}

std::vector<ui::SequenceFrames> group_by_sequence(const std::vector<FrameId>& ids) {
  std::vector<ui::SequenceFrames> out;
  for (const FrameId& id : ids) {
    if (out.empty() || out.back().sequence != id.sequence) out.push_back({id.sequence, {}});
    out.back().frames.push_back(id);
  }
  return out;
}

ui::Bounds3 bounds_of_image(const cv::Mat& coords) {
  std::vector<float> xyz;
  for (int v = 0; v < coords.rows; v += 2)
    for (int u = 0; u < coords.cols; u += 2) {
      const cv::Vec3f& p = coords.at<cv::Vec3f>(v, u);
      if (std::isfinite(p[0])) xyz.insert(xyz.end(), {p[0], p[1], p[2]});
    }
  return ui::quantile_bounds(xyz);
}

// "pose found, confident: 419 of 768 inliers (55 %)", or why there is no pose.
std::string pose_label(const ui::PredictedFrame& p) {
  if (!p.pose_found) return p.solver_status + " (" + std::to_string(p.inliers) + " inliers)";
  return "pose found, " + describe_confidence(true, p.inliers, p.correspondences);
}

}  // namespace

void StudioContext::notify(const std::string& text, bool error) {
  notice = text;
  notice_error = error;
  if (error) log_warn(text);
}

bool StudioContext::tool_shown(ui::Tool tool) const {
  return options.panel.kind == ui::PanelChoice::Kind::kAll ? active_tool == tool : options.panel.is(tool);
}

StudioApp::StudioApp(StudioOptions options)
    : geometry_worker_([this](const GeometryRequest& r, const std::function<bool()>& cancelled) {
        return ui::build_scene_geometry(
            r.dir, r.options, r.geometry,
            [this, &cancelled](const ui::SceneGeometry& g) {
              if (!cancelled()) geometry_partial_.publish(std::make_shared<const ui::SceneGeometry>(g));
            },
            cancelled);
      }),
      frame_worker_([scene = std::make_shared<std::optional<Scene>>()](
                        const ui::FrameRequest& r, const std::function<bool()>&) { return ui::load_frame(*scene, r); }),
      predict_worker_(
          [scene = std::make_shared<std::optional<Scene>>()](
              const ui::PredictRequest& r, const std::function<bool()>&) { return ui::predict_frame(*scene, r); }),
      model_worker_([](const ui::ModelRequest& r, const std::function<bool()>&) { return ui::load_model(r); }),
      thumb_worker_([](const ui::ThumbnailRequest& r, const std::function<bool()>& cancelled) {
        return ui::load_thumbnails(r, cancelled);
      }) {
  ctx_.options = std::move(options);
  ctx_.host = this;
  StudioOptions& o = ctx_.options;
  if (o.recent_file.empty()) o.recent_file = ui::default_recent_file();
  recent_ = ui::load_recent_items(o.recent_file);
  ctx_.active_tool = o.panel.kind == ui::PanelChoice::Kind::kTool ? o.panel.tool : o.tool;
  ctx_.source = o.source;
  ctx_.solver = o.solver;
  ctx_.solver_seed = o.solver_seed;
  for (const ui::ToolInfo& t : ui::tool_list()) {
    tools_.push_back(make_tool(t.tool, ctx_));
    if (t.tool == ui::Tool::kTraining) training_ = static_cast<TrainingTool*>(tools_.back().get());
  }
  for (auto& t : tools_) t->start();  // in list order: training first (--train-config), then the others over it
  if (o.panel.is(ui::Tool::kLive)) {
    // The trajectories are the point of this view: the browsed frame's points start hidden (toggles above it).
    view3d_.settings.show_ground_truth = false;
    view3d_.settings.show_predicted = false;
  }
  const fs::path ply_dir = o.export_ply.empty() ? default_cache_dir() / "studio" / "ply" : o.export_ply;
  std::snprintf(view3d_.export_dir, sizeof view3d_.export_dir, "%s", ply_dir.c_str());
  if (!o.scene_dir.empty()) open_scene(o.scene_dir);
  if (ctx_.scene && !o.frame.empty()) {
    try {
      if (!select_frame(ctx_.summary, ctx_.browser, FrameId::parse(o.frame)))
        ctx_.notify("--frame " + o.frame + ": no such frame in this scene", true);
      on_frame_selected();
    } catch (const std::exception& e) {
      ctx_.notify(std::string("--frame: ") + e.what(), true);
    }
  }
  if (!o.model_dir.empty()) load_model(o.model_dir);
  try {
    cuda_ = cuda_available();
  } catch (const std::exception&) {
    cuda_ = false;
  }
}

StudioApp::~StudioApp() {
  for (auto& t : tools_) t->shut_down();
}

bool StudioApp::animating() const {
  if (!renderer_.complete() || ctx_.browser.playing) return true;
  for (const auto& t : tools_)
    if (t->animating()) return true;
  return false;
}

void StudioApp::browse_to(const FrameId& id, bool by_user) {
  if (!select_frame(ctx_.summary, ctx_.browser, id)) return;
  if (by_user) ctx_.browsed_since_training = true;
  on_frame_selected();
}

void StudioApp::load_model(const fs::path& dir) {
  model_worker_.request({dir, ctx_.options.device});
  ctx_.model_loading = true;
}

void StudioApp::open_scene(const std::string& dir_text) {
  std::string dir = dir_text;
  while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
  try {
    if (dir.empty()) throw Error("no folder given");
    if (!fs::is_directory(dir)) throw Error(dir + ": no such folder");
    // --poses belongs to the --scene given on the command line; another scene opened later reads its own.
    SceneOptions so;
    if (!ctx_.options.cache_dir.empty()) so.cache_dir = ctx_.options.cache_dir;
    so.width = ctx_.options.width;
    so.height = ctx_.options.height;
    std::error_code ec;
    if (!ctx_.options.scene_dir.empty() && fs::equivalent(dir, ctx_.options.scene_dir, ec)) {
      so.pose_files = ctx_.options.poses;
      so.config_file = ctx_.options.scene_config;
    }
    Scene s = Scene::open(dir, so);
    ctx_.scene.emplace(std::move(s));
  } catch (const std::exception& e) {
    // A bad path is a message in the app (the previous scene, if any, stays open).
    open_error_ = std::string("cannot open scene: ") + e.what();
    log_warn(open_error_);
    return;
  }
  open_error_.clear();
  const Scene& scene = *ctx_.scene;
  ui::SceneSummary& summary = ctx_.summary;
  summary = {};
  summary.path = scene.dir().string();
  summary.name = scene.name();
  summary.registration = to_string(scene.config().registration);
  summary.layout = scene.layout();
  if (!scene.ground_truth().pose_files.empty()) summary.pose_files = scene.ground_truth().label();
  summary.camera = summarise_camera(scene.full_camera());
  summary.train = group_by_sequence(scene.frames(Split::kTrain));
  summary.test = group_by_sequence(scene.frames(Split::kTest));
  summary.train_frames = static_cast<int>(scene.frames(Split::kTrain).size());
  summary.test_frames = static_cast<int>(scene.frames(Split::kTest).size());
  std::snprintf(ctx_.browser.path, sizeof ctx_.browser.path, "%s", summary.path.c_str());
  ctx_.browser.split = summary.train.empty() ? 1 : 0;
  ctx_.browser.sequence = ctx_.browser.frame = 0;
  ui::remember_recent(ctx_.options.recent_file, recent_, ui::RecentKind::kScene, summary.path);

  for (auto& t : tools_) t->on_scene_opened();
  geometry_.reset();
  ctx_.frame.reset();
  ctx_.requested_frame.reset();
  prediction_.frame.reset();
  prediction_.error_m = cv::Mat();
  renderer_.set_points(ui::PointSlot::kCloud, {}, {});
  ui::GeometryOptions go;
  go.cloud.point_budget = ctx_.options.point_budget;
  geometry_worker_.request({scene.dir(), scene.options(), go});
  thumbnails_.clear();
  view3d_.reset_requested = true;
  on_frame_selected();
}

void StudioApp::on_frame_selected() {
  std::optional<FrameId> id = selected_frame(ctx_.summary, ctx_.browser);
  if (!id || !ctx_.scene) return;
  if (ctx_.requested_frame && *ctx_.requested_frame == *id) return;
  ctx_.requested_frame = id;
  frame_worker_.request({ctx_.scene->dir(), ctx_.scene->options(), *id});
  if (ctx_.model && !use_snapshot_prediction()) predict_browsed_frame();
  request_thumbnails();
}

void StudioApp::predict_browsed_frame() {
  prediction_.requested.reset();
  if (!ctx_.model || !ctx_.scene || !ctx_.requested_frame) return;
  predict_worker_.request({ctx_.model, ctx_.scene->dir(), ctx_.scene->options(), *ctx_.requested_frame, 1});
  prediction_.requested = ctx_.requested_frame;
}

void StudioApp::request_thumbnails() {
  filmstrip_ids_.clear();
  if (!ctx_.scene) return;
  const ui::SceneBrowserState& b = ctx_.browser;
  const auto& seqs = b.split == 0 ? ctx_.summary.train : ctx_.summary.test;
  if (b.sequence >= static_cast<int>(seqs.size())) return;
  const auto& frames = seqs[b.sequence].frames;
  const int n = static_cast<int>(frames.size()), half = 3;
  int first = std::clamp(b.frame - half, 0, std::max(0, n - (2 * half + 1)));
  ui::ThumbnailRequest req;
  for (int k = first; k < std::min(n, first + 2 * half + 1); ++k) {
    filmstrip_ids_.push_back(frames[k]);
    if (!thumbnails_.count(frames[k].name())) req.frames.emplace_back(frames[k], ctx_.scene->paths(frames[k]).color);
  }
  if (!req.frames.empty()) thumb_worker_.request(req);
}

bool StudioApp::use_snapshot_prediction() const {
  return training_->running() || (!ctx_.model && training_->snapshot());
}

ui::Bounds3 StudioApp::coordinate_bounds() const {
  if (geometry_ && geometry_->complete && geometry_->point_count() > 0) return geometry_->bounds;
  if (ctx_.frame && ctx_.frame->frame) return bounds_of_image(ctx_.frame->frame->coords);
  return {};
}

void StudioApp::show_frame(std::shared_ptr<const ui::LoadedFrame> f) {
  ctx_.frame = std::move(f);
  if (ctx_.frame->frame) {
    tex_.color.upload(ctx_.frame->frame->color);
    ui::finite_range(ctx_.frame->depth_m, tex_.depth_lo, tex_.depth_hi);
    tex_.depth.upload(ui::colorize(ctx_.frame->depth_m, tex_.depth_lo, tex_.depth_hi));
  }
  refresh_coordinate_images();
  refresh_frame_points();
  refresh_lines();
  for (auto& t : tools_) t->on_frame_shown();
}

void StudioApp::show_prediction(std::shared_ptr<const ui::PredictedFrame> p, const std::string& label) {
  prediction_.frame = std::move(p);
  prediction_.label = label;
  if (!prediction_.frame->error.empty()) ctx_.notify("prediction: " + prediction_.frame->error, true);
  refresh_coordinate_images();
  refresh_frame_points();
  refresh_lines();
}

void StudioApp::refresh_coordinate_images() {
  ctx_.coordinate_bounds = coordinate_bounds();
  const ui::Bounds3& bounds = ctx_.coordinate_bounds;
  const auto& frame = ctx_.frame;
  if (frame && frame->frame) tex_.ground_truth.upload(ui::coords_to_rgb(frame->frame->coords, bounds));
  ShownPrediction& p = prediction_;
  p.error_m = cv::Mat();
  p.truth = cv::Mat();
  p.median_error_m = 0;
  if (p.frame && !p.frame->coords.empty()) {
    tex_.predicted.upload(ui::coords_to_rgb(p.frame->coords, bounds));
    p.truth = p.frame->ground_truth;
    if (p.truth.empty() && frame && frame->frame && frame->id == p.frame->id)
      cv::resize(frame->frame->coords, p.truth, p.frame->coords.size(), 0, 0, cv::INTER_NEAREST);
    if (!p.truth.empty()) {
      p.error_m = ui::coordinate_error_m(p.frame->coords, p.truth);
      p.median_error_m = ui::finite_median(p.error_m);
      tex_.error.upload(ui::colorize(p.error_m, 0.0f, images_state_.error_max_cm / 100.0f));
    }
  }
  for (auto& t : tools_) t->on_bounds_changed();  // the tools' coordinate images use the same box
}

void StudioApp::refresh_frame_points() {
  // The engine's image_points, every n-th pixel so that about 20000 are drawn (the export writes them all).
  constexpr int64_t kShown = 20000;
  PointCloud points;
  if (ctx_.frame && ctx_.frame->frame) {
    const cv::Mat& coords = ctx_.frame->frame->coords;
    points = image_points(coords, ctx_.frame->frame->color, stride_for_points(coords.size(), kShown));
  }
  renderer_.set_points(ui::PointSlot::kFrameGroundTruth, points.xyz, points.rgb);
  points = {};
  const auto& p = prediction_.frame;
  if (p && !p->coords.empty())
    points = image_points(p->coords, ui::coords_to_rgb(p->coords, ctx_.coordinate_bounds),
                          stride_for_points(p->coords.size(), kShown));
  renderer_.set_points(ui::PointSlot::kFramePredicted, points.xyz, points.rgb);
  view3d_.dirty = true;
}

std::vector<fs::path> StudioApp::export_ply(const fs::path& dir) {
  std::vector<fs::path> written;
  if (!ctx_.scene) throw Error("no scene is open");
  const std::string scene = ctx_.scene->name();
  if (geometry_ && geometry_->complete && geometry_->error.empty()) {
    PointCloud cloud;
    cloud.xyz = geometry_->xyz;
    cloud.rgb = geometry_->rgb;
    written.push_back(dir / (scene + "-cloud.ply"));
    write_ply(written.back(), cloud, cloud_comments(scene, "scene cloud"));
  }
  const auto& frame = ctx_.frame;
  if (frame && frame->frame) {
    const std::string stem = scene + "-" + frame->id.sequence + "-" + frame->id.stem();
    written.push_back(dir / (stem + "-gt.ply"));
    write_ply(written.back(), image_points(frame->frame->coords, frame->frame->color),
              cloud_comments(scene, "ground truth of " + frame->id.name()));
    const auto& p = prediction_.frame;
    if (p && !p->coords.empty() && p->id == frame->id) {
      written.push_back(dir / (stem + "-predicted.ply"));
      write_ply(written.back(), image_points(p->coords, frame->frame->color),
                cloud_comments(scene, "prediction of " + frame->id.name()));
    }
  }
  if (written.empty()) throw Error("nothing to export yet (the cloud is loading, no frame is shown)");
  return written;
}

void StudioApp::export_ply_to(const fs::path& dir) {
  try {
    const std::vector<fs::path> files = export_ply(dir);
    export_outcome_ = "wrote " + count_of(static_cast<long long>(files.size()), "PLY file") + " to " + dir.string();
    ctx_.notify(export_outcome_, false);
  } catch (const std::exception& e) {
    export_outcome_ = std::string("export PLY: ") + e.what();
    ctx_.notify(export_outcome_, true);
  }
}

std::string StudioApp::export_ply_note() const {
  if (!ctx_.scene) return "Open a scene first.";
  std::string note = geometry_ && geometry_->complete ? "writes the cloud" : "the cloud is still loading";
  if (ctx_.frame && ctx_.frame->frame) {
    note += ", " + ctx_.frame->id.name() + "'s ground truth";
    const auto& p = prediction_.frame;
    if (p && !p->coords.empty() && p->id == ctx_.frame->id) note += " and prediction";
  }
  return export_outcome_.empty() ? note : note + "\n" + export_outcome_;
}

void StudioApp::refresh_lines() {
  ui::LineSet lines;
  const ui::Bounds3 b = coordinate_bounds();
  const float depth = std::max(0.05f, 0.05f * b.diagonal());
  if (geometry_)
    for (const ui::Trajectory& t : geometry_->trajectories)
      ui::add_polyline(lines, t.positions, t.split == Split::kTrain ? ui::Rgb8{80, 140, 255} : ui::Rgb8{255, 170, 60});
  const auto& frame = ctx_.frame;
  if (frame && frame->frame)
    ui::add_frustum(lines, frame->frame->world_from_cam, frame->frame->camera, depth, {60, 235, 90});
  const auto& snapshot = training_->snapshot();
  if (prediction_.frame && prediction_.from_snapshot && snapshot && !(frame && frame->id == snapshot->frame))
    ui::add_frustum(lines, snapshot->world_from_cam, snapshot->camera, depth, {60, 235, 90});
  if (prediction_.frame && prediction_.frame->pose_found)
    ui::add_frustum(lines, prediction_.frame->world_from_cam, prediction_.frame->image_camera, depth, {255, 60, 60});
  for (const auto& t : tools_) t->add_lines(lines, depth);
  ui::add_axes(lines, std::max(0.1f, 0.08f * b.diagonal()));
  renderer_.set_lines(lines);
  view3d_.dirty = true;
}

void StudioApp::take_geometry() {
  // The scene geometry: partial clouds while it loads, then the complete one.
  uint64_t v = 0;
  if (geometry_worker_.version() != versions_.geometry) {
    auto g = geometry_worker_.result(&v);
    versions_.geometry = v;
    if (g && ctx_.scene) {
      const bool first = !geometry_;
      geometry_ = g;
      renderer_.set_points(ui::PointSlot::kCloud, g->xyz, g->rgb);
      if (!g->error.empty()) ctx_.notify("point cloud: " + g->error, true);
      if (first || !geometry_->complete) view3d_.reset_requested = true;  // keep the user's orbit afterwards
      refresh_coordinate_images();
      refresh_frame_points();
      refresh_lines();
    }
  } else if (geometry_partial_.version() != versions_.partial && !(geometry_ && geometry_->complete)) {
    auto g = geometry_partial_.take(&v);
    versions_.partial = v;
    if (g && ctx_.scene) {
      const bool first = !geometry_;
      geometry_ = g;
      renderer_.set_points(ui::PointSlot::kCloud, g->xyz, g->rgb);
      if (first) view3d_.reset_requested = true;
      refresh_lines();
    }
  }
}

void StudioApp::take_model() {
  uint64_t v = 0;
  if (model_worker_.version() == versions_.model) return;
  auto m = model_worker_.result(&v);
  versions_.model = v;
  if (!m) return;
  ctx_.model_loading = false;
  if (!m->error.empty()) {
    ctx_.model_error = m->error;
    ctx_.notify("model: " + m->error, true);
    return;
  }
  ctx_.model = m->model;
  ctx_.model_dir = m->dir;
  ctx_.model_error.clear();
  ui::remember_recent(ctx_.options.recent_file, recent_, ui::RecentKind::kModel,
                      ui::normal_folder_path(m->dir).string());
  if (ctx_.scene && ctx_.model)
    if (const std::string w = scene_name_warning(ctx_.model->training_scene(), ctx_.scene->name()); !w.empty())
      ctx_.notify("warning: " + w, true);
  for (auto& t : tools_) t->on_model_loaded();
  prediction_.requested.reset();
  if (!use_snapshot_prediction()) predict_browsed_frame();
}

void StudioApp::take_worker_results() {
  take_geometry();
  uint64_t v = 0;
  if (frame_worker_.version() != versions_.frame) {
    auto f = frame_worker_.result(&v);
    versions_.frame = v;
    if (f) show_frame(f);
  }
  const bool snapshot_mode = use_snapshot_prediction();
  if (predict_worker_.version() != versions_.predict) {
    auto p = predict_worker_.result(&v);
    versions_.predict = v;
    if (p && !snapshot_mode) {
      prediction_.from_snapshot = false;
      char label[200];
      std::snprintf(label, sizeof label, "model, %s: %s, net %.0f ms + solver %.0f ms", p->id.name().c_str(),
                    pose_label(*p).c_str(), p->network_ms, p->solver_ms);
      show_prediction(p, label);
    }
  }
  if (auto p = training_->take_snapshot_prediction(); p && snapshot_mode) {
    prediction_.from_snapshot = true;
    char label[200];
    std::snprintf(label, sizeof label, "training snapshot, step %lld, %s: %s", static_cast<long long>(p->step),
                  p->id.name().c_str(), pose_label(*p).c_str());
    show_prediction(p, label);
  }
  take_model();
  if (thumb_worker_.version() != versions_.thumbs) {
    auto t = thumb_worker_.result(&v);
    versions_.thumbs = v;
    if (t) {
      if (thumbnails_.size() > 256) thumbnails_.clear();
      for (const ui::Thumbnail& th : *t) {
        auto tex = std::make_unique<ui::GlTexture>();
        tex->upload(th.color);
        thumbnails_[th.id.name()] = std::move(tex);
      }
    }
  }
}

bool StudioApp::view3d_shown() const {
  using Kind = ui::PanelChoice::Kind;
  const ui::PanelChoice& panel = ctx_.options.panel;
  return panel.kind == Kind::kAll || panel.kind == Kind::k3d || panel.tool_view();
}

bool StudioApp::compute_ready() const {
  const StudioOptions& o = ctx_.options;
  if (!o.scene_dir.empty() && !ctx_.scene) return !open_error_.empty();
  if (ctx_.scene) {
    if (!geometry_ || (!geometry_->complete && geometry_->error.empty())) return false;
    if (ctx_.requested_frame && (!ctx_.frame || !(ctx_.frame->id == *ctx_.requested_frame))) return false;
    for (const FrameId& id : filmstrip_ids_)
      if (!thumbnails_.count(id.name()) && thumb_worker_.busy()) return false;
    // The 3D view (when shown) has drawn all of its cloud for the current view.
    if (view3d_shown() && (view3d_.dirty || !renderer_.complete())) return false;
  }
  const ShownPrediction& p = prediction_;
  if (ctx_.model_loading) return false;  // --model, a dropped or picked model folder
  if (!o.model_dir.empty()) {
    if (!ctx_.model && ctx_.model_error.empty()) return false;
    if (ctx_.model && !use_snapshot_prediction() && p.requested &&
        (!p.frame || p.from_snapshot || !(p.frame->id == *p.requested)))
      return false;
  }
  // --train: the run's last snapshot is the prediction shown.
  const auto& snapshot = training_->snapshot();
  if (o.train && ctx_.scene && !training_->running() && snapshot && (!p.frame || p.frame->step != snapshot->step))
    return false;
  if (!ctx_.scene) return true;  // the tools wait for a scene
  for (const auto& t : tools_)
    if (!t->ready()) return false;
  return true;
}

std::string StudioApp::waiting_for() const {
  std::string w;
  if (ctx_.scene && (!geometry_ || !geometry_->complete)) w += " point-cloud";
  if (ctx_.requested_frame && (!ctx_.frame || !(ctx_.frame->id == *ctx_.requested_frame))) w += " frame";
  if (!ctx_.options.model_dir.empty() && !ctx_.model) w += " model";
  for (const auto& t : tools_) w += t->waiting_for();
  return w.empty() ? "nothing" : w;
}

void StudioApp::frame(const ui::FrameTiming& timing) {
  ++frames_;
  if (timing.frame_ms > 0) frame_ms_avg_ = frames_ < 3 ? timing.frame_ms : 0.9 * frame_ms_avg_ + 0.1 * timing.frame_ms;
  ctx_.dt_s = std::min(0.25, timing.interval_ms / 1000.0);
  const bool was_snapshot = use_snapshot_prediction();
  take_drops();
  take_worker_results();
  for (auto& t : tools_) t->update();
  ready_ = compute_ready();  // before drawing: what is ready now is what this frame shows
  if (ready_ && !ctx_.options.export_ply.empty() && !ply_exported_) {
    // --export-ply: "export PLY" pressed once everything asked for is shown; the frame after it is ready.
    ply_exported_ = true;
    ready_ = false;
    export_ply_to(ctx_.options.export_ply);
  }
  // Training ended with a model loaded: go back to the model's prediction of the browsed frame.
  if (was_snapshot && !use_snapshot_prediction() && ctx_.model) predict_browsed_frame();
  ui::SceneBrowserState& b = ctx_.browser;
  if (b.playing && ctx_.frame && ctx_.requested_frame && ctx_.frame->id == *ctx_.requested_frame && ++play_wait_ > 2) {
    play_wait_ = 0;
    const auto& seqs = b.split == 0 ? ctx_.summary.train : ctx_.summary.test;
    if (b.sequence < static_cast<int>(seqs.size())) {
      const int n = static_cast<int>(seqs[b.sequence].frames.size());
      b.frame = n ? (b.frame + 1) % n : 0;
      ctx_.browsed_since_training = true;
      on_frame_selected();
    }
  }
  draw_panels();
}

Json StudioApp::state_json() const {
  Json j;
  j["panel"] = ctx_.options.panel.name();
  j["tool"] = ui::tool_info(ctx_.active_tool).name;
  j["frame"] = ctx_.requested_frame ? ctx_.requested_frame->name() : "";
  // The shown frame's image size (the scene's, or --resolution's).
  j["frame_size"] = ctx_.frame && ctx_.frame->frame ? std::to_string(ctx_.frame->frame->color.cols) + "x" +
                                                          std::to_string(ctx_.frame->frame->color.rows)
                                                    : "";
  j["source"] = ctx_.source.label();
  write_desktop_state(j);
  if (ctx_.scene) j["ground_truth"] = ctx_.scene->ground_truth().to_json();
  if (!export_outcome_.empty()) j["export_ply"] = export_outcome_;
  for (const auto& t : tools_) t->write_state(j);
  return j;
}

std::string StudioApp::exit_report() const {
  std::string r;
  for (const auto& t : tools_) r += t->exit_report();
  return r;
}

}  // namespace scr::studio
