// `scr`'s shared command-line pieces: the scene and solver options several commands take, and the command
// registry (each cmd_*.cpp registers its commands). The parser itself is app/common/args.h.
#pragma once

#include <string>
#include <vector>

#include "args.h"
#include "data/scene.h"
#include "export/pose_files.h"
#include "solver/solver.h"

namespace scr::cli {

// The options every command that reads a scene shares: --scene-config, --registration, --poses, --resolution,
// --cache, --no-cache, --skip-bad-frames.
void add_scene_options(Args& args, bool with_resolution = true);
SceneOptions scene_options_from(const Args& args);

// The solver's options (the paper's K, tau, R, P, Q, threads, seed), shared by localize and eval.
void add_solver_options(Args& args);
SolverOptions solver_options_from(const Args& args);

// --poses-format LIST (scr eval, scr localize): which pose files --out gets (eval/report.h write_pose_files).
extern const char* const kPosesFormatHelp;
PoseFormats pose_formats_from(const Args& args);  // a bad list is a UsageError

// `scr localize --model MODEL_DIR IMAGE...` (cmd_net.cpp; only with LibTorch).
int localize_with_model(const Args& args);
// `scr export cloud --source predicted`: the scene coordinates --model (--device, --precision) predicts from
// the frame's colour image, at the network's size (cmd_net.cpp; only with LibTorch).
cv::Mat predict_frame_coords(const Args& args, const Frame& frame);

// Command registry: each cmd_*.cpp registers its commands with a static Command object.
using CommandFn = int (*)(int argc, char** argv);
struct Command {
  Command(const char* name, const char* summary, CommandFn fn);
};
struct CommandEntry {
  std::string name, summary;
  CommandFn fn;
};
std::vector<CommandEntry>& commands();

}  // namespace scr::cli
