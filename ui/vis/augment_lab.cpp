#include "vis/augment_lab.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <utility>

#include "core/error.h"
#include "core/rng.h"

namespace scr::ui {

const std::vector<AugmentSlider>& augment_sliders() {
  static const std::vector<AugmentSlider> sliders = [] {
    const AugmentOptions paper;
    // Each slider's member comes from the registry by its key, so key and field cannot disagree.
    auto field = [](const char* key) {
      const OptionField<AugmentOptions>* f = find_field(augment_option_fields(), key);
      if (!f || f->type != FieldType::kDouble) throw std::logic_error(std::string("no augmentation option ") + key);
      return f;
    };
    return std::vector<AugmentSlider>{
        {"translation_x_max", "2D shift x (width)", "2D", field("translation_x_max"), 0.0, 0.5, paper.translation_x_max,
         "+-%.2f"},
        {"translation_y_max", "2D shift y (height)", "2D", field("translation_y_max"), 0.0, 0.5,
         paper.translation_y_max, "+-%.2f"},
        {"rotation_max_deg", "2D rotation (deg)", "2D", field("rotation_max_deg"), 0.0, 180.0, paper.rotation_max_deg,
         "+-%.0f"},
        {"scale_min", "2D scale min", "2D", field("scale_min"), 0.2, 3.0, paper.scale_min, "%.2f"},
        {"scale_max", "2D scale max", "2D", field("scale_max"), 0.2, 3.0, paper.scale_max, "%.2f"},
        {"subpixel_depth_ratio", "2D sub-pixel ratio", "2D", field("subpixel_depth_ratio"), 0.0, 0.2,
         paper.subpixel_depth_ratio, "%.2f"},
        {"angle_min_deg", "3D angle min (deg)", "3D", field("angle_min_deg"), 0.0, 180.0, paper.angle_min_deg, "%.0f"},
        {"angle_max_deg", "3D angle max (deg)", "3D", field("angle_max_deg"), 0.0, 180.0, paper.angle_max_deg, "%.0f"},
        {"translation_min_m", "3D shift min (m)", "3D", field("translation_min_m"), 0.0, 1.0, paper.translation_min_m,
         "%.3f"},
        {"translation_max_m", "3D shift max (m)", "3D", field("translation_max_m"), 0.0, 1.0, paper.translation_max_m,
         "%.3f"},
        {"p_2d", "share 2D", "mix", field("p_2d"), 0.0, 1.0, paper.p_2d, "%.2f"},
        {"p_3d", "share 3D", "mix", field("p_3d"), 0.0, 1.0, paper.p_3d, "%.2f"},
        {"p_original", "share original", "mix", field("p_original"), 0.0, 1.0, paper.p_original, "%.2f"},
    };
  }();
  return sliders;
}

void set_augment_option(AugmentOptions& options, const std::string& key, double value) {
  Json j = options.to_json();
  if (!find_field(augment_option_fields(), key)) {
    std::string keys;
    for (const auto& f : augment_option_fields()) keys += (keys.empty() ? "" : ", ") + std::string(f.key);
    throw Error("augmentation option '" + key + "' does not exist (one of " + keys + ")");
  }
  j[key] = value;
  // A range's other end follows when the new value passes it (as the lab's sliders do).
  static const std::pair<const char*, const char*> kRanges[] = {
      {"scale_min", "scale_max"}, {"angle_min_deg", "angle_max_deg"}, {"translation_min_m", "translation_max_m"}};
  for (const auto& [lo, hi] : kRanges) {
    if (key == lo && j[hi].get<double>() < value) j[hi] = value;
    if (key == hi && j[lo].get<double>() > value) j[lo] = value;
  }
  options = AugmentOptions::from_json(j, "augmentation option " + key);
}

void set_augment_option(AugmentOptions& options, const std::string& text) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) throw Error("'" + text + "': expected KEY=VALUE");
  const std::string key = text.substr(0, eq), v = text.substr(eq + 1);
  char* end = nullptr;
  const double value = std::strtod(v.c_str(), &end);
  if (v.empty() || *end) throw Error("'" + text + "': the value is not a number");
  if (key == "p_2d" || key == "p_3d" || key == "p_original") {
    // One share of the mix: the other two follow (rebalance_mix) so the three still sum to 1.
    if (!(value >= 0.0 && value <= 1.0)) throw Error("'" + text + "': a share must be in [0, 1]");
    AugmentOptions o = options;
    o.*(key == "p_2d"   ? &AugmentOptions::p_2d
        : key == "p_3d" ? &AugmentOptions::p_3d
                        : &AugmentOptions::p_original) = value;
    rebalance_mix(o, key);
    o.check();
    options = o;
    return;
  }
  set_augment_option(options, key, value);
}

void rebalance_mix(AugmentOptions& o, const std::string& changed) {
  double* fixed = changed == "p_2d" ? &o.p_2d : changed == "p_3d" ? &o.p_3d : &o.p_original;
  double* a = fixed == &o.p_2d ? &o.p_3d : &o.p_2d;
  double* b = fixed == &o.p_original ? &o.p_3d : &o.p_original;
  *fixed = std::clamp(*fixed, 0.0, 1.0);
  const double rest = 1.0 - *fixed, sum = *a + *b;
  if (sum > 1e-12) {
    *a = rest * *a / sum;
    *b = rest - *a;
  } else {
    *a = *b = 0.5 * rest;
  }
}

uint64_t preview_sample_seed(uint64_t seed, int k) { return Rng::derive(seed, static_cast<uint64_t>(k)); }

AugmentOptions preview_options(const AugmentOptions& options, PreviewMode mode) {
  AugmentOptions o = options;
  if (mode == PreviewMode::k2d) {
    o.p_2d = 1;
    o.p_3d = o.p_original = 0;
  } else if (mode == PreviewMode::k3d) {
    o.p_3d = 1;
    o.p_2d = o.p_original = 0;
  }
  return o;
}

std::string describe_sample(const AugmentParams& p) {
  char buf[200];
  switch (p.mode) {
    case AugmentMode::k2d:
      std::snprintf(buf, sizeof buf, "2D  t %+.2f %+.2f  rot %+.0f  scale %.2f", p.affine.translation_x,
                    p.affine.translation_y, p.affine.rotation_deg, p.affine.scale);
      break;
    case AugmentMode::k3d:
      std::snprintf(buf, sizeof buf, "3D  turn %.0f deg  move %.0f mm", p.perturb.angle_deg,
                    p.perturb.translation_m * 1000.0);
      break;
    case AugmentMode::kOriginal:
      std::snprintf(buf, sizeof buf, "original");
      break;
  }
  return buf;
}

AugmentPreview make_augment_preview(const AugmentPreviewRequest& r) {
  AugmentPreview out;
  out.options = r.options;
  out.mode = r.mode;
  out.seed = r.seed;
  out.request_id = r.request_id;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    if (!r.frame) throw Error("no frame");
    out.id = r.frame->id;
    const AugmentOptions o = preview_options(r.options, r.mode);
    o.check();
    for (int k = 0; k < r.count; ++k) {
      AugmentResult a = augment_with_params(*r.frame, o, preview_sample_seed(r.seed, k));
      AugmentSample s;
      s.params = a.params;
      s.color = a.frame.color;
      s.coords = a.frame.coords;
      s.mask = a.frame.mask;
      s.label = describe_sample(a.params);
      out.samples.push_back(std::move(s));
    }
  } catch (const std::exception& e) {
    out.samples.clear();
    out.error = e.what();
  }
  out.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

cv::Mat mask_overlay(const cv::Mat& color, const cv::Mat& mask) {
  cv::Mat out = color.clone();
  if (mask.size() != color.size()) return out;
  for (int v = 0; v < out.rows; ++v)
    for (int u = 0; u < out.cols; ++u)
      if (!mask.at<uint8_t>(v, u)) {
        cv::Vec3b& c = out.at<cv::Vec3b>(v, u);
        // Half-way to magenta: unlabelled pixels (no loss on them) stand out on any image.
        c = cv::Vec3b(static_cast<uint8_t>((c[0] + 255) / 2), static_cast<uint8_t>(c[1] / 2),
                      static_cast<uint8_t>((c[2] + 255) / 2));
      }
  return out;
}

Json augment_config_json(const AugmentOptions& options) {
  options.check();
  return Json{{"augment", true}, {"augmentation", options.to_json()}};
}

void save_augment_config(const fs::path& path, const AugmentOptions& options) {
  if (path.empty()) throw Error("save augmentation: no file name given");
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  save_json_file(path, augment_config_json(options));
}

}  // namespace scr::ui
