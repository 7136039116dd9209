// The augmentation lab: samples of the shown frame under the lab's ranges (ui/vis/augment_lab.h computes them on
// a worker), "Use for training" and "Save" of those ranges.
#include <imgui.h>

#include "core/error.h"
#include "data/coordinate_cache.h"
#include "panels/augment_panel.h"
#include "studio_tool.h"
#include "vis/augment_lab.h"
#include "vis/image_vis.h"
#include "work/latest_worker.h"

namespace scr::studio {
namespace {

class AugmentTool final : public StudioTool {
 public:
  explicit AugmentTool(StudioContext& ctx)
      : StudioTool(ctx), worker_([](const ui::AugmentPreviewRequest& r, const std::function<bool()>&) {
          return ui::make_augment_preview(r);
        }) {}

  ui::Tool id() const override { return ui::Tool::kAugment; }

  void start() override {
    const AugmentLabOptions& o = ctx_.options.augment;
    state_.options = ctx_.train_options.augmentation;  // after --train-config
    for (const std::string& setting : o.settings) {
      try {
        ui::set_augment_option(state_.options, setting);
      } catch (const std::exception& e) {  // valid over the cpu preset (main checks) but not over this config's
        ctx_.notify("--aug " + setting + ": " + e.what(), true);
      }
    }
    state_.seed = o.seed;
    state_.count = o.count;
    state_.mode = o.mode;
    state_.mask_overlay = o.mask;
    const fs::path save_path = o.save.empty() ? default_cache_dir() / "studio" / "augmentation.json" : o.save;
    std::snprintf(state_.save_path, sizeof state_.save_path, "%s", save_path.c_str());
    if (o.use) use_for_training("the training panel's options use these ranges");
    if (!o.save.empty()) save(o.save, "saved " + o.save.string(), false);
  }

  void on_scene_opened() override {
    preview_.reset();
    dirty_ = true;
    floor_ = request_id_;  // results of earlier requests belong to the old scene
  }
  void on_frame_shown() override { dirty_ = true; }
  void on_bounds_changed() override { upload_tiles(); }

  void update() override {
    uint64_t v = 0;
    if (worker_.version() != version_) {
      auto p = worker_.result(&v);
      version_ = v;
      if (p && p->request_id > floor_) {
        preview_ = p;
        upload_tiles();
      }
    }
    if (shown() && dirty_ && has_frame()) request_preview();
  }

  void draw() override {
    ui::AugmentLabView view;
    if (has_frame()) {
      view.frame_name = ctx_.frame->id.name();
      view.image_width = ctx_.frame->frame->width();
      view.image_height = ctx_.frame->frame->height();
    }
    if (preview_) {
      for (size_t k = 0; k < preview_->samples.size() && k < color_tex_.size(); ++k) {
        const ui::AugmentSample& s = preview_->samples[k];
        view.tiles.push_back({color_tex_[k].get(), coords_tex_[k].get(), s.label, s.params.mode});
        view.image_width = s.color.cols;
        view.image_height = s.color.rows;
      }
      view.error = preview_->error;
    }
    view.busy = worker_.busy();
    view.notice = notice_;
    const TrainOptions& t = ctx_.train_options;
    view.training_matches = t.augment && t.augmentation.to_json() == state_.options.to_json();
    drawn_.clear();
    const ui::AugmentLabAction a = ui::draw_augment_lab(view, state_, &drawn_);
    if (a.changed) request_preview();
    if (a.overlay_changed) upload_tiles();
    if (a.use_for_training) {
      use_for_training("the training panel's options now use these ranges (Start uses them)");
      ctx_.train_options.preset = "custom";
    }
    if (a.save)
      save(*a.save, "saved " + *a.save + "  (scr train --scene DIR --out MODEL --config " + *a.save + ")", true);
  }

  bool ready() const override {
    if (!ctx_.scene || !shown() || !has_frame()) return true;
    return !dirty_ && preview_ && preview_->request_id == request_id_;
  }
  std::string waiting_for() const override { return shown() && worker_.busy() ? " augmentation-preview" : ""; }

  void write_state(Json& j) const override {
    Json a;
    a["options"] = state_.options.to_json();
    a["seed"] = state_.seed;
    a["count"] = state_.count;
    a["mode"] = state_.mode;
    a["mask_overlay"] = state_.mask_overlay;
    a["training_augment"] = ctx_.train_options.augment;
    a["training_augmentation"] = ctx_.train_options.augmentation.to_json();
    a["notice"] = notice_;
    Json samples = Json::array();
    if (preview_) {
      a["frame"] = preview_->id.name();
      a["preview_seed"] = preview_->seed;
      a["error"] = preview_->error;
      for (size_t k = 0; k < preview_->samples.size(); ++k) {
        const ui::AugmentSample& s = preview_->samples[k];
        Json sj = {{"mode", to_string(s.params.mode)},
                   {"params", s.params.to_json()},
                   {"label", s.label},
                   {"seed", ui::preview_sample_seed(preview_->seed, static_cast<int>(k))}};
        if (k < drawn_.size()) {
          sj["color_rect"] = rect_json(drawn_[k].color);
          sj["coords_rect"] = rect_json(drawn_[k].coords);
          sj["scale"] = drawn_[k].scale;
        }
        samples.push_back(sj);
      }
    }
    a["samples"] = samples;
    j["augment"] = a;
  }

 private:
  bool has_frame() const { return ctx_.frame && ctx_.frame->frame; }

  void request_preview() {
    dirty_ = false;
    if (!has_frame()) return;
    ui::AugmentPreviewRequest r;
    r.frame = std::shared_ptr<const Frame>(ctx_.frame, &*ctx_.frame->frame);
    r.options = state_.options;
    r.mode = static_cast<ui::PreviewMode>(state_.mode);
    r.seed = state_.seed;
    r.count = state_.count;
    r.request_id = ++request_id_;
    worker_.request(std::move(r));
  }

  void upload_tiles() {
    if (!preview_) return;
    const auto& samples = preview_->samples;
    while (color_tex_.size() < samples.size()) {
      color_tex_.push_back(std::make_unique<ui::GlTexture>());
      coords_tex_.push_back(std::make_unique<ui::GlTexture>());
    }
    for (size_t k = 0; k < samples.size(); ++k) {
      const ui::AugmentSample& s = samples[k];
      color_tex_[k]->upload(state_.mask_overlay ? ui::mask_overlay(s.color, s.mask) : s.color);
      coords_tex_[k]->upload(ui::coords_to_rgb(s.coords, ctx_.coordinate_bounds));
    }
  }

  void use_for_training(const std::string& notice) {
    ctx_.train_options.augmentation = state_.options;
    ctx_.train_options.augment = true;
    notice_ = notice;
  }

  void save(const fs::path& path, const std::string& done, bool tell) {
    try {
      ui::save_augment_config(path, state_.options);
      notice_ = done;
      if (tell) ctx_.notify(notice_, false);
    } catch (const std::exception& e) {
      notice_ = std::string("save: ") + e.what();
      ctx_.notify(notice_, true);
    }
  }

  ui::AugmentLabState state_;
  ui::LatestWorker<ui::AugmentPreviewRequest, ui::AugmentPreview> worker_;
  uint64_t version_ = 0, request_id_ = 0, floor_ = 0;  // results up to floor_ belong to a closed scene
  bool dirty_ = true;
  std::shared_ptr<const ui::AugmentPreview> preview_;
  std::vector<std::unique_ptr<ui::GlTexture>> color_tex_, coords_tex_;
  std::vector<ui::AugmentTileRects> drawn_;
  std::string notice_;
};

}  // namespace

std::unique_ptr<StudioTool> make_augment_tool(StudioContext& ctx) { return std::make_unique<AugmentTool>(ctx); }

}  // namespace scr::studio
