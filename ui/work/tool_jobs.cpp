#include "work/tool_jobs.h"

#include <chrono>

#include "core/error.h"
#include "data/image_io.h"
#include "reloc/relocalizer.h"

namespace scr::ui {
namespace {

using Clock = std::chrono::steady_clock;

Scene& open_cached(std::optional<Scene>& scene, const fs::path& dir, const SceneOptions& options, int width,
                   int height) {
  if (!scene || scene->dir() != dir || scene->options().width != width || scene->options().height != height ||
      scene->options().pose_files != options.pose_files) {
    SceneOptions o = options;
    o.width = width;
    o.height = height;
    scene = Scene::open(dir, o);
  }
  return *scene;
}

int index_in(const std::vector<FrameId>& ids, const FrameId& id) {
  for (size_t i = 0; i < ids.size(); ++i)
    if (ids[i] == id) return static_cast<int>(i);
  return -1;
}

}  // namespace

RansacRun run_ransac_request(RansacScenes& scenes, const RansacRequest& r) {
  RansacRun run;
  run.id = r.id;
  run.seed = r.seed;
  run.request_id = r.request_id;
  run.source_label = r.source.label();
  try {
    Scene& native = open_cached(scenes.native, r.scene_dir, r.scene_options, 0, 0);
    run.index = index_in(native.frames(Split::kTest), r.id);
    if (run.index < 0) run.index = index_in(native.frames(Split::kTrain), r.id);
    if (run.index < 0) throw Error(r.id.name() + " is not a frame of this scene");
    run.image_camera = native.full_camera(r.id);
    SolverOptions solver = r.solver;
    solver.trace = true;
    if (r.source.oracle) {
      // As localize_oracle: the frame's ground truth at the scene's resolution.
      Frame f = native.load(r.id);
      run.color = f.color;
      run.world_from_cam_gt = f.world_from_cam;
      take_frame_run(run, run_frame(frame_input(f, run.image_camera), r.source, {}, solver, GridOptions{}, r.seed),
                     solver);
    } else {
      if (!r.model || r.model->empty()) throw Error("no model loaded (load one, or choose ground truth as the source)");
      // As evaluate_model: the colour at the network's input size, the solver on the full-resolution camera.
      Scene& in = open_cached(scenes.at_input, r.scene_dir, r.scene_options, r.model->config().input_width,
                              r.model->config().input_height);
      Frame f = in.load(r.id);
      run.world_from_cam_gt = f.world_from_cam;
      run.color = read_color_image(native.paths(r.id).color);
      take_frame_run(run,
                     run_frame(frame_input(f, run.image_camera), r.source, model_predictor(*r.model), solver,
                               GridOptions{}, r.seed),
                     solver);
    }
  } catch (const std::exception& e) {
    run.error = e.what();
  }
  return run;
}

InspectorRun run_evaluation(const EvaluationRequest& r, const std::function<bool()>& cancelled) {
  InspectorRun out;
  out.request_id = r.request_id;
  out.source_label = r.source.label();
  const auto t0 = Clock::now();
  if (r.cancel) {
    out.error = "cancelled";
    return out;
  }
  try {
    Scene scene = Scene::open(r.scene_dir, r.scene_options);
    out.scene_name = scene.name();
    const std::vector<FrameId>& test = scene.frames(Split::kTest);
    auto progress = [&](int done, int total) {
      if (!r.progress) return;
      r.progress->done = done;
      r.progress->total = total;
    };
    if (r.progress) r.progress->total = static_cast<int>(test.size());
    std::vector<FrameEvaluation> poses;
    if (r.source.oracle) {
      OracleOptions o = oracle_options(r.source, r.solver, r.seed);
      OracleRun run = localize_oracle(scene, o, progress);
      poses = run.evaluations();
      out.rows = rows_from_evaluations(poses, test);
      out.complete = true;
    } else {
      if (!r.model || r.model->empty()) throw Error("no model loaded (load one, or choose ground truth as the source)");
      EvaluationOptions eo;
      eo.solver = r.solver;
      eo.solver.trace = false;
      eo.seed = r.seed;
      eo.max_frames = r.max_frames;
      EvaluationRun run = evaluate_model(scene, *r.model, eo, progress, cancelled);
      for (const EvaluatedFrame& f : run.frames) poses.push_back(f.pose);
      out.rows = rows_from_evaluations(poses, test);
      for (size_t i = 0; i < out.rows.size(); ++i) out.rows[i].coord_median_m = run.frames[i].coord_median_error_m;
      out.coordinate_errors_m = run.coordinate_errors_m;
      out.has_coordinates = true;
      const size_t expected = r.max_frames > 0 ? std::min<size_t>(test.size(), r.max_frames) : test.size();
      out.complete = !cancelled() && run.frames.size() == expected;
    }
    out.summary = summarize_poses(scene.name(), poses);
    out.histograms = error_histograms(poses);
  } catch (const std::exception& e) {
    out.error = e.what();
  }
  out.elapsed_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return out;
}

}  // namespace scr::ui
