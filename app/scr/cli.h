// `scr`'s shared command-line pieces: the scene and solver options several commands take, and the command
// registry (each cmd_*.cpp registers its commands). The parser itself is app/common/args.h.
#pragma once

#include <string>
#include <vector>

#include "args.h"
#include "data/scene.h"
#include "solver/solver.h"

namespace scr::cli {

// The options every command that reads a scene shares: --scene-config, --registration, --poses, --resolution,
// --cache, --no-cache, --skip-bad-frames.
void add_scene_options(Args& args, bool with_resolution = true);
SceneOptions scene_options_from(const Args& args);

// The solver's options (the paper's K, tau, R, P, Q, threads, seed), shared by localize and eval.
void add_solver_options(Args& args);
SolverOptions solver_options_from(const Args& args);

// `scr localize --model MODEL_DIR IMAGE...` (cmd_net.cpp; only with LibTorch).
int localize_with_model(const Args& args);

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
