// StudioApp (studio_app.h): start-up, opening scenes and models, readiness, the GUI frame, --state-json.
#include "studio_app.h"

#include "core/error.h"
#include "core/log.h"
#include "core/text.h"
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
    : model_worker_([](const ui::ModelRequest& r, const std::function<bool()>&) { return ui::load_model(r); }) {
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
  browse_ = std::make_unique<BrowseView>(ctx_, tools_, *training_);
  for (auto& t : tools_) t->start();  // in list order: training first (--train-config), then the others over it
  if (!o.scene_dir.empty()) open_scene(o.scene_dir);
  browse_->browse_start_frame();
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
  if (browse_->animating()) return true;
  for (const auto& t : tools_)
    if (t->animating()) return true;
  return false;
}

void StudioApp::browse_to(const FrameId& id, bool by_user) {
  if (!select_frame(ctx_.summary, ctx_.browser, id)) return;
  if (by_user) ctx_.browsed_since_training = true;
  browse_->on_frame_selected();
}

void StudioApp::refresh_lines() { browse_->refresh_lines(); }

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
  browse_->on_scene_opened();
}

void StudioApp::take_model() {
  uint64_t v = 0;
  if (model_worker_.version() == model_version_) return;
  auto m = model_worker_.result(&v);
  model_version_ = v;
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
  browse_->on_model_loaded();
}

bool StudioApp::compute_ready() const {
  const StudioOptions& o = ctx_.options;
  if (!o.scene_dir.empty() && !ctx_.scene) return !open_error_.empty();
  if (ctx_.model_loading) return false;  // --model, a dropped or picked model folder
  if (!o.model_dir.empty() && !ctx_.model && ctx_.model_error.empty()) return false;
  if (!browse_->ready()) return false;
  if (!ctx_.scene) return true;  // the tools wait for a scene
  for (const auto& t : tools_)
    if (!t->ready()) return false;
  return true;
}

std::string StudioApp::waiting_for() const {
  std::string w = browse_->waiting_for();
  if (!ctx_.options.model_dir.empty() && !ctx_.model) w += " model";
  for (const auto& t : tools_) w += t->waiting_for();
  return w.empty() ? "nothing" : w;
}

void StudioApp::frame(const ui::FrameTiming& timing) {
  ++frames_;
  if (timing.frame_ms > 0) frame_ms_avg_ = frames_ < 3 ? timing.frame_ms : 0.9 * frame_ms_avg_ + 0.1 * timing.frame_ms;
  ctx_.dt_s = std::min(0.25, timing.interval_ms / 1000.0);
  const bool was_snapshot = browse_->use_snapshot_prediction();
  take_drops();
  browse_->take_results();
  take_model();
  for (auto& t : tools_) t->update();
  ready_ = compute_ready();  // before drawing: what is ready now is what this frame shows
  // --export-ply: "export PLY" pressed once everything asked for is shown; the frame after it is ready.
  if (ready_ && browse_->press_start_export()) ready_ = false;
  browse_->advance(was_snapshot);
  draw_panels();
}

Json StudioApp::state_json() const {
  Json j;
  j["panel"] = ctx_.options.panel.name();
  j["tool"] = ui::tool_info(ctx_.active_tool).name;
  j["source"] = ctx_.source.label();
  browse_->write_state(j);
  write_desktop_state(j);
  if (ctx_.scene) j["ground_truth"] = ctx_.scene->ground_truth().to_json();
  for (const auto& t : tools_) t->write_state(j);
  return j;
}

std::string StudioApp::exit_report() const {
  std::string r;
  for (const auto& t : tools_) r += t->exit_report();
  return r;
}

}  // namespace scr::studio
