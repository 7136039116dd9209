#include "batch/slurm.h"

#include <cctype>
#include <regex>
#include <sstream>

#include "batch/process.h"
#include "core/error.h"
#include "core/options.h"
#include "core/text.h"

namespace scr {
namespace {

// Text that goes on an #SBATCH line as it is: no white space, quotes, '#' or line breaks.
bool plain_token(const std::string& s) {
  for (char c : s)
    if (std::isspace(static_cast<unsigned char>(c)) || c == '"' || c == '\'' || c == '#' || c == '\\') return false;
  return true;
}

}  // namespace

const std::vector<OptionField<SlurmOptions>>& slurm_option_fields() {
  using S = SlurmOptions;
  static const std::vector<OptionField<S>> fields = {
      text_field<S>("partition", "partition", "", &S::partition,
                    "partition of the tasks (\"\" = the cluster's default)"),
      text_field<S>("time", "time", "", &S::time,
                    "time limit of each task: minutes, MM:SS, HH:MM:SS or D-HH[:MM[:SS]] (\"\" = the partition's)"),
      int_field<S>("cpus_per_task", "cpus", "", 1, 4096, &S::cpus_per_task, "CPU cores of each task"),
      text_field<S>("mem", "mem", "", &S::mem, "memory of each task, e.g. 8G (\"\" = the cluster's default)"),
      int_field<S>("gpus", "gpus", "", 0, 64, &S::gpus, "GPUs of each task (--gres=gpu:N; 0 = none)"),
      int_field<S>("max_parallel", "max-parallel", "", 0, 100000, &S::max_parallel,
                   "at most this many tasks at once (0 = as many as the cluster gives)"),
      text_field<S>("job_name", "job-name", "", &S::job_name, "the job's name in squeue"),
      text_field<S>("scr_binary", "scr", "", &S::scr_binary,
                    "the scr the tasks run (\"\" = this one; it must be reachable from the nodes)"),
      number_field<S>("poll_s", "poll", "s", 0.1, 3600, &S::poll_s, "--wait: seconds between two squeue calls"),
  };
  return fields;
}

void SlurmOptions::check() const {
  fields_check(slurm_option_fields(), *this);
  static const std::regex time_re(R"((\d+-)?\d+(:\d+){0,2}|UNLIMITED|INFINITE)");
  check_that(time.empty() || std::regex_match(time, time_re), "time",
             "'" + time + "' is not a Slurm time limit (minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS)");
  static const std::regex mem_re(R"(\d+[KMGT]?)");
  check_that(mem.empty() || std::regex_match(mem, mem_re), "mem",
             "'" + mem + "' is not a Slurm memory size (a number with an optional K, M, G or T, e.g. 8G)");
  static const std::regex name_re(R"([A-Za-z0-9._,+=@-]+)");
  check_that(partition.empty() || std::regex_match(partition, name_re), "partition",
             "'" + partition + "': use letters, digits and . _ , + = @ - only");
  check_that(!job_name.empty() && std::regex_match(job_name, name_re), "job_name",
             "'" + job_name + "': use letters, digits and . _ , + = @ - only");
  check_that(scr_binary.empty() || scr_binary.find('\n') == std::string::npos, "scr_binary", "holds a line break");
  for (const std::string& a : sbatch_args)
    check_that(a.size() > 2 && a.compare(0, 2, "--") == 0 && a.find_first_of("\n\r") == std::string::npos,
               "sbatch_args", "'" + a + "' is not one sbatch option (--NAME[=VALUE], on one line)");
}

Json SlurmOptions::to_json() const {
  Json j = fields_to_json(slurm_option_fields(), *this);
  j["sbatch_args"] = sbatch_args;
  return j;
}

void SlurmOptions::merge_json(const Json& json, const std::string& where) {
  fields_merge_json(slurm_option_fields(), json, *this, where, {"sbatch_args"});
  if (json.contains("sbatch_args")) {
    const Json& a = json.at("sbatch_args");
    if (!a.is_array()) fail(where, "key 'sbatch_args': expected a list of sbatch options");
    sbatch_args.clear();
    for (const Json& x : a) {
      if (!x.is_string()) fail(where, "key 'sbatch_args': " + x.dump() + " is not text");
      sbatch_args.push_back(x.get<std::string>());
    }
  }
}

std::string scene_task_command(const fs::path& scr_binary, const fs::path& out, const std::string& index_expr) {
  return shell_quote(scr_binary.string()) + " bench scenes --out " + shell_quote(out.string()) + " --task-index " +
         index_expr;
}

std::string slurm_array_script(const SlurmOptions& o, const fs::path& out, const std::vector<std::string>& scenes,
                               const fs::path& scr_binary) {
  o.check();
  if (scenes.empty()) fail(out.string(), "no scene for the Slurm array");
  if (!out.is_absolute() || !plain_token(out.string()) || out.string().find('%') != std::string::npos)
    fail(out.string(),
         "the Slurm script's #SBATCH lines cannot hold this path (it must be absolute, without spaces, quotes or "
         "'%'): pick another --out");
  std::ostringstream os;
  os << "#!/bin/bash\n";
  os << "#SBATCH --job-name=" << o.job_name << "\n";
  os << "#SBATCH --array=0-" << scenes.size() - 1;
  if (o.max_parallel > 0) os << "%" << o.max_parallel;
  os << "\n#SBATCH --output=" << (out / "slurm" / "logs" / "task-%A_%a.log").string() << "\n";
  os << "#SBATCH --cpus-per-task=" << o.cpus_per_task << "\n";
  if (!o.mem.empty()) os << "#SBATCH --mem=" << o.mem << "\n";
  if (!o.time.empty()) os << "#SBATCH --time=" << o.time << "\n";
  if (!o.partition.empty()) os << "#SBATCH --partition=" << o.partition << "\n";
  if (o.gpus > 0) os << "#SBATCH --gres=gpu:" << o.gpus << "\n";
  for (const std::string& a : o.sbatch_args) os << "#SBATCH " << a << "\n";
  os << "#\n# Written by `scr bench scenes --slurm` for the plan in " << out.string() << "/plan.json: one array task\n"
     << "# per scene; each runs the command a local run runs for its scene. After the job:\n"
     << "#   scr bench scenes --collect --out " << out.string() << "\n#\n";
  for (size_t i = 0; i < scenes.size(); ++i) os << "#   task " << i << ": " << scenes[i] << "\n";
  os << "set -eu\n";
  os << "echo \"scr bench scenes: task ${SLURM_ARRAY_TASK_ID} of job ${SLURM_ARRAY_JOB_ID} on $(hostname)\"\n";
  os << "exec " << scene_task_command(scr_binary, out, "\"${SLURM_ARRAY_TASK_ID}\"") << "\n";
  return os.str();
}

std::string parse_sbatch_output(const std::string& output) {
  static const std::regex re(R"(\s*(\d+)(;\S+)?\s*)");
  std::smatch m;
  if (!std::regex_match(output, m, re)) fail("sbatch", "unexpected output: '" + output + "' (expected a job id)");
  return m[1];
}

std::string submit_slurm_script(const fs::path& script) {
  const CommandResult r = run_command("sbatch --parsable " + shell_quote(script.string()));
  if (r.status != 0)
    fail("sbatch " + script.string(), "failed (exit status " + std::to_string(r.status) + "): " + r.output);
  // sbatch may print warnings before the id: the id is the last line.
  std::string last = r.output;
  while (!last.empty() && (last.back() == '\n' || last.back() == '\r')) last.pop_back();
  if (size_t nl = last.rfind('\n'); nl != std::string::npos) last = last.substr(nl + 1);
  return parse_sbatch_output(last);
}

std::vector<SlurmTaskState> parse_squeue_output(const std::string& output) {
  std::vector<SlurmTaskState> tasks;
  int n = 0;
  for (const std::string& line : text_lines(output)) {
    ++n;
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    const size_t a = line.find('|'), b = a == std::string::npos ? a : line.find('|', a + 1);
    if (b == std::string::npos || a == 0)
      fail("squeue output line " + std::to_string(n), "'" + line + "' is not ID|STATE|REASON");
    tasks.push_back({line.substr(0, a), line.substr(a + 1, b - a - 1), line.substr(b + 1)});
  }
  return tasks;
}

std::vector<SlurmTaskState> query_slurm_job(const std::string& job_id) {
  const CommandResult r = run_command("squeue -h -r -j " + shell_quote(job_id) + " -o '%i|%T|%R'");
  if (r.status != 0) {
    // A job that ended a while ago is no longer known to squeue: none of its tasks is in the queue.
    if (r.output.find("Invalid job id") != std::string::npos) return {};
    fail("squeue -j " + job_id, "failed (exit status " + std::to_string(r.status) + "): " + r.output);
  }
  std::vector<SlurmTaskState> tasks;
  for (SlurmTaskState& t : parse_squeue_output(r.output)) {
    static const char* kEnded[] = {"COMPLETED", "FAILED",    "CANCELLED", "TIMEOUT",  "OUT_OF_MEMORY",
                                   "NODE_FAIL", "PREEMPTED", "BOOT_FAIL", "DEADLINE", "SPECIAL_EXIT"};
    bool ended = false;
    for (const char* e : kEnded) ended = ended || t.state.rfind(e, 0) == 0;
    if (!ended) tasks.push_back(std::move(t));
  }
  return tasks;
}

std::string describe_task_states(const std::vector<SlurmTaskState>& tasks) {
  if (tasks.empty()) return "none in the queue";
  std::vector<std::pair<std::string, int>> counts;
  for (const SlurmTaskState& t : tasks) {
    bool found = false;
    for (auto& c : counts)
      if (c.first == t.state) ++c.second, found = true;
    if (!found) counts.push_back({t.state, 1});
  }
  std::string s;
  for (const auto& c : counts) s += (s.empty() ? "" : ", ") + std::to_string(c.second) + " " + c.first;
  return s;
}

}  // namespace scr
