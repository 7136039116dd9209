// Child processes for the Slurm path (sbatch, squeue): a shell command's exit status and output, shell
// quoting, the program's own path, a program on PATH. Torch-free, POSIX.
#pragma once

#include <optional>
#include <string>

#include "core/fs.h"

namespace scr {

// 'text' for /bin/sh, with every ' written as '\''.
std::string shell_quote(const std::string& text);

struct CommandResult {
  int status = -1;     // the exit status; -1 when it did not exit normally (or could not start)
  std::string output;  // stdout and stderr together
};
// Runs `command_line` with /bin/sh -c; stdin is /dev/null.
CommandResult run_command(const std::string& command_line);

// The running program's own path (/proc/self/exe); throws scr::Error when it cannot be read.
fs::path self_executable();
// The first executable `program` in $PATH; nullopt when none.
std::optional<fs::path> find_on_path(const std::string& program);

}  // namespace scr
