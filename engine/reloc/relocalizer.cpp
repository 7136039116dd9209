#include "reloc/relocalizer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "augment/augment.h"
#include "core/options.h"
#include "core/rng.h"
#include "solver/ransac.h"

namespace scr {

void EvaluationOptions::check() const {
  solver.check();
  grid.check();
  thresholds.check();
  check_range("max_frames", max_frames, 0, 10000000);
  for (double d : coordinate_thresholds_m) check_range("coordinate_thresholds_m", d, 1e-6, 100.0);
}

CoordinatePredictor model_predictor(const Model& model) {
  return [&model](const cv::Mat& color) { return model.predict(color); };
}

ImageCamera camera_for_image(const PinholeCamera& known, const std::string& label, int width, int height) {
  if (width == known.width && height == known.height) return {known, ""};
  ImageCamera c{known.scaled_to(width, height), ""};
  char text[512];
  std::snprintf(text, sizeof text,
                "a %dx%d image; %s is %dx%d (fx %.2f fy %.2f cx %.2f cy %.2f): assumed the same camera scaled to the "
                "image, fx %.2f fy %.2f cx %.2f cy %.2f",
                width, height, label.c_str(), known.width, known.height, known.fx, known.fy, known.cx, known.cy,
                c.camera.fx, c.camera.fy, c.camera.cx, c.camera.cy);
  c.assumed = text;
  return c;
}

LocalizeResult localize_image(const Model& model, const cv::Mat& color, const PinholeCamera& image_camera,
                              const SolverOptions& solver, const GridOptions& grid, uint64_t seed, uint64_t key) {
  FrameInput in;
  in.key = key;
  in.image_camera = image_camera;
  in.color = color;
  FrameRun run = run_frame(in, CoordinateSource{}, model_predictor(model), solver, grid, seed);
  LocalizeResult r;
  r.coords = std::move(run.coords);
  r.coords_camera = run.coords_camera;
  r.correspondences = std::move(run.correspondences);
  r.solver = std::move(run.solver);
  r.network_ms = run.network_ms;
  return r;
}

std::string scene_name_warning(const TrainingScene& trained, const std::string& scene_name) {
  if (trained.name.empty() || trained.name == scene_name) return "";
  return "the model was trained on scene '" + trained.name + "' (its model.json), this scene is '" + scene_name + "'";
}

std::vector<std::string> scene_mismatch_warnings(const TrainingScene& trained, const Scene& scene) {
  std::vector<std::string> warnings;
  if (const std::string w = scene_name_warning(trained, scene.name()); !w.empty()) warnings.push_back(w);
  if (!trained.has_box) return warnings;
  const Eigen::Vector3d margin = 0.1 * (trained.box_max - trained.box_min);
  const Eigen::Vector3d lo = trained.box_min - margin, hi = trained.box_max + margin;
  const std::vector<FrameId>& test = scene.frames(Split::kTest);
  const size_t take = std::min<size_t>(5, test.size());
  int64_t inside = 0, valid = 0;
  for (size_t k = 0; k < take; ++k) {
    const std::optional<Frame> f = scene.load_or_skip(test[take > 1 ? k * (test.size() - 1) / (take - 1) : 0]);
    if (!f) continue;
    for (int v = 0; v < f->coords.rows; v += 4)
      for (int u = 0; u < f->coords.cols; u += 4) {
        if (!f->mask.at<uint8_t>(v, u)) continue;
        const cv::Vec3f& c = f->coords.at<cv::Vec3f>(v, u);
        const Eigen::Vector3d p(c[0], c[1], c[2]);
        ++valid;
        if ((p.array() >= lo.array()).all() && (p.array() <= hi.array()).all()) ++inside;
      }
  }
  if (valid > 0 && 2 * inside < valid) {
    char text[400];
    std::snprintf(text, sizeof text,
                  "%.0f %% of the test frames' scene coordinates lie outside the box of the model's training frames "
                  "(x [%.2f, %.2f], y [%.2f, %.2f], z [%.2f, %.2f] m): a model of another scene, or another world "
                  "frame?",
                  100.0 * (valid - inside) / valid, trained.box_min.x(), trained.box_max.x(), trained.box_min.y(),
                  trained.box_max.y(), trained.box_min.z(), trained.box_max.z());
    warnings.push_back(text);
  }
  return warnings;
}

EvaluationRun evaluate_model(const Scene& scene, const Model& model, const EvaluationOptions& options,
                             const std::function<void(int, int)>& progress, const std::function<bool()>& should_stop,
                             const EvaluatedFrameSink& on_frame) {
  options.check();
  const auto& all = scene.frames(Split::kTest);
  std::vector<FrameId> ids;
  size_t n = all.size();
  size_t take = options.max_frames > 0 ? std::min<size_t>(n, options.max_frames) : n;
  for (size_t k = 0; k < take; ++k) ids.push_back(all[take > 1 ? k * (n - 1) / (take - 1) : 0]);

  // Coordinates are compared at the network's output resolution (its input's over its output stride); the
  // scene is opened at the input's with the same options.
  SceneOptions so = scene.options();
  so.width = model.config().input_width;
  so.height = model.config().input_height;
  Scene at_input = Scene::open(scene.dir(), so);
  const int stride = model.config().output_stride();

  EvaluationRun run;
  run.warnings = scene_mismatch_warnings(model.training_scene(), at_input);
  std::vector<FrameEvaluation> poses;
  run.coordinates = CoordinateAccuracy{};
  bool first = true;
  Rng sampler(options.seed ^ 0x5eed);
  std::vector<double> medians;
  for (size_t i = 0; i < ids.size(); ++i) {
    if (should_stop && should_stop()) break;
    std::optional<Frame> f = at_input.load_or_skip(ids[i]);
    if (!f) continue;
    // The solver sees the original image's camera; the colour at input size is what the network sees.
    PinholeCamera full = scene.full_camera(ids[i]);
    LocalizeResult r =
        localize_image(model, f->color, full, options.solver, options.grid, options.seed, frame_key(ids[i]));
    EvaluatedFrame e;
    e.pose = evaluate_frame(ids[i].name(), r.solver.success, r.solver.world_from_cam, f->world_from_cam,
                            r.solver.inlier_count, r.solver.timings.total_ms + r.network_ms, options.thresholds);
    e.pose.correspondences = r.solver.usable_correspondences;
    e.pose.image = scene.image_name(ids[i]);
    e.network_ms = r.network_ms;
    e.truth_inliers = PnpProblem(r.correspondences, full)
                          .count_inliers(f->world_from_cam.inverse(), options.solver.ransac.inlier_threshold_px);
    // The ground truth where the network predicts (at an output stride: each block's centre).
    if (stride > 1) f->coords = truth_at_stride(*f, stride);
    CoordinateAccuracy acc = coordinate_accuracy(r.coords, f->coords, options.coordinate_thresholds_m);
    if (first) {
      run.coordinates = acc;
      first = false;
    } else {
      run.coordinates.add(acc);
    }
    std::vector<double> errs;
    errs.reserve(f->coords.total());
    for (int v = 0; v < f->coords.rows; ++v)
      for (int u = 0; u < f->coords.cols; ++u) {
        const cv::Vec3f& g = f->coords.at<cv::Vec3f>(v, u);
        const cv::Vec3f& p = r.coords.at<cv::Vec3f>(v, u);
        if (std::isnan(g[0]) || !std::isfinite(p[0])) continue;
        double d = cv::norm(g - p);
        errs.push_back(d);
        if (sampler.uniform() < 0.05) run.coordinate_errors_m.push_back(d);
      }
    e.coord_median_error_m = median(errs);
    medians.push_back(e.coord_median_error_m);
    if (options.keep_coords) {
      e.predicted = r.coords;
      e.truth = f->coords;
    }
    e.coords_camera = r.coords_camera;
    if (on_frame) on_frame(e, r.coords, f->coords);
    poses.push_back(e.pose);
    run.frames.push_back(std::move(e));
    if (progress) progress(static_cast<int>(i + 1), static_cast<int>(ids.size()));
  }
  run.summary = summarize_poses(scene.name(), poses, options.thresholds);
  run.median_coord_error_m = median(medians);
  return run;
}

}  // namespace scr
