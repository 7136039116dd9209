#include "studio_app.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/log.h"
#include "recent_scenes.h"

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

// Points of a coordinate image, every `stride`-th pixel, coloured by `color` (same size) or by `fallback`.
void image_points(const cv::Mat& coords, const cv::Mat& color, int max_points, std::vector<float>& xyz,
                  std::vector<uint8_t>& rgb) {
  xyz.clear();
  rgb.clear();
  if (coords.empty()) return;
  const int stride =
      std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(coords.total()) / max_points))));
  const bool has_color = !color.empty() && color.size() == coords.size();
  for (int v = 0; v < coords.rows; v += stride)
    for (int u = 0; u < coords.cols; u += stride) {
      const cv::Vec3f& p = coords.at<cv::Vec3f>(v, u);
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) continue;
      xyz.insert(xyz.end(), {p[0], p[1], p[2]});
      cv::Vec3b c = has_color ? color.at<cv::Vec3b>(v, u) : cv::Vec3b(200, 200, 200);
      rgb.insert(rgb.end(), {c[0], c[1], c[2]});
    }
}

fs::path default_model_dir(const std::string& scene_name) {
  return default_cache_dir() / "studio" / (scene_name + "-model");
}

}  // namespace

StudioApp::StudioApp(StudioOptions options)
    : options_(std::move(options)),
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
      snapshot_worker_([](const std::shared_ptr<const TrainSnapshot>& s, const std::function<bool()>&) {
        ui::PredictedFrame p = ui::localize_coords(s->predicted, s->camera, static_cast<uint64_t>(s->step) + 1);
        p.id = s->frame;
        p.step = s->step;
        p.ground_truth = s->ground_truth;
        return p;
      }),
      model_worker_([](const ui::ModelRequest& r, const std::function<bool()>&) { return ui::load_model(r); }),
      thumb_worker_([](const ui::ThumbnailRequest& r, const std::function<bool()>& cancelled) {
        return ui::load_thumbnails(r, cancelled);
      }),
      aug_worker_(
          [](const ui::AugmentPreviewRequest& r, const std::function<bool()>&) { return ui::make_augment_preview(r); }),
      ransac_worker_(
          [scenes = std::make_shared<ui::RansacScenes>()](const ui::RansacRequest& r, const std::function<bool()>&) {
            return ui::run_ransac_request(*scenes, r);
          }),
      eval_worker_([](const ui::EvaluationRequest& r, const std::function<bool()>& cancelled) {
        return ui::run_evaluation(r, cancelled);
      }) {
  if (options_.recent_file.empty()) options_.recent_file = ui::default_recent_file();
  recent_ = ui::load_recent_scenes(options_.recent_file);
  TrainOptions& t = training_state_.options;
  if (!options_.train_config.empty()) {
    try {
      t.merge_json(load_json_file(options_.train_config), options_.train_config.string());
      training_state_.preset = t.preset == "paper" ? 0 : 1;
    } catch (const std::exception& e) {
      notify(std::string("training config: ") + e.what(), true);
    }
  }
  if (options_.train_steps > 0) t.max_steps = options_.train_steps;
  init_tools();
  if (!options_.train_out.empty())
    std::snprintf(training_state_.out_dir, sizeof training_state_.out_dir, "%s", options_.train_out.c_str());
  if (!options_.scene_dir.empty()) open_scene(options_.scene_dir);
  if (scene_ && !options_.frame.empty()) {
    try {
      if (!select_frame(summary_, browser_, FrameId::parse(options_.frame)))
        notify("--frame " + options_.frame + ": no such frame in this scene", true);
      on_frame_selected();
    } catch (const std::exception& e) {
      notify(std::string("--frame: ") + e.what(), true);
    }
  }
  if (!options_.model_dir.empty()) {
    std::snprintf(training_state_.model_dir, sizeof training_state_.model_dir, "%s", options_.model_dir.c_str());
    model_worker_.request({options_.model_dir, options_.device});
    model_requested_ = true;
  }
  last_snapshot_request_ = Clock::now();
  try {
    cuda_ = cuda_available();
  } catch (const std::exception&) {
    cuda_ = false;
  }
}

StudioApp::~StudioApp() {
  if (live_) live_->stop();
  if (session_) session_->stop();
}

void StudioApp::notify(const std::string& text, bool error) {
  notice_ = text;
  notice_error_ = error;
  if (error) log_warn(text);
}

void StudioApp::open_scene(const std::string& dir_text) {
  std::string dir = dir_text;
  while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
  try {
    if (dir.empty()) throw Error("no folder given");
    if (!fs::is_directory(dir)) throw Error(dir + ": no such folder");
    Scene s = Scene::open(dir);
    scene_.emplace(std::move(s));
  } catch (const std::exception& e) {
    // A bad path is a message in the app (the previous scene, if any, stays open).
    open_error_ = std::string("cannot open scene: ") + e.what();
    log_warn(open_error_);
    return;
  }
  open_error_.clear();
  const std::string old_default = summary_.name.empty() ? "" : default_model_dir(summary_.name).string();
  summary_ = {};
  summary_.path = scene_->dir().string();
  summary_.name = scene_->name();
  summary_.registration = to_string(scene_->config().registration);
  summary_.camera = summarise_camera(scene_->full_camera());
  summary_.train = group_by_sequence(scene_->frames(Split::kTrain));
  summary_.test = group_by_sequence(scene_->frames(Split::kTest));
  summary_.train_frames = static_cast<int>(scene_->frames(Split::kTrain).size());
  summary_.test_frames = static_cast<int>(scene_->frames(Split::kTest).size());
  std::snprintf(browser_.path, sizeof browser_.path, "%s", summary_.path.c_str());
  browser_.split = summary_.train.empty() ? 1 : 0;
  browser_.sequence = browser_.frame = 0;
  if (training_state_.out_dir[0] == 0 || old_default == training_state_.out_dir)
    std::snprintf(training_state_.out_dir, sizeof training_state_.out_dir, "%s",
                  default_model_dir(summary_.name).c_str());
  recent_ = ui::remember_scene(options_.recent_file, recent_, summary_.path);

  reset_tools();
  geometry_.reset();
  frame_.reset();
  requested_frame_.reset();
  prediction_.reset();
  error_m_ = cv::Mat();
  renderer_.set_points(ui::PointSlot::kCloud, {}, {});
  ui::GeometryOptions go;
  go.point_budget = options_.point_budget;
  geometry_worker_.request({scene_->dir(), SceneOptions{}, go});
  geometry_requested_ = true;
  thumbnails_.clear();
  view3d_.reset_requested = true;
  on_frame_selected();
}

void StudioApp::on_frame_selected() {
  std::optional<FrameId> id = selected_frame(summary_, browser_);
  if (!id || !scene_) return;
  if (requested_frame_ && *requested_frame_ == *id) return;
  requested_frame_ = id;
  frame_worker_.request({scene_->dir(), SceneOptions{}, *id});
  if (model_ && !use_snapshot_prediction()) {
    predict_worker_.request({model_, scene_->dir(), SceneOptions{}, *id, 1});
    requested_prediction_ = id;
  }
  request_thumbnails();
}

void StudioApp::request_thumbnails() {
  filmstrip_ids_.clear();
  if (!scene_) return;
  const auto& seqs = browser_.split == 0 ? summary_.train : summary_.test;
  if (browser_.sequence >= static_cast<int>(seqs.size())) return;
  const auto& frames = seqs[browser_.sequence].frames;
  const int n = static_cast<int>(frames.size()), half = 3;
  int first = std::clamp(browser_.frame - half, 0, std::max(0, n - (2 * half + 1)));
  ui::ThumbnailRequest req;
  for (int k = first; k < std::min(n, first + 2 * half + 1); ++k) {
    filmstrip_ids_.push_back(frames[k]);
    if (!thumbnails_.count(frames[k].name())) req.frames.emplace_back(frames[k], scene_->paths(frames[k]).color);
  }
  if (!req.frames.empty()) {
    thumb_worker_.request(req);
    thumbs_requested_ = true;
  }
}

bool StudioApp::use_snapshot_prediction() const { return (session_ && session_->running()) || (!model_ && snapshot_); }

ui::Bounds3 StudioApp::coordinate_bounds() const {
  if (geometry_ && geometry_->complete && geometry_->point_count() > 0) return geometry_->bounds;
  if (frame_ && frame_->frame) return bounds_of_image(frame_->frame->coords);
  return {};
}

void StudioApp::show_frame(std::shared_ptr<const ui::LoadedFrame> f) {
  frame_ = std::move(f);
  if (frame_->frame) {
    color_tex_.upload(frame_->frame->color);
    ui::finite_range(frame_->depth_m, depth_lo_, depth_hi_);
    depth_tex_.upload(ui::colorize(frame_->depth_m, depth_lo_, depth_hi_));
  }
  refresh_coordinate_images();
  refresh_frame_points();
  refresh_lines();
  on_tool_frame_changed();
}

void StudioApp::show_prediction(std::shared_ptr<const ui::PredictedFrame> p, const std::string& label) {
  prediction_ = std::move(p);
  prediction_label_ = label;
  if (!prediction_->error.empty()) notify("prediction: " + prediction_->error, true);
  refresh_coordinate_images();
  refresh_frame_points();
  refresh_lines();
}

void StudioApp::refresh_coordinate_images() {
  const ui::Bounds3 bounds = coordinate_bounds();
  if (frame_ && frame_->frame) gt_tex_.upload(ui::coords_to_rgb(frame_->frame->coords, bounds));
  error_m_ = cv::Mat();
  prediction_truth_ = cv::Mat();
  median_error_m_ = 0;
  if (prediction_ && !prediction_->coords.empty()) {
    pred_tex_.upload(ui::coords_to_rgb(prediction_->coords, bounds));
    prediction_truth_ = prediction_->ground_truth;
    if (prediction_truth_.empty() && frame_ && frame_->frame && frame_->id == prediction_->id)
      cv::resize(frame_->frame->coords, prediction_truth_, prediction_->coords.size(), 0, 0, cv::INTER_NEAREST);
    if (!prediction_truth_.empty()) {
      error_m_ = ui::coordinate_error_m(prediction_->coords, prediction_truth_);
      median_error_m_ = ui::finite_median(error_m_);
      error_tex_.upload(ui::colorize(error_m_, 0.0f, images_state_.error_max_cm / 100.0f));
    }
  }
  upload_augment_tiles();  // the lab's coordinate images use the same box
}

void StudioApp::refresh_frame_points() {
  std::vector<float> xyz;
  std::vector<uint8_t> rgb;
  if (frame_ && frame_->frame) image_points(frame_->frame->coords, frame_->frame->color, 20000, xyz, rgb);
  renderer_.set_points(ui::PointSlot::kFrameGroundTruth, xyz, rgb);
  xyz.clear();
  rgb.clear();
  if (prediction_ && !prediction_->coords.empty())
    image_points(prediction_->coords, ui::coords_to_rgb(prediction_->coords, coordinate_bounds()), 20000, xyz, rgb);
  renderer_.set_points(ui::PointSlot::kFramePredicted, xyz, rgb);
  view3d_.dirty = true;
}

void StudioApp::refresh_lines() {
  ui::LineSet lines;
  const ui::Bounds3 b = coordinate_bounds();
  const float depth = std::max(0.05f, 0.05f * b.diagonal());
  if (geometry_)
    for (const ui::Trajectory& t : geometry_->trajectories)
      ui::add_polyline(lines, t.positions, t.split == Split::kTrain ? ui::Rgb8{80, 140, 255} : ui::Rgb8{255, 170, 60});
  if (frame_ && frame_->frame)
    ui::add_frustum(lines, frame_->frame->world_from_cam, frame_->frame->camera, depth, {60, 235, 90});
  if (prediction_ && prediction_from_snapshot_ && snapshot_ && !(frame_ && frame_->id == snapshot_->frame))
    ui::add_frustum(lines, snapshot_->world_from_cam, snapshot_->camera, depth, {60, 235, 90});
  if (prediction_ && prediction_->pose_found)
    ui::add_frustum(lines, prediction_->world_from_cam, prediction_->image_camera, depth, {255, 60, 60});
  add_tool_lines(lines, depth);
  ui::add_axes(lines, std::max(0.1f, 0.08f * b.diagonal()));
  renderer_.set_lines(lines);
  view3d_.dirty = true;
}

void StudioApp::take_worker_results() {
  uint64_t v = 0;
  // The scene geometry: partial clouds while it loads, then the complete one.
  if (geometry_worker_.version() != geometry_version_) {
    auto g = geometry_worker_.result(&v);
    geometry_version_ = v;
    if (g && scene_) {
      const bool first = !geometry_;
      geometry_ = g;
      renderer_.set_points(ui::PointSlot::kCloud, g->xyz, g->rgb);
      if (!g->error.empty()) notify("point cloud: " + g->error, true);
      if (first || !geometry_->complete) view3d_.reset_requested = true;  // keep the user's orbit afterwards
      refresh_coordinate_images();
      refresh_frame_points();
      refresh_lines();
    }
  } else if (geometry_partial_.version() != partial_version_ && !(geometry_ && geometry_->complete)) {
    auto g = geometry_partial_.take(&v);
    partial_version_ = v;
    if (g && scene_) {
      const bool first = !geometry_;
      geometry_ = g;
      renderer_.set_points(ui::PointSlot::kCloud, g->xyz, g->rgb);
      if (first) view3d_.reset_requested = true;
      refresh_lines();
    }
  }
  if (frame_worker_.version() != frame_version_) {
    auto f = frame_worker_.result(&v);
    frame_version_ = v;
    if (f) show_frame(f);
  }
  const bool snapshot_mode = use_snapshot_prediction();
  if (predict_worker_.version() != predict_version_) {
    auto p = predict_worker_.result(&v);
    predict_version_ = v;
    if (p && !snapshot_mode) {
      prediction_from_snapshot_ = false;
      char label[200];
      std::snprintf(label, sizeof label, "model, %s: %s (%d inliers), net %.0f ms + solver %.0f ms",
                    p->id.name().c_str(), p->pose_found ? "pose found" : p->solver_status.c_str(), p->inliers,
                    p->network_ms, p->solver_ms);
      show_prediction(p, label);
    }
  }
  if (snapshot_worker_.version() != snapshot_pose_version_) {
    auto p = snapshot_worker_.result(&v);
    snapshot_pose_version_ = v;
    if (p && snapshot_mode) {
      prediction_from_snapshot_ = true;
      char label[200];
      std::snprintf(label, sizeof label, "training snapshot, step %lld, %s: %s (%d inliers)",
                    static_cast<long long>(p->step), p->id.name().c_str(),
                    p->pose_found ? "pose found" : p->solver_status.c_str(), p->inliers);
      show_prediction(p, label);
    }
  }
  if (model_worker_.version() != model_version_) {
    auto m = model_worker_.result(&v);
    model_version_ = v;
    if (m) {
      if (!m->error.empty()) {
        model_error_ = m->error;
        notify("model: " + m->error, true);
      } else {
        model_ = m->model;
        model_dir_ = m->dir;
        model_error_.clear();
        ransac_dirty_ = true;
        requested_prediction_.reset();
        if (scene_ && requested_frame_ && !use_snapshot_prediction()) {
          predict_worker_.request({model_, scene_->dir(), SceneOptions{}, *requested_frame_, 1});
          requested_prediction_ = requested_frame_;
        }
      }
    }
  }
  if (thumb_worker_.version() != thumb_version_) {
    auto t = thumb_worker_.result(&v);
    thumb_version_ = v;
    if (t) {
      if (thumbnails_.size() > 256) thumbnails_.clear();
      for (const ui::Thumbnail& th : *t) {
        auto tex = std::make_unique<ui::GlTexture>();
        tex->upload(th.color);
        thumbnails_[th.id.name()] = std::move(tex);
      }
    }
  }
  take_tool_results();
  if (copy_job_.valid() && copy_job_.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
    std::string m = copy_job_.get();
    notify(m, m.rfind("copy checkpoint:", 0) == 0);
  }
}

void StudioApp::drain_training() {
  if (!session_) return;
  while (auto e = session_->poll()) apply_event(history_, *e);
  const auto now = Clock::now();
  if (session_->running() && now - last_snapshot_request_ > std::chrono::seconds(3)) {
    session_->request_snapshot();
    last_snapshot_request_ = now;
  }
  auto s = session_->snapshot();
  if (s && static_cast<uint64_t>(s->step) != session_snapshot_step_) {
    session_snapshot_step_ = static_cast<uint64_t>(s->step);
    snapshot_ = s;
    snapshot_worker_.request(s);
    if (!browsed_since_training_ && select_frame(summary_, browser_, s->frame)) on_frame_selected();
  }
}

void StudioApp::start_training() {
  if (!scene_) {
    notify("training: open a scene first", true);
    return;
  }
  if (session_ && session_->running()) return;
  TrainRequest req;
  req.scene_dir = scene_->dir();
  req.options = training_state_.options;
  req.out_dir = training_state_.out_dir[0] ? fs::path(training_state_.out_dir) : default_model_dir(summary_.name);
  req.resume = training_state_.resume;
  try {
    req.options.check();
    training_device_ = resolve_device(req.options.device);
    session_.reset();
    session_ = std::make_unique<TrainingSession>(req);
    history_ = {};
    snapshot_.reset();
    session_snapshot_step_ = static_cast<uint64_t>(-1);
    session_->start();
    training_started_ = true;
    browsed_since_training_ = false;
    last_snapshot_request_ = Clock::now();
    notify("training into " + req.out_dir.string(), false);
  } catch (const std::exception& e) {
    notify(std::string("training: ") + e.what(), true);
    history_.outcome = std::string("failed: ") + e.what();
  }
}

void StudioApp::stop_training() {
  if (session_) session_->stop();
}

void StudioApp::copy_checkpoint(const std::string& to) {
  if (!session_ || to.empty()) {
    notify("copy checkpoint: give a folder", true);
    return;
  }
  const fs::path from = session_->request().out_dir;
  copy_job_ = std::async(std::launch::async, [from, to]() -> std::string {
    try {
      fs::create_directories(to);
      int n = 0;
      for (const char* name : {"model.json", "weights.pt", "checkpoint.pt", "train_state.json", "metrics.jsonl"})
        if (fs::exists(from / name)) {
          fs::copy_file(from / name, fs::path(to) / name, fs::copy_options::overwrite_existing);
          ++n;
        }
      return "copied " + std::to_string(n) + " files of the latest checkpoint to " + to;
    } catch (const std::exception& e) {
      return std::string("copy checkpoint: ") + e.what();
    }
  });
}

bool StudioApp::compute_ready() const {
  if (!options_.scene_dir.empty() && !scene_) return !open_error_.empty();
  if (scene_) {
    if (!geometry_ || (!geometry_->complete && geometry_->error.empty())) return false;
    if (requested_frame_ && (!frame_ || !(frame_->id == *requested_frame_))) return false;
    for (const FrameId& id : filmstrip_ids_)
      if (!thumbnails_.count(id.name()) && thumb_worker_.busy()) return false;
    // The 3D view (when shown) has drawn all of its cloud for the current view.
    if (view3d_shown() && (view3d_.dirty || !renderer_.complete())) return false;
  }
  if (!options_.model_dir.empty()) {
    if (!model_ && model_error_.empty()) return false;
    if (model_ && !use_snapshot_prediction() && requested_prediction_ &&
        (!prediction_ || prediction_from_snapshot_ || !(prediction_->id == *requested_prediction_)))
      return false;
  }
  if (options_.train && scene_) {
    if (!training_started_) return !history_.outcome.empty();
    if (session_ && session_->running()) return false;
    if (history_.outcome.empty()) return false;
    if (snapshot_ && (snapshot_worker_.busy() || !prediction_ || prediction_->step != snapshot_->step)) return false;
  }
  return tools_ready();
}

std::string StudioApp::waiting_for() const {
  std::string w;
  if (scene_ && (!geometry_ || !geometry_->complete)) w += " point-cloud";
  if (requested_frame_ && (!frame_ || !(frame_->id == *requested_frame_))) w += " frame";
  if (!options_.model_dir.empty() && !model_) w += " model";
  if (session_ && session_->running()) w += " training";
  w += tools_waiting_for();
  return w.empty() ? "nothing" : w;
}

void StudioApp::frame(const ui::FrameTiming& timing) {
  ++frames_;
  if (timing.frame_ms > 0) frame_ms_avg_ = frames_ < 3 ? timing.frame_ms : 0.9 * frame_ms_avg_ + 0.1 * timing.frame_ms;
  last_dt_s_ = std::min(0.25, timing.interval_ms / 1000.0);
  const bool was_snapshot = use_snapshot_prediction();
  take_worker_results();
  drain_training();
  drain_live();
  update_tools();
  if (options_.train && !training_started_ && scene_ && history_.outcome.empty()) start_training();
  ready_ = compute_ready();  // before drawing: what is ready now is what this frame shows
  // Training ended with a model loaded: go back to the model's prediction of the browsed frame.
  if (was_snapshot && !use_snapshot_prediction() && model_ && scene_ && requested_frame_) {
    predict_worker_.request({model_, scene_->dir(), SceneOptions{}, *requested_frame_, 1});
    requested_prediction_ = requested_frame_;
  }
  if (browser_.playing && frame_ && requested_frame_ && frame_->id == *requested_frame_ && ++play_wait_ > 2) {
    play_wait_ = 0;
    const auto& seqs = browser_.split == 0 ? summary_.train : summary_.test;
    if (browser_.sequence < static_cast<int>(seqs.size())) {
      const int n = static_cast<int>(seqs[browser_.sequence].frames.size());
      browser_.frame = n ? (browser_.frame + 1) % n : 0;
      browsed_since_training_ = true;
      on_frame_selected();
    }
  }
  draw_panels();
}

void StudioApp::draw_panels() {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  const float status_h = ImGui::GetFrameHeight() + 4;
  const ui::StudioLayout layout =
      ui::default_layout(vp->WorkPos.x, vp->WorkPos.y, vp->WorkSize.x, vp->WorkSize.y - status_h - 2);
  using Kind = ui::PanelChoice::Kind;
  const bool single = options_.panel.kind != Kind::kAll;
  const ui::PanelRect full{vp->WorkPos.x, vp->WorkPos.y, vp->WorkSize.x, vp->WorkSize.y - status_h - 2};
  const bool always = options_.screenshot || single;
  const ImGuiWindowFlags flags =
      always ? ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse : 0;
  // --panel ransac|inspector|live: the tool with the image panels and the 3D view beside it.
  const bool tool_view = options_.panel.tool_view();
  const ui::ToolLayout tools = ui::tool_layout(full.x, full.y, full.w, full.h);
  auto show = [&](Kind kind) {
    return !single || options_.panel.kind == kind || (tool_view && (kind == Kind::kImages || kind == Kind::k3d));
  };

  if (show(Kind::kScene)) {
    ui::place_next_window(single ? full : layout.scene, always);
    if (ImGui::Begin("Scene", nullptr, flags)) {
      ui::SceneBrowserView view;
      view.summary = &summary_;
      view.recent = &recent_;
      view.open_error = open_error_;
      if (requested_frame_ && (!frame_ || !(frame_->id == *requested_frame_)))
        view.frame_status = "loading " + requested_frame_->name() + " ...";
      else if (frame_ && !frame_->error.empty())
        view.frame_status = "cannot show this frame: " + frame_->error;
      if (geometry_) {
        char buf[200];
        std::snprintf(buf, sizeof buf, "point cloud: %zu points from %d/%d training frames%s%s",
                      geometry_->point_count(), geometry_->frames_used, geometry_->frames_total,
                      geometry_->complete ? "" : " (loading)",
                      geometry_->frames_skipped ? ", some frames unreadable" : "");
        view.geometry_status = buf;
      } else if (scene_) {
        view.geometry_status = "point cloud: loading ...";
      }
      for (const FrameId& id : filmstrip_ids_) {
        auto it = thumbnails_.find(id.name());
        view.filmstrip.push_back({id, it == thumbnails_.end() ? nullptr : it->second.get()});
      }
      ui::SceneBrowserAction a = ui::draw_scene_browser(view, browser_);
      if (a.open) open_scene(*a.open);
      if (a.frame_changed) {
        browsed_since_training_ = true;
        on_frame_selected();
      }
    }
    ImGui::End();
  }

  if (show(Kind::kImages)) {
    ui::place_next_window(single ? (tool_view ? tools.images : full) : layout.images, always);
    if (ImGui::Begin("Images", nullptr, flags)) {
      ui::ImagesView view;
      view.frame_name = requested_frame_ ? requested_frame_->name() : "";
      if (frame_ && frame_->frame) {
        view.frame_name = frame_->id.name();
        view.color = frame_->frame->color;
        view.depth_m = frame_->depth_m;
        view.ground_truth = frame_->frame->coords;
      } else if (frame_ && !frame_->error.empty()) {
        ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.5f, 0.4f, 1.0f));
        ImGui::TextWrapped("%s: %s", frame_->id.name().c_str(), frame_->error.c_str());
        ImGui::PopStyleColor();
      }
      view.color_tex = &color_tex_;
      view.depth_tex = &depth_tex_;
      view.ground_truth_tex = &gt_tex_;
      view.depth_lo_m = depth_lo_;
      view.depth_hi_m = depth_hi_;
      view.coords_note =
          geometry_ && geometry_->complete ? "over the scene's box" : "over this frame's box (cloud loading)";
      if (prediction_ && !prediction_->coords.empty()) {
        view.prediction_label = prediction_label_;
        view.predicted = prediction_->coords;
        view.prediction_truth = prediction_truth_;  // computed with the error image, not every frame
        view.error_m = error_m_;
        view.predicted_tex = &pred_tex_;
        view.error_tex = error_m_.empty() ? nullptr : &error_tex_;
        view.median_error_m = median_error_m_;
      }
      view.prediction_hint =
          model_requested_ && !model_ && model_error_.empty()
              ? "loading model ..."
              : "Load a model (Training > Model folders, or --model) or start training to see predictions.";
      ui::draw_images_panel(view, images_state_);
      if (images_state_.error_range_changed) refresh_coordinate_images();
    }
    ImGui::End();
  }

  if (show(Kind::k3d)) {
    ui::place_next_window(single ? (tool_view ? tools.view3d : full) : layout.view3d, always);
    ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(4, 4));
    if (ImGui::Begin("3D view", nullptr, flags)) {
      ui::View3DInfo info;
      info.bounds = coordinate_bounds();
      if (geometry_) info.up = geometry_->up;
      info.cloud_points = renderer_.point_count(ui::PointSlot::kCloud);
      info.frame_points = renderer_.point_count(ui::PointSlot::kFrameGroundTruth);
      info.predicted_points = renderer_.point_count(ui::PointSlot::kFramePredicted);
      if (scene_ && (!geometry_ || !geometry_->complete)) info.status = "loading point cloud ...";
      ui::draw_view3d_panel(renderer_, view3d_, info);
    }
    ImGui::End();
    ImGui::PopStyleVar();
  }

  // The tools: tabs of one window in the full layout, or one tool filling its place with --panel TOOL.
  if (!single) {
    ui::place_next_window(layout.training, always);
    if (ImGui::Begin("Tools", nullptr, flags)) {
      if (ImGui::BeginTabBar("##tools")) {
        for (const ui::ToolInfo& t : ui::tool_list()) {
          const ImGuiTabItemFlags tf = frames_ <= 1 && options_.tool == t.tool ? ImGuiTabItemFlags_SetSelected : 0;
          if (ImGui::BeginTabItem(t.tab, nullptr, tf)) {
            if (active_tool_ != t.tool) {
              active_tool_ = t.tool;
              refresh_lines();
            }
            draw_tool(t.tool);
            ImGui::EndTabItem();
          }
        }
        ImGui::EndTabBar();
      }
    }
    ImGui::End();
  } else if (options_.panel.kind == Kind::kTool) {
    ui::place_next_window(tool_view ? tools.tool : full, always);
    if (ImGui::Begin(ui::tool_info(options_.panel.tool).title, nullptr, flags)) draw_tool(options_.panel.tool);
    ImGui::End();
  }

  ui::StatusInfo status;
  status.scene = scene_ ? summary_.name : "(no scene)";
  if (model_)
    status.model = model_dir_.filename().string();
  else if (session_)
    status.model = "training run, step " + std::to_string(history_.last_step);
  if (model_)
    status.device = model_->device();
  else if (session_)
    status.device = training_device_;
  else
    status.device = cuda_ ? "cuda available" : "cpu";
  status.frame_ms = frame_ms_avg_;
  if (!open_error_.empty())
    status.message = open_error_;
  else if (frame_ && !frame_->error.empty())
    status.message = frame_->error;
  else if (history_.outcome.rfind("failed", 0) == 0)
    status.message = "training " + history_.outcome;
  else {
    status.message = notice_;
    status.message_is_error = notice_error_;
  }
  ui::draw_status_bar(status);
}

void StudioApp::draw_training_tool() {
  ui::TrainingView view;
  view.has_scene = scene_.has_value();
  view.running = session_ && session_->running();
  view.paused = session_ && session_->state() == Job::State::kPaused;
  view.history = &history_;
  view.model_loading = model_worker_.busy();
  if (model_) {
    char buf[300];
    std::snprintf(buf, sizeof buf, "model: %s (%s, %.2fM parameters, input %dx%d)", model_dir_.c_str(),
                  model_->device().c_str(), model_->parameter_count() / 1e6, model_->config().input_width,
                  model_->config().input_height);
    view.model_status = buf;
  } else {
    view.model_status = view.model_loading     ? "loading model ..."
                        : model_error_.empty() ? "no model loaded"
                                               : "model: " + model_error_;
  }
  if (snapshot_)
    view.snapshot_note = "snapshot: step " + std::to_string(snapshot_->step) + ", " + snapshot_->frame.name();
  view.notice = notice_;
  ui::TrainingAction a = ui::draw_training_panel(view, training_state_);
  if (a.start) start_training();
  if (a.pause && session_) session_->pause();
  if (a.resume && session_) session_->resume();
  if (a.stop && session_) session_->stop();
  if (a.load_model) {
    model_worker_.request({*a.load_model, options_.device});
    model_requested_ = true;
  }
  if (a.copy_checkpoint) copy_checkpoint(*a.copy_checkpoint);
  if (a.show_snapshot_frame && snapshot_ && select_frame(summary_, browser_, snapshot_->frame)) on_frame_selected();
}

}  // namespace scr::studio
