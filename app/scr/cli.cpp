#include "cli.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <sstream>

#include "core/fs.h"

namespace scr::cli {

Args::Args(std::string command, std::string summary) : command_(std::move(command)), summary_(std::move(summary)) {
  flag("help", "show this help and exit");
}

// Two options of one name would silently shadow each other (the first wins in get()): a programming error.
void Args::check_new_name(const std::string& name) const {
  for (const Spec& s : specs_)
    if (s.name == name) throw std::logic_error("scr " + command_ + ": option --" + name + " declared twice");
}

Args& Args::flag(const std::string& name, const std::string& help) {
  check_new_name(name);
  specs_.push_back({name, "", help, "", true});
  return *this;
}

Args& Args::option(const std::string& name, const std::string& value_name, const std::string& help,
                   const std::string& default_value) {
  check_new_name(name);
  specs_.push_back({name, value_name, help, default_value, false});
  return *this;
}

Args& Args::positional(const std::string& name, const std::string& help, bool required, bool many) {
  pos_specs_.push_back({name, help, required, many});
  return *this;
}

Args& Args::note(const std::string& text) {
  notes_.push_back(text);
  return *this;
}

const Args::Spec* Args::find(const std::string& name) const {
  for (const Spec& s : specs_)
    if (s.name == name) return &s;
  return nullptr;
}

bool Args::parse(int argc, char** argv) {
  for (int i = 0; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "-h") {  // as --help, in every command
      std::cout << help();
      return false;
    }
    if (a.size() > 2 && a.compare(0, 2, "--") == 0) {
      std::string name = a.substr(2), value;
      bool inline_value = false;
      if (size_t eq = name.find('='); eq != std::string::npos) {
        value = name.substr(eq + 1);
        name = name.substr(0, eq);
        inline_value = true;
      }
      const Spec* s = find(name);
      if (!s) throw UsageError("unknown option --" + name + " (see scr " + command_ + " --help)");
      if (s->is_flag) {
        if (inline_value) throw UsageError("option --" + name + " takes no value");
        values_[name] = "1";
      } else {
        if (!inline_value) {
          if (i + 1 >= argc) throw UsageError("option --" + name + " needs a value <" + s->value_name + ">");
          value = argv[++i];
        }
        values_[name] = value;
      }
      if (name == "help") {
        std::cout << help();
        return false;
      }
    } else {
      positionals_.push_back(a);
    }
  }
  size_t required = 0;
  bool many = false;
  for (const Pos& p : pos_specs_) {
    required += p.required;
    many = many || p.many;
  }
  if (positionals_.size() < required)
    throw UsageError("missing argument <" + pos_specs_[positionals_.size()].name + "> (see scr " + command_ +
                     " --help)");
  if (!many && positionals_.size() > pos_specs_.size())
    throw UsageError("unexpected argument '" + positionals_[pos_specs_.size()] + "' (see scr " + command_ + " --help)");
  return true;
}

bool Args::has(const std::string& name) const { return values_.count(name) > 0; }

std::string Args::get(const std::string& name) const {
  auto it = values_.find(name);
  if (it != values_.end()) return it->second;
  const Spec* s = find(name);
  return s ? s->default_value : "";
}

int Args::get_int(const std::string& name) const {
  std::string v = get(name);
  char* end = nullptr;
  errno = 0;
  long x = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end) throw UsageError("option --" + name + ": '" + v + "' is not an integer");
  if (errno == ERANGE || x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max())
    throw UsageError("option --" + name + ": " + v + " is out of range (at most " +
                     std::to_string(std::numeric_limits<int>::max()) + ")");
  return static_cast<int>(x);
}

uint64_t Args::get_u64(const std::string& name) const {
  std::string v = get(name);
  char* end = nullptr;
  errno = 0;
  unsigned long long x = std::strtoull(v.c_str(), &end, 10);
  if (v.empty() || *end || v[0] == '-')
    throw UsageError("option --" + name + ": '" + v + "' is not a non-negative integer");
  if (errno == ERANGE) throw UsageError("option --" + name + ": " + v + " is out of range (at most 2^64 - 1)");
  return x;
}

double Args::get_double(const std::string& name) const {
  std::string v = get(name);
  char* end = nullptr;
  double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end) throw UsageError("option --" + name + ": '" + v + "' is not a number");
  if (!std::isfinite(x)) throw UsageError("option --" + name + ": " + v + " is out of range (not a finite number)");
  return x;
}

std::pair<int, int> Args::get_size(const std::string& name) const {
  std::string v = get(name);
  if (v.empty()) return {0, 0};
  int w = 0, h = 0;
  char x = 0, extra = 0;
  std::istringstream in(v);
  if (!(in >> w >> x >> h) || (x != 'x' && x != 'X') || (in >> extra) || w <= 0 || h <= 0)
    throw UsageError("option --" + name + ": '" + v + "' is not of the form WxH (e.g. 160x120)");
  return {w, h};
}

std::string Args::help() const {
  std::ostringstream os;
  os << "usage: scr " << command_;
  for (const Pos& p : pos_specs_)
    os << (p.required ? " " : " [") << p.name << (p.many ? "..." : "") << (p.required ? "" : "]");
  os << " [options]\n\n" << summary_ << "\n";
  if (!pos_specs_.empty()) {
    os << "\narguments:\n";
    for (const Pos& p : pos_specs_) os << "  " << p.name << "\n      " << p.help << "\n";
  }
  os << "\noptions:\n";
  for (const Spec& s : specs_) {
    os << "  --" << s.name;
    if (!s.is_flag) os << " " << s.value_name;
    os << "\n      " << s.help;
    if (!s.default_value.empty()) os << " (default: " << s.default_value << ")";
    os << "\n";
  }
  for (const std::string& n : notes_) os << "\n" << n << "\n";
  return os.str();
}

void add_scene_options(Args& args, bool with_resolution) {
  args.option(
          "scene-config", "FILE",
          "scene config JSON (cameras, registration); default <scene>/scr_scene.json if present, else 7-Scenes values")
      .option("registration", "MODE",
              "depth registration: calibrated (7-Scenes default) or none (registered depth); overrides the config")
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
  if (!args.get("resolution").empty()) std::tie(o.width, o.height) = args.get_size("resolution");
  return o;
}

// The solver's options shared by `eval` and `localize`: the fields of solver_fields() (the paper's K, tau, R,
// P, Q and the threads) with the struct's defaults, and the base seed.
void add_solver_options(Args& args) {
  const SolverOptions d;
  for (const SolverField& f : solver_fields()) {
    std::string help = f.help;
    if (f.symbol[0]) help += std::string(" (the paper's ") + f.symbol + ")";
    std::string value_name = f.symbol[0] ? f.symbol : "N";
    if (f.unit[0]) {  // a value with a unit is named by it: --tau PX
      value_name = f.unit;
      for (char& c : value_name) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    }
    args.option(f.flag, value_name, help, f.format(f.get(d)));
  }
  args.option("seed", "N",
              "base seed of the solver (and of the oracle's noise and outliers); a frame's seeds follow from it and "
              "the frame's name",
              "1");
}

SolverOptions solver_options_from(const Args& args) {
  SolverOptions o;
  for (const SolverField& f : solver_fields()) {
    const double v = f.integer ? args.get_int(f.flag) : args.get_double(f.flag);
    try {
      f.set(o, v, std::string("--") + f.flag);
    } catch (const Error& e) {
      throw UsageError(e.what());  // names the flag
    }
  }
  o.check();
  return o;
}

std::vector<CommandEntry>& commands() {
  static std::vector<CommandEntry> list;
  return list;
}

Command::Command(const char* name, const char* summary, CommandFn fn) { commands().push_back({name, summary, fn}); }

}  // namespace scr::cli
