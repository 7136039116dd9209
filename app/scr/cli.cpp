#include "cli.h"

#include <cctype>

#include "core/error.h"
#include "core/fs.h"

namespace scr::cli {

void add_scene_options(Args& args, bool with_resolution) {
  args.option(
          "scene-config", "FILE",
          "scene config JSON (cameras, registration); default <scene>/scr_scene.json if present, else 7-Scenes values")
      .option("registration", "MODE",
              "depth registration: calibrated (7-Scenes default) or none (registered depth); overrides the config")
      .repeatable("poses", "FILE",
                  "ground-truth poses from a pose file ('image qw qx qy qz tx ty tz [f]', world-to-camera, the colour "
                  "camera: the pseudo ground truth's dslam/sfm files) instead of the dataset's, for training and "
                  "evaluation; f replaces the focal length; frames it does not name are left out; repeat for a "
                  "training and a test file; overrides the config's \"poses\"")
      .option("cache", "DIR", "cache directory for scene coordinates", default_cache_dir().string())
      .flag("no-cache", "do not read or write the scene-coordinate cache")
      .flag("skip-bad-frames", "warn about a bad frame (or a missing sequence) and go on instead of failing");
  if (with_resolution)
    args.option("resolution", "WxH",
                "resample images, coordinates and intrinsics to WxH (e.g. 160x120); default native");
}

SceneOptions scene_options_from(const Args& args) {
  SceneOptions o;
  o.config_file = args.get("scene-config");
  o.registration = args.get("registration");
  o.cache_dir = args.get("cache");
  o.use_cache = !args.has("no-cache");
  o.skip_bad_frames = args.has("skip-bad-frames");
  for (const std::string& p : args.get_all("poses")) o.pose_files.push_back(p);
  if (!args.get("resolution").empty()) std::tie(o.width, o.height) = args.get_size("resolution");
  return o;
}

const char* const kPosesFormatHelp =
    "with --out: the pose files, comma-separated: visloc (poses.txt, name qw qx qy qz tx ty tz, world-to-camera), "
    "tum (tum/<sequence>.txt: timestamp tx ty tz qx qy qz qw, camera-to-world, time stamp = frame number; and "
    "tum/<sequence>.gt.txt, the ground truth), colmap (colmap/cameras.txt, images.txt, points3D.txt: a COLMAP text "
    "model); all = the three (docs/exports.md)";

PoseFormats pose_formats_from(const Args& args) {
  try {
    return PoseFormats::parse(args.get("poses-format"));
  } catch (const Error& e) {
    throw UsageError(e.what());
  }
}

// The solver's options shared by `eval` and `localize`: the fields of solver_fields() (the paper's K, tau, R,
// P, Q, the draw cap, the threads and the refinement's Levenberg-Marquardt) with the structs' defaults, and
// the base seed.
void add_solver_options(Args& args) {
  const SolverOptions d;
  add_field_flags(args, solver_fields(), &d);
  args.option("seed", "N",
              "base seed of the solver (and of the oracle's noise and outliers); a frame's seeds follow from it and "
              "the frame's name",
              "1");
}

SolverOptions solver_options_from(const Args& args) {
  SolverOptions o;
  apply_field_flags(args, solver_fields(), o);  // a bad value is a usage error naming the flag
  o.check();
  return o;
}

std::vector<CommandEntry>& commands() {
  static std::vector<CommandEntry> list;
  return list;
}

Command::Command(const char* name, const char* summary, CommandFn fn) { commands().push_back({name, summary, fn}); }

}  // namespace scr::cli
