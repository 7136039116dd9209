// A small declarative argument parser for `scr` commands: every option is declared with its help text, so
// `scr CMD --help` always lists exactly what the command accepts. Usage errors exit with status 2.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "data/scene.h"
#include "solver/solver.h"

namespace scr::cli {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Args {
 public:
  Args(std::string command, std::string summary);

  Args& flag(const std::string& name, const std::string& help);
  Args& option(const std::string& name, const std::string& value_name, const std::string& help,
               const std::string& default_value = "");
  Args& positional(const std::string& name, const std::string& help, bool required = true, bool many = false);
  Args& note(const std::string& text);  // a paragraph after the option list

  // Returns false if --help was asked for (help was printed to stdout). Throws UsageError otherwise.
  bool parse(int argc, char** argv);

  bool has(const std::string& name) const;         // flag set, or option given on the command line
  std::string get(const std::string& name) const;  // the value, or the declared default
  int get_int(const std::string& name) const;
  double get_double(const std::string& name) const;
  uint64_t get_u64(const std::string& name) const;
  // "WxH" -> (W, H); (0, 0) when the option is empty.
  std::pair<int, int> get_size(const std::string& name) const;
  const std::vector<std::string>& positionals() const { return positionals_; }
  std::string help() const;

 private:
  void check_new_name(const std::string& name) const;
  struct Spec {
    std::string name, value_name, help, default_value;
    bool is_flag = false;
  };
  struct Pos {
    std::string name, help;
    bool required, many;
  };
  const Spec* find(const std::string& name) const;
  std::string command_, summary_;
  std::vector<Spec> specs_;
  std::vector<Pos> pos_specs_;
  std::vector<std::string> notes_;
  std::map<std::string, std::string> values_;
  std::vector<std::string> positionals_;
};

// The options every command that reads a scene shares: --config, --registration, --resolution, --cache,
// --no-cache, --skip-bad-frames.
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
