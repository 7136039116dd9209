// One frame through the second stage, the one function every caller runs a frame with (scr eval and its
// subsets, the training's validation, scr localize, localize --oracle, each Studio tool): scene coordinates
// from a source -> the grid of 2D-3D correspondences -> RANSAC + PnP. The source is a network's prediction
// from the colour image (a predictor function: the network itself lives in engine/net, above this module) or
// the frame's ground truth with planted noise and gross outliers (the oracle). Every random draw of a
// frame's run follows from a base seed and the frame's identity (frame_seeds), never from the frame's
// position in whatever set of frames is run, so a frame gets the same pose, bit for bit, wherever it is run.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/fs.h"
#include "data/frame.h"
#include "geometry/camera.h"
#include "solver/correspondences.h"
#include "solver/solver.h"

namespace scr {

// Where a frame's scene coordinates come from.
struct CoordinateSource {
  bool oracle = false;               // false: a network's prediction; true: the frame's ground truth
  double noise_px = 0;               // oracle: Gaussian pixel noise (sigma), original image pixels (--noise-px)
  double noise_m = 0;                // oracle: Gaussian noise (sigma, per axis) on the scene points, metres
  double outlier_ratio = 0;          // oracle: share of the usable correspondences made gross outliers
  std::string outlier_mode = "box";  // oracle: box | shuffle (perturb_correspondences, eval/oracle.h)
  std::string label() const;         // "model" / "ground truth, noise 2 px, 30% outliers (box)"
  void check() const;                // throws scr::Error naming the field
};

// The seed rule. The key of a frame is a 64-bit hash (FNV-1a) of its name ("seq-03/frame-000005"); a run
// with base seed S draws the oracle's noise and outliers from derive(derive(S, 1), key) and the solver's
// hypotheses from derive(derive(S, 2), key), for either source.
struct FrameSeeds {
  uint64_t noise = 0;
  uint64_t solver = 0;
};
uint64_t frame_key(const FrameId& id);
FrameSeeds frame_seeds(uint64_t seed, uint64_t key);
// The key of an image given by path (scr localize): its frame's key when it is named like a frame inside a
// sequence folder (".../seq-03/frame-000005.color.png" -> frame_key of seq-03/frame-000005, so that a
// scene's frame gets the pose scr eval gives it); otherwise the hash of "<folder>/<file name>".
uint64_t image_key(const fs::path& image);

// Colour image (CV_8UC3 RGB, any size) -> scene coordinates (CV_32FC3, world metres, NaN invalid) at the
// predictor's resolution (scr::Model::predict).
using CoordinatePredictor = std::function<cv::Mat(const cv::Mat& color)>;

struct FrameInput {
  FrameId id;                   // the frame's identity (seeds)
  uint64_t key = 0;             // its key: frame_key(id), or image_key for an image outside a scene
  PinholeCamera image_camera;   // the original image's intrinsics: the correspondences' pixel units (tau)
  cv::Mat color;                // network source: the colour image the network sees
  cv::Mat coords;               // oracle source: the ground truth (CV_32FC3, NaN invalid) ...
  PinholeCamera coords_camera;  // ... and its intrinsics (image_camera scaled to its size)
};
// A scene frame's input (key = frame_key(frame.id)): `frame` as Scene::load gives it at some resolution
// (its colour for the network, its coordinates for the oracle), `image_camera` the scene's full_camera(id).
FrameInput frame_input(const Frame& frame, const PinholeCamera& image_camera);

struct FrameRun {
  cv::Mat coords;                               // the source's scene coordinates
  PinholeCamera coords_camera;                  // their intrinsics
  std::vector<Correspondence> correspondences;  // the grid the solver saw (pixels in original-image units)
  std::vector<uint8_t> planted;                 // oracle: 1 where the scene point moved (an outlier; noise_m)
  int usable = 0;                               // usable correspondences before the oracle's outliers
  int outliers = 0;                             // oracle: how many were made gross outliers
  SolverResult solver;                          // pose, inliers, status, timings (trace if asked)
  double network_ms = 0;                        // the predictor's time (with resizing)
  FrameSeeds seeds;
};

// Runs one frame: the source's coordinates (the predictor on in.color, or in.coords with the oracle's noise
// and outliers), the grid, the solver with frame_seeds(seed, ...) of in.key. `predict` is needed for the
// network source only.
FrameRun run_frame(const FrameInput& in, const CoordinateSource& source, const CoordinatePredictor& predict,
                   const SolverOptions& solver, const GridOptions& grid, uint64_t seed);

}  // namespace scr
