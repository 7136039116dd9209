#include "eval/frame_pipeline.h"

#include <chrono>
#include <cstdio>

#include "core/error.h"
#include "core/options.h"
#include "core/rng.h"
#include "eval/oracle.h"

namespace scr {
namespace {

uint64_t fnv1a(const std::string& text) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : text) h = (h ^ c) * 0x100000001b3ull;
  return h;
}

}  // namespace

std::string CoordinateSource::label() const {
  if (!oracle) return "model";
  char buf[200];
  if (noise_m > 0)
    std::snprintf(buf, sizeof buf, "ground truth, noise %g px, %g m, %g%% outliers (%s)", noise_px, noise_m,
                  outlier_ratio * 100.0, outlier_mode.c_str());
  else
    std::snprintf(buf, sizeof buf, "ground truth, noise %g px, %g%% outliers (%s)", noise_px, outlier_ratio * 100.0,
                  outlier_mode.c_str());
  return buf;
}

void CoordinateSource::check() const {
  check_range("noise_px", noise_px, 0.0, 1e4);
  check_range("noise_m", noise_m, 0.0, 1e3);
  check_range("outlier_ratio", outlier_ratio, 0.0, 1.0);
  check_that(outlier_mode == "box" || outlier_mode == "shuffle", "outlier_mode",
             "must be box or shuffle, not '" + outlier_mode + "'");
}

uint64_t frame_key(const FrameId& id) { return fnv1a(id.name()); }

FrameSeeds frame_seeds(uint64_t seed, uint64_t key) {
  return {Rng::derive(Rng::derive(seed, 1), key), Rng::derive(Rng::derive(seed, 2), key)};
}

uint64_t image_key(const fs::path& image) {
  const std::string name = image.parent_path().filename().string() + "/" + image.filename().string();
  try {
    return frame_key(FrameId::parse(name));  // a scene's frame: the key scr eval uses for it
  } catch (const std::exception&) {          // not a frame's name (or a number out of range)
    return fnv1a(name);
  }
}

FrameInput frame_input(const Frame& frame, const PinholeCamera& image_camera) {
  FrameInput in;
  in.id = frame.id;
  in.key = frame_key(frame.id);
  in.image_camera = image_camera;
  in.color = frame.color;
  in.coords = frame.coords;
  in.coords_camera = frame.camera;
  return in;
}

FrameRun run_frame(const FrameInput& in, const CoordinateSource& source, const CoordinatePredictor& predict,
                   const SolverOptions& solver, const GridOptions& grid, uint64_t seed) {
  FrameRun run;
  run.seeds = frame_seeds(seed, in.key);
  if (source.oracle) {
    source.check();
    if (in.coords.empty()) throw Error(in.id.name() + ": the ground-truth source needs the frame's scene coordinates");
    run.coords = in.coords;
    run.coords_camera = in.coords_camera;
  } else {
    if (!predict) throw Error(in.id.name() + ": no model to predict scene coordinates with");
    const auto t0 = std::chrono::steady_clock::now();
    run.coords = predict(in.color);
    run.network_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    run.coords_camera = in.image_camera.scaled_to(run.coords.cols, run.coords.rows);
  }
  run.correspondences = grid_correspondences(run.coords, run.coords_camera, in.image_camera, grid);
  for (const Correspondence& c : run.correspondences) run.usable += is_usable(c);
  run.planted.assign(run.correspondences.size(), 0);
  if (source.oracle) {
    const OracleOptions o = oracle_options(source, solver, seed);
    std::vector<Eigen::Vector3d> before;
    for (const Correspondence& c : run.correspondences) before.push_back(c.p_world);
    run.outliers = perturb_correspondences(run.correspondences, o, run.seeds.noise);
    for (size_t i = 0; i < before.size(); ++i)
      run.planted[i] = is_usable(run.correspondences[i]) && run.correspondences[i].p_world != before[i];
  }
  run.solver = solve_pose(run.correspondences, in.image_camera, solver, run.seeds.solver);
  return run;
}

}  // namespace scr
