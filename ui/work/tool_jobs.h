// The background work of the Studio's tools, as plain functions from a request to a result (ui/work/latest_worker.h
// runs them): one frame through the solver with its trace for the RANSAC player, and the evaluation of the
// whole test split for the failure inspector. Both take the same path as the CLI (`scr eval`, `scr localize
// --oracle`), so a frame's result in the Studio is the CLI's. Errors come back as text, never as exceptions.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <optional>

#include "data/scene.h"
#include "net/model.h"
#include "vis/inspector_table.h"
#include "vis/ransac_trace.h"

namespace scr::ui {

struct RansacRequest {
  std::shared_ptr<const Model> model;  // the model source's network (unused for the oracle)
  fs::path scene_dir;
  SceneOptions scene_options;  // as the Studio opened the scene (its pose files); resolution replaced
  FrameId id;
  CoordinateSource source;
  SolverOptions solver;  // K, tau, R, P, Q (trace is switched on)
  uint64_t seed = 1;     // the base seed (the frame's seeds follow from it and the frame: frame_seeds)
  uint64_t request_id = 0;
};

// Model source: the frame's colour at the model's input size (as evaluate_model loads it) through the network,
// the grid, the solver. Oracle source: the frame's ground truth at the scene's resolution with the oracle's
// noise and outliers (as localize_oracle). Both through the engine's run_frame (eval/frame_pipeline.h). The
// run's index is the frame's position in the test split (or, for a training frame, in the training split), for
// display. `scenes` caches the opened scenes between calls (native, input size).
struct RansacScenes {
  std::optional<Scene> native, at_input;
};
RansacRun run_ransac_request(RansacScenes& scenes, const RansacRequest& request);

struct JobProgress {
  std::atomic<int> done{0}, total{0};
};

struct EvaluationRequest {
  std::shared_ptr<const Model> model;
  fs::path scene_dir;
  SceneOptions scene_options;  // as the Studio opened the scene (its pose files)
  CoordinateSource source;
  SolverOptions solver;
  uint64_t seed = 1;
  int max_frames = 0;  // model: 0 = every test frame (evaluate_model's max_frames)
  std::shared_ptr<JobProgress> progress;
  uint64_t request_id = 0;
  bool cancel = false;  // a request that only ends the running one (its result says "cancelled")
};

// evaluate_model (model) or localize_oracle (oracle) over the test split; `cancelled` ends a model run early.
InspectorRun run_evaluation(const EvaluationRequest& request, const std::function<bool()>& cancelled);

}  // namespace scr::ui
