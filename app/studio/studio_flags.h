// scr-studio's command line: one table of flags (studio_flags()), each with its help, its default (read from
// the structs' own defaults) and how it sets and reads back its field, parsed by the parser `scr` uses
// (app/common/args.h). --help, the parser and --print-options are all made from that table.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "args.h"
#include "panels/app_shell.h"
#include "studio_context.h"

namespace scr::studio {

// Everything the command line sets.
struct StudioSettings {
  ui::ShellOptions shell;  // window, screenshot, frame rates
  StudioOptions app;       // what the Studio opens and the tools' start-up state
  bool bench = false;      // --bench
  int bench_frames = 300;
  std::string bench_json, state_json;
  std::vector<std::string> input;  // --input STEP, in order (input_script.h)
  bool print_options = false;      // --print-options: print what the flags resolve to (JSON) and exit
  // Which were given (defaults that depend on others: --points with --bench, --max-fps with --screenshot).
  bool points_given = false, fps_given = false, idle_given = false, tool_given = false;
};

struct StudioFlag {
  StudioFlag(const char* name_, std::string value_name_, const char* section_, std::string help_,
             bool repeatable_ = false)
      : name(name_),
        value_name(std::move(value_name_)),
        section(section_),
        help(std::move(help_)),
        repeatable(repeatable_) {}
  const char* name;        // without "--"
  std::string value_name;  // "" for a flag without a value
  const char* section;     // the --help heading
  std::string help;        // with the range where a number has one
  bool repeatable = false;
  std::function<void(StudioSettings&, const std::string& value)> set;  // throws scr::Error or cli::UsageError
  std::function<Json(const StudioSettings&)> get;                      // what --print-options shows
};
const std::vector<StudioFlag>& studio_flags();

// Parses argv into settings (then the rules that tie flags together); throws cli::UsageError naming the
// flag. Returns false after --help (printed).
bool parse_studio_flags(int argc, char** argv, StudioSettings& settings);

// {flag: value} for every flag with a value, and the flags set (what --print-options prints).
Json settings_json(const StudioSettings& settings);

}  // namespace scr::studio
