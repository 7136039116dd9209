// The browse view (browse_view.h): the scene browser, the images panel and the 3D view, their workers and what
// they show.
#include "browse_view.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/text.h"
#include "eval/pose_metrics.h"
#include "export/ply.h"
#include "export/point_cloud.h"

namespace scr::studio {
namespace {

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

BrowseView::BrowseView(StudioContext& ctx, const std::vector<std::unique_ptr<StudioTool>>& tools,
                       TrainingTool& training)
    : ctx_(ctx),
      tools_(tools),
      training_(training),
      geometry_worker_([this](const GeometryRequest& r, const std::function<bool()>& cancelled) {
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
      thumb_worker_([](const ui::ThumbnailRequest& r, const std::function<bool()>& cancelled) {
        return ui::load_thumbnails(r, cancelled);
      }) {
  const StudioOptions& o = ctx_.options;
  if (o.panel.is(ui::Tool::kLive)) {
    // The trajectories are the point of this view: the browsed frame's points start hidden (toggles above it).
    view3d_.settings.show_ground_truth = false;
    view3d_.settings.show_predicted = false;
  }
  const fs::path ply_dir = o.browse.export_ply.empty() ? default_cache_dir() / "studio" / "ply" : o.browse.export_ply;
  std::snprintf(view3d_.export_dir, sizeof view3d_.export_dir, "%s", ply_dir.c_str());
}

void BrowseView::on_scene_opened() {
  geometry_.reset();
  ctx_.frame.reset();
  ctx_.requested_frame.reset();
  prediction_.frame.reset();
  prediction_.error_m = cv::Mat();
  renderer_.set_points(ui::PointSlot::kCloud, {}, {});
  ui::GeometryOptions go;
  go.cloud.point_budget = ctx_.options.browse.point_budget;
  geometry_worker_.request({ctx_.scene->dir(), ctx_.scene->options(), go});
  thumbnails_.clear();
  view3d_.reset_requested = true;
  on_frame_selected();
}

void BrowseView::browse_start_frame() {
  const std::string& frame = ctx_.options.browse.frame;
  if (!ctx_.scene || frame.empty()) return;
  try {
    if (!select_frame(ctx_.summary, ctx_.browser, FrameId::parse(frame)))
      ctx_.notify("--frame " + frame + ": no such frame in this scene", true);
    on_frame_selected();
  } catch (const std::exception& e) {
    ctx_.notify(std::string("--frame: ") + e.what(), true);
  }
}

void BrowseView::on_model_loaded() {
  prediction_.requested.reset();
  if (!use_snapshot_prediction()) predict_browsed_frame();
}

void BrowseView::take_results() {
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
  if (auto p = training_.take_snapshot_prediction(); p && snapshot_mode) {
    prediction_.from_snapshot = true;
    char label[200];
    std::snprintf(label, sizeof label, "training snapshot, step %lld, %s: %s", static_cast<long long>(p->step),
                  p->id.name().c_str(), pose_label(*p).c_str());
    show_prediction(p, label);
  }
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

void BrowseView::advance(bool was_snapshot) {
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
}

bool BrowseView::press_start_export() {
  if (ctx_.options.browse.export_ply.empty() || ply_exported_) return false;
  ply_exported_ = true;
  export_ply_to(ctx_.options.browse.export_ply);
  return true;
}

bool BrowseView::ready() const {
  if (ctx_.scene) {
    if (!geometry_ || (!geometry_->complete && geometry_->error.empty())) return false;
    if (ctx_.requested_frame && (!ctx_.frame || !(ctx_.frame->id == *ctx_.requested_frame))) return false;
    for (const FrameId& id : filmstrip_ids_)
      if (!thumbnails_.count(id.name()) && thumb_worker_.busy()) return false;
    // The 3D view (when shown) has drawn all of its cloud for the current view.
    if (view3d_shown() && (view3d_.dirty || !renderer_.complete())) return false;
  }
  // --model: its prediction of the browsed frame is shown.
  const ShownPrediction& p = prediction_;
  if (!ctx_.options.model_dir.empty() && ctx_.model && !use_snapshot_prediction() && p.requested &&
      (!p.frame || p.from_snapshot || !(p.frame->id == *p.requested)))
    return false;
  // --train: the run's last snapshot is the prediction shown.
  const auto& snapshot = training_.snapshot();
  if (ctx_.options.training.start && ctx_.scene && !training_.running() && snapshot &&
      (!p.frame || p.frame->step != snapshot->step))
    return false;
  return true;
}

std::string BrowseView::waiting_for() const {
  std::string w;
  if (ctx_.scene && (!geometry_ || !geometry_->complete)) w += " point-cloud";
  if (ctx_.requested_frame && (!ctx_.frame || !(ctx_.frame->id == *ctx_.requested_frame))) w += " frame";
  return w;
}

bool BrowseView::animating() const { return !renderer_.complete() || ctx_.browser.playing; }

void BrowseView::step_frame(int delta) {
  ui::SceneBrowserState& b = ctx_.browser;
  const auto& seqs = b.split == 0 ? ctx_.summary.train : ctx_.summary.test;
  if (!ctx_.scene || b.sequence < 0 || b.sequence >= static_cast<int>(seqs.size())) return;
  const int n = static_cast<int>(seqs[b.sequence].frames.size());
  const int f = std::clamp(b.frame + delta, 0, std::max(0, n - 1));
  if (f == b.frame) return;
  b.frame = f;
  ctx_.browsed_since_training = true;
  on_frame_selected();
}

void BrowseView::toggle_play() {
  if (ctx_.scene) ctx_.browser.playing = !ctx_.browser.playing;
}

void BrowseView::write_state(Json& j) const {
  j["frame"] = ctx_.requested_frame ? ctx_.requested_frame->name() : "";
  // The shown frame's image size (the scene's, or --resolution's).
  j["frame_size"] = ctx_.frame && ctx_.frame->frame ? std::to_string(ctx_.frame->frame->color.cols) + "x" +
                                                          std::to_string(ctx_.frame->frame->color.rows)
                                                    : "";
  j["images_panel"] = {{"columns", images_state_.columns},
                       {"tile_width", images_state_.tile_width},
                       {"tiles_whole", images_state_.tiles_whole}};
  if (!export_outcome_.empty()) j["export_ply"] = export_outcome_;
}

void BrowseView::on_frame_selected() {
  std::optional<FrameId> id = selected_frame(ctx_.summary, ctx_.browser);
  if (!id || !ctx_.scene) return;
  if (ctx_.requested_frame && *ctx_.requested_frame == *id) return;
  ctx_.requested_frame = id;
  frame_worker_.request({ctx_.scene->dir(), ctx_.scene->options(), *id});
  if (ctx_.model && !use_snapshot_prediction()) predict_browsed_frame();
  request_thumbnails();
}

void BrowseView::predict_browsed_frame() {
  prediction_.requested.reset();
  if (!ctx_.model || !ctx_.scene || !ctx_.requested_frame) return;
  predict_worker_.request({ctx_.model, ctx_.scene->dir(), ctx_.scene->options(), *ctx_.requested_frame, 1});
  prediction_.requested = ctx_.requested_frame;
}

void BrowseView::request_thumbnails() {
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

bool BrowseView::use_snapshot_prediction() const {
  return training_.running() || (!ctx_.model && training_.snapshot());
}

ui::Bounds3 BrowseView::coordinate_bounds() const {
  if (geometry_ && geometry_->complete && geometry_->point_count() > 0) return geometry_->bounds;
  if (ctx_.frame && ctx_.frame->frame) return bounds_of_image(ctx_.frame->frame->coords);
  return {};
}

void BrowseView::show_frame(std::shared_ptr<const ui::LoadedFrame> f) {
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

void BrowseView::show_prediction(std::shared_ptr<const ui::PredictedFrame> p, const std::string& label) {
  prediction_.frame = std::move(p);
  prediction_.label = label;
  if (!prediction_.frame->error.empty()) ctx_.notify("prediction: " + prediction_.frame->error, true);
  refresh_coordinate_images();
  refresh_frame_points();
  refresh_lines();
}

void BrowseView::refresh_coordinate_images() {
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

void BrowseView::refresh_frame_points() {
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

std::vector<fs::path> BrowseView::export_ply(const fs::path& dir) {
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

void BrowseView::export_ply_to(const fs::path& dir) {
  try {
    const std::vector<fs::path> files = export_ply(dir);
    export_outcome_ = "wrote " + count_of(static_cast<long long>(files.size()), "PLY file") + " to " + dir.string();
    ctx_.notify(export_outcome_, false);
  } catch (const std::exception& e) {
    export_outcome_ = std::string("export PLY: ") + e.what();
    ctx_.notify(export_outcome_, true);
  }
}

std::string BrowseView::export_ply_note() const {
  if (!ctx_.scene) return "Open a scene first.";
  std::string note = geometry_ && geometry_->complete ? "writes the cloud" : "the cloud is still loading";
  if (ctx_.frame && ctx_.frame->frame) {
    note += ", " + ctx_.frame->id.name() + "'s ground truth";
    const auto& p = prediction_.frame;
    if (p && !p->coords.empty() && p->id == ctx_.frame->id) note += " and prediction";
  }
  return export_outcome_.empty() ? note : note + "\n" + export_outcome_;
}

void BrowseView::refresh_lines() {
  ui::LineSet lines;
  const ui::Bounds3 b = coordinate_bounds();
  const float depth = std::max(0.05f, 0.05f * b.diagonal());
  if (geometry_)
    for (const ui::Trajectory& t : geometry_->trajectories)
      ui::add_polyline(lines, t.positions, t.split == Split::kTrain ? ui::Rgb8{80, 140, 255} : ui::Rgb8{255, 170, 60});
  const auto& frame = ctx_.frame;
  if (frame && frame->frame)
    ui::add_frustum(lines, frame->frame->world_from_cam, frame->frame->camera, depth, {60, 235, 90});
  const auto& snapshot = training_.snapshot();
  if (prediction_.frame && prediction_.from_snapshot && snapshot && !(frame && frame->id == snapshot->frame))
    ui::add_frustum(lines, snapshot->world_from_cam, snapshot->camera, depth, {60, 235, 90});
  if (prediction_.frame && prediction_.frame->pose_found)
    ui::add_frustum(lines, prediction_.frame->world_from_cam, prediction_.frame->image_camera, depth, {255, 60, 60});
  for (const auto& t : tools_) t->add_lines(lines, depth);
  ui::add_axes(lines, std::max(0.1f, 0.08f * b.diagonal()));
  renderer_.set_lines(lines);
  view3d_.dirty = true;
}

void BrowseView::take_geometry() {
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

bool BrowseView::view3d_shown() const {
  using Kind = ui::PanelChoice::Kind;
  const ui::PanelChoice& panel = ctx_.options.panel;
  return panel.kind == Kind::kAll || panel.kind == Kind::k3d || panel.tool_view();
}

void BrowseView::draw_images_panel(const ui::PanelRect& rect, bool fixed, int flags) {
  ui::place_next_window(rect, fixed);
  if (ImGui::Begin("Images", nullptr, flags)) {
    ui::ImagesView view;
    const auto& frame = ctx_.frame;
    view.frame_name = ctx_.requested_frame ? ctx_.requested_frame->name() : "";
    if (frame && frame->frame) {
      view.frame_name = frame->id.name();
      view.color = frame->frame->color;
      view.depth_m = frame->depth_m;
      view.ground_truth = frame->frame->coords;
    } else if (frame && !frame->error.empty()) {
      ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.5f, 0.4f, 1.0f));
      ImGui::TextWrapped("%s: %s", frame->id.name().c_str(), frame->error.c_str());
      ImGui::PopStyleColor();
    }
    view.color_tex = &tex_.color;
    view.depth_tex = &tex_.depth;
    view.ground_truth_tex = &tex_.ground_truth;
    view.depth_lo_m = tex_.depth_lo;
    view.depth_hi_m = tex_.depth_hi;
    view.coords_note =
        geometry_ && geometry_->complete ? "over the scene's box" : "over this frame's box (cloud loading)";
    const ShownPrediction& p = prediction_;
    if (p.frame && !p.frame->coords.empty()) {
      view.prediction_label = p.label;
      view.predicted = p.frame->coords;
      view.prediction_truth = p.truth;  // computed with the error image, not every frame
      view.error_m = p.error_m;
      view.predicted_tex = &tex_.predicted;
      view.error_tex = p.error_m.empty() ? nullptr : &tex_.error;
      view.median_error_m = p.median_error_m;
    }
    view.prediction_hint =
        ctx_.model_loading
            ? "loading model ..."
            : "Load a model (Training > Model folders, or --model) or start training to see predictions.";
    ui::draw_images_panel(view, images_state_);
    if (images_state_.error_range_changed) refresh_coordinate_images();
  }
  ImGui::End();
}

void BrowseView::draw_view3d(const ui::PanelRect& rect, bool fixed, int flags) {
  ui::place_next_window(rect, fixed);
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(4, 4));
  if (ImGui::Begin("3D view", nullptr, flags)) {
    ui::View3DInfo info;
    info.bounds = coordinate_bounds();
    if (geometry_) info.up = geometry_->up;
    info.cloud_points = renderer_.point_count(ui::PointSlot::kCloud);
    info.frame_points = renderer_.point_count(ui::PointSlot::kFrameGroundTruth);
    info.predicted_points = renderer_.point_count(ui::PointSlot::kFramePredicted);
    if (ctx_.scene && (!geometry_ || !geometry_->complete)) info.status = "loading point cloud ...";
    info.export_note = export_ply_note();
    const ui::View3DAction a = ui::draw_view3d_panel(renderer_, view3d_, info);
    if (a.export_dir) export_ply_to(*a.export_dir);
  }
  ImGui::End();
  ImGui::PopStyleVar();
}

ui::SceneBrowserAction BrowseView::draw_scene_panel(const ui::PanelRect& rect, bool fixed, int flags,
                                                    const std::vector<std::string>& recent_scenes,
                                                    const std::string& open_error) {
  ui::SceneBrowserAction a;
  ui::place_next_window(rect, fixed);
  if (ImGui::Begin("Scene", nullptr, flags)) {
    ui::SceneBrowserView view;
    view.summary = &ctx_.summary;
    view.recent = &recent_scenes;
    view.open_error = open_error;
    const auto& frame = ctx_.frame;
    if (ctx_.requested_frame && (!frame || !(frame->id == *ctx_.requested_frame)))
      view.frame_status = "loading " + ctx_.requested_frame->name() + " ...";
    else if (frame && !frame->error.empty())
      view.frame_status = "cannot show this frame: " + frame->error;
    if (geometry_) {
      char buf[200];
      std::snprintf(buf, sizeof buf, "point cloud: %zu points from %d/%d training frames%s%s", geometry_->point_count(),
                    geometry_->frames_used, geometry_->frames_total, geometry_->complete ? "" : " (loading)",
                    geometry_->frames_skipped ? ", some frames unreadable" : "");
      view.geometry_status = buf;
    } else if (ctx_.scene) {
      view.geometry_status = "point cloud: loading ...";
    }
    for (const FrameId& id : filmstrip_ids_) {
      auto it = thumbnails_.find(id.name());
      view.filmstrip.push_back({id, it == thumbnails_.end() ? nullptr : it->second.get()});
    }
    a = ui::draw_scene_browser(view, ctx_.browser);
    if (a.frame_changed) {
      ctx_.browsed_since_training = true;
      on_frame_selected();
    }
  }
  ImGui::End();
  return a;
}

}  // namespace scr::studio
