// The command-line parser of both programs (`scr CMD ...` and `scr-studio ...`): every option is declared
// with its help text, so `--help` always lists exactly what is accepted; `-h` is `--help` everywhere (exit 0).
// Usage errors (unknown option, missing value, a number that is not one or is out of range) throw
// UsageError naming the flag; the programs print it and exit with status 2. An options struct's fields
// (core/option_fields.h) become flags with add_field_flags and are read back with apply_field_flags.
#pragma once

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/option_fields.h"

namespace scr::cli {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The project's version (CMake's project version), which `--version` prints in both programs.
const char* version();
// The candidate closest to `name` by edit distance, where it is close enough to be a likely typo (at most 2
// edits, or a third of the name's length) or one is a prefix of the other; "" otherwise. For "did you mean".
std::string closest_name(const std::string& name, const std::vector<std::string>& candidates);

class Args {
 public:
  // `scr <command>`'s options; `program` names the program in the usage line and in messages.
  Args(std::string command, std::string summary, std::string program = "scr");

  Args& flag(const std::string& name, const std::string& help);
  Args& option(const std::string& name, const std::string& value_name, const std::string& help,
               const std::string& default_value = "");
  // An option that may be given many times (get_all has every value, in order).
  Args& repeatable(const std::string& name, const std::string& value_name, const std::string& help);
  Args& positional(const std::string& name, const std::string& help, bool required = true, bool many = false);
  Args& section(const std::string& title);  // a heading before the options declared after it
  Args& note(const std::string& text);      // a paragraph after the option list

  // Returns false if --help or --version was asked for (printed to stdout). Throws UsageError otherwise (an
  // unknown option with "did you mean --X?" where one is close).
  bool parse(int argc, char** argv);

  bool has(const std::string& name) const;                          // flag set, or option given on the command line
  std::string get(const std::string& name) const;                   // the (last) value, or the declared default
  std::vector<std::string> get_all(const std::string& name) const;  // every value given, in order
  int get_int(const std::string& name) const;
  // An integer / a number inside [lo, hi]; otherwise a UsageError naming the flag and the range.
  int get_int(const std::string& name, long lo, long hi) const;
  double get_double(const std::string& name) const;
  double get_double(const std::string& name, double lo, double hi) const;
  uint64_t get_u64(const std::string& name) const;
  // "WxH" -> (W, H); (0, 0) when the option is empty.
  std::pair<int, int> get_size(const std::string& name) const;
  const std::vector<std::string>& positionals() const { return positionals_; }
  std::string help() const;
  std::string program_and_command() const;  // "scr train", "scr-studio"

 private:
  void check_new_name(const std::string& name) const;
  struct Spec {
    std::string name, value_name, help, default_value;
    bool is_flag = false, many = false;
    std::string section;  // the heading it is listed under ("" = the first list)
  };
  struct Pos {
    std::string name, help;
    bool required, many;
  };
  const Spec* find(const std::string& name) const;
  std::string command_, summary_, program_, section_;
  std::vector<Spec> specs_;
  std::vector<Pos> pos_specs_;
  std::vector<std::string> notes_;
  std::map<std::string, std::vector<std::string>> values_;
  std::vector<std::string> positionals_;
};

// The value name and help of a field's flag: "--batch N  images per step (an integer in [1, 4096])".
template <class S>
std::string field_value_name(const OptionField<S>& f) {
  if (f.type == FieldType::kBool) return "0|1";
  if (f.type == FieldType::kText) return *f.choices ? f.choices : "TEXT";
  if (*f.unit) {  // a value with a unit is named by it: --tau PX
    std::string u = f.unit;
    for (char& c : u) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    return u;
  }
  if (*f.symbol) return f.symbol;  // --hypotheses K
  return f.type == FieldType::kDouble ? "X" : "N";
}

// Declares a flag for every field that has one. With `defaults`, --help shows each field's value in it.
template <class S>
void add_field_flags(Args& args, const std::vector<OptionField<S>>& fields, const S* defaults = nullptr) {
  for (const OptionField<S>& f : fields) {
    if (!*f.flag) continue;
    std::string help =
        std::string(f.help) + (*f.symbol ? std::string(" (the paper's ") + f.symbol + ")" : "") + " [" + f.key;
    if (f.is_number() || (f.type == FieldType::kText && !*f.choices)) help += "; " + f.allowed();
    help += "]";
    args.option(f.flag, field_value_name(f), help, defaults ? f.text(*defaults) : "");
  }
}

// Sets every field whose flag was given; a bad value is a UsageError "option --FLAG: ...".
template <class S>
void apply_field_flags(const Args& args, const std::vector<OptionField<S>>& fields, S& s) {
  for (const OptionField<S>& f : fields) {
    if (!*f.flag || !args.has(f.flag)) continue;
    try {
      f.set_text(s, args.get(f.flag), std::string("option --") + f.flag);
    } catch (const Error& e) {
      throw UsageError(e.what());
    }
  }
}

// KEY=VALUE (a field's key or flag) onto `s`; `name` is the flag that carried it ("--train-set").
template <class S>
void apply_field_setting(const std::vector<OptionField<S>>& fields, const std::string& setting, S& s,
                         const std::string& name) {
  const size_t eq = setting.find('=');
  if (eq == std::string::npos || eq == 0) throw UsageError(name + " '" + setting + "': expected KEY=VALUE");
  const std::string key = setting.substr(0, eq);
  const OptionField<S>* f = find_field(fields, key);
  if (!f) {
    std::string keys;
    for (const OptionField<S>& g : fields) keys += (keys.empty() ? "" : ", ") + std::string(g.key);
    throw UsageError(name + " '" + setting + "': no option '" + key + "' (one of " + keys + ")");
  }
  try {
    f->set_text(s, setting.substr(eq + 1), name + " " + key);
  } catch (const Error& e) {
    throw UsageError(e.what());
  }
}

}  // namespace scr::cli
