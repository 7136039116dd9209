// An options struct's fields, each named once: its config key, its command-line flag, unit, help and allowed
// range (numbers) or choices (text), and the member it is. The JSON configs, `scr`'s and `scr-studio`'s
// flags and the Studio's editors are all made from one such list per struct (train_option_fields(),
// augment_option_fields(); the solver's is solver_fields()), so a name, a default or a range is written once.
//
// Reading is strict: an integer field takes only an integral number inside its range (not 640.9, not true,
// not 1e20), a number field only a finite number, a flag only true / false, a text field only one of its
// choices. Every error names the field (or the flag, or the file) and what it allows.
#pragma once

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/json_io.h"

namespace scr {

enum class FieldType { kInt, kU64, kDouble, kBool, kText };

// A number for messages: integers as integers (2000000000, not 2e+09), others with 6 significant digits.
inline std::string format_number(double v) {
  if (std::isfinite(v) && v == std::floor(v) && std::abs(v) < 1e15) return std::to_string(static_cast<long long>(v));
  if (std::isfinite(v) && v == std::floor(v) && v > 0 && v < 18446744073709551616.0)  // below 2^64: all digits
    return std::to_string(static_cast<unsigned long long>(v));
  std::ostringstream os;
  os << v;
  return os.str();
}

template <class S>
struct OptionField {
  const char* key;   // config / JSON / KEY=VALUE name, e.g. "batch_size"
  const char* flag;  // `scr`'s flag without "--", e.g. "batch"; "" when the field has none
  const char* unit;  // "m", "px", "deg", "" when none
  const char* help;
  FieldType type;
  double lo = 0, hi = 0;     // numbers: the allowed range, inclusive
  const char* choices = "";  // text: "step|cosine" ("" = any text)
  int S::*int_field = nullptr;
  uint64_t S::*u64_field = nullptr;
  double S::*double_field = nullptr;
  bool S::*bool_field = nullptr;
  std::string S::*text_field = nullptr;

  bool is_number() const { return type == FieldType::kInt || type == FieldType::kU64 || type == FieldType::kDouble; }

  // The value as text ("256", "0.0001", "true", "cosine"): what --help prints as the default.
  std::string text(const S& s) const {
    std::ostringstream os;
    switch (type) {
      case FieldType::kInt:
        return std::to_string(s.*int_field);
      case FieldType::kU64:
        return std::to_string(s.*u64_field);
      case FieldType::kDouble:
        os << s.*double_field;
        return os.str();
      case FieldType::kBool:
        return s.*bool_field ? "true" : "false";
      case FieldType::kText:
        return s.*text_field;
    }
    return "";
  }

  Json json(const S& s) const {
    switch (type) {
      case FieldType::kInt:
        return s.*int_field;
      case FieldType::kU64:
        return s.*u64_field;
      case FieldType::kDouble:
        return s.*double_field;
      case FieldType::kBool:
        return s.*bool_field;
      case FieldType::kText:
        return s.*text_field;
    }
    return nullptr;
  }

  // What the field allows, for messages: "an integer in [1, 4096]", "one of step, cosine".
  std::string allowed() const {
    std::ostringstream os;
    switch (type) {
      case FieldType::kInt:
      case FieldType::kU64:
        os << "an integer in [" << format_number(lo) << ", " << format_number(hi) << "]";
        break;
      case FieldType::kDouble:
        os << "a number in [" << format_number(lo) << ", " << format_number(hi) << "]";
        break;
      case FieldType::kBool:
        os << "true or false";
        break;
      case FieldType::kText: {
        if (!*choices) return "text";
        std::string c = choices;
        for (size_t p; (p = c.find('|')) != std::string::npos;) c.replace(p, 1, ", ");
        os << "one of " << c;
        break;
      }
    }
    return os.str();
  }

  // Sets the field from a number (integers must be integral); throws Error "<name>: ..." outside the range.
  void set_number(S& s, double v, const std::string& name) const {
    if (!std::isfinite(v) || v < lo || v > hi ||
        ((type == FieldType::kInt || type == FieldType::kU64) && v != std::floor(v))) {
      throw Error(name + ": " + format_number(v) + " is out of range (expected " + allowed() + ")");
    }
    if (type == FieldType::kInt) s.*int_field = static_cast<int>(v);
    if (type == FieldType::kU64) s.*u64_field = static_cast<uint64_t>(v);  // (integral, inside [lo, hi])
    if (type == FieldType::kDouble) s.*double_field = v;
  }

  void set_u64(S& s, uint64_t x, bool overflow, const std::string& name) const {
    if (overflow || static_cast<double>(x) < lo || static_cast<double>(x) > hi)
      throw Error(name + ": " + (overflow ? std::string("the value") : std::to_string(x)) +
                  " is out of range (expected " + allowed() + ")");
    s.*u64_field = x;
  }

  // Parses `text` as the command line and KEY=VALUE settings give it; throws Error "<name>: ..." naming
  // what is wrong (`name` is the flag or key the user typed).
  void set_text(S& s, const std::string& t, const std::string& name) const {
    switch (type) {
      case FieldType::kInt: {
        char* end = nullptr;
        errno = 0;
        const long long x = std::strtoll(t.c_str(), &end, 10);
        if (t.empty() || *end) throw Error(name + ": '" + t + "' is not an integer (expected " + allowed() + ")");
        if (errno == ERANGE) throw Error(name + ": " + t + " is out of range (expected " + allowed() + ")");
        set_number(s, static_cast<double>(x), name);
        return;
      }
      case FieldType::kU64: {
        char* end = nullptr;
        errno = 0;
        const unsigned long long x = std::strtoull(t.c_str(), &end, 10);
        if (t.empty() || *end || !std::isdigit(static_cast<unsigned char>(t[0])))  // (strtoull takes " -1")
          throw Error(name + ": '" + t + "' is not a non-negative integer (expected " + allowed() + ")");
        set_u64(s, x, errno == ERANGE, name);
        return;
      }
      case FieldType::kDouble: {
        char* end = nullptr;
        const double x = std::strtod(t.c_str(), &end);
        if (t.empty() || *end) throw Error(name + ": '" + t + "' is not a number (expected " + allowed() + ")");
        set_number(s, x, name);
        return;
      }
      case FieldType::kBool:
        if (t == "true" || t == "1" || t == "on" || t == "yes") {
          s.*bool_field = true;
        } else if (t == "false" || t == "0" || t == "off" || t == "no") {
          s.*bool_field = false;
        } else {
          throw Error(name + ": '" + t + "' is not true or false (1 / 0 also do)");
        }
        return;
      case FieldType::kText:
        if (!allows_choice(t)) throw Error(name + ": '" + t + "' is not " + allowed());
        s.*text_field = t;
        return;
    }
  }

  // Sets the field from a JSON value of the right type only; throws Error "<name>: ...".
  void set_json(S& s, const Json& j, const std::string& name) const {
    switch (type) {
      case FieldType::kInt:
        if (!j.is_number()) throw Error(name + ": " + j.dump() + " is not an integer (expected " + allowed() + ")");
        set_number(s, j.get<double>(), name);
        return;
      case FieldType::kU64:
        if (j.is_number_unsigned()) return set_u64(s, j.get<uint64_t>(), false, name);
        if (!j.is_number()) throw Error(name + ": " + j.dump() + " is not an integer (expected " + allowed() + ")");
        set_number(s, j.get<double>(), name);  // negative or fractional: out of range
        return;
      case FieldType::kDouble:
        if (!j.is_number()) throw Error(name + ": " + j.dump() + " is not a number (expected " + allowed() + ")");
        set_number(s, j.get<double>(), name);
        return;
      case FieldType::kBool:
        if (!j.is_boolean()) throw Error(name + ": " + j.dump() + " is not true or false");
        s.*bool_field = j.get<bool>();
        return;
      case FieldType::kText:
        if (!j.is_string()) throw Error(name + ": " + j.dump() + " is not text (expected " + allowed() + ")");
        set_text(s, j.get<std::string>(), name);
        return;
    }
  }

  // Throws Error "option <key> ..." when the field's value is outside what it allows (what check() calls).
  void check(const S& s) const {
    if (is_number()) {
      const double v = type == FieldType::kInt   ? s.*int_field
                       : type == FieldType::kU64 ? static_cast<double>(s.*u64_field)
                                                 : s.*double_field;
      if (!(v >= lo && v <= hi)) {  // NaN fails too
        throw Error(std::string("option ") + key + " = " + format_number(v) + " is outside [" + format_number(lo) +
                    ", " + format_number(hi) + "]");
      }
    } else if (type == FieldType::kText && !allows_choice(s.*text_field)) {
      throw Error(std::string("option ") + key + ": '" + s.*text_field + "' is not " + allowed());
    }
  }

  bool allows_choice(const std::string& t) const {
    if (!*choices) return true;
    std::string c = std::string("|") + choices + "|";
    return !t.empty() && t.find('|') == std::string::npos && c.find("|" + t + "|") != std::string::npos;
  }
};

// The field of this key (or flag); nullptr when none.
template <class S>
const OptionField<S>* find_field(const std::vector<OptionField<S>>& fields, const std::string& name) {
  for (const OptionField<S>& f : fields)
    if (name == f.key || (*f.flag && name == f.flag)) return &f;
  return nullptr;
}

template <class S>
Json fields_to_json(const std::vector<OptionField<S>>& fields, const S& s) {
  Json j = Json::object();
  for (const OptionField<S>& f : fields) j[f.key] = f.json(s);
  return j;
}

// Sets the fields `json` names (a null keeps the value); keys in `other_keys` are left to the caller; any
// other key is an error naming it. Errors read "<where>: key '<key>': ...".
template <class S>
void fields_merge_json(const std::vector<OptionField<S>>& fields, const Json& json, S& s, const std::string& where,
                       const std::vector<std::string>& other_keys = {}) {
  if (!json.is_object()) throw Error(where + ": must be a JSON object");
  for (auto it = json.begin(); it != json.end(); ++it) {
    const OptionField<S>* f = nullptr;
    for (const OptionField<S>& g : fields)
      if (it.key() == g.key) f = &g;
    if (!f) {
      bool other = false;
      for (const std::string& k : other_keys) other = other || k == it.key();
      if (!other) throw Error(where + ": unknown key '" + it.key() + "'");
      continue;
    }
    if (it->is_null()) continue;
    f->set_json(s, *it, where + ": key '" + it.key() + "'");
  }
}

// Each field's own range or choices (what a struct's check() calls before its cross-field rules).
template <class S>
void fields_check(const std::vector<OptionField<S>>& fields, const S& s) {
  for (const OptionField<S>& f : fields) f.check(s);
}

// Helpers that build a field (the lists read as tables).
template <class S>
OptionField<S> int_field(const char* key, const char* flag, const char* unit, double lo, double hi, int S::*m,
                         const char* help) {
  OptionField<S> f{key, flag, unit, help, FieldType::kInt, lo, hi};
  f.int_field = m;
  return f;
}
template <class S>
OptionField<S> u64_field(const char* key, const char* flag, double lo, double hi, uint64_t S::*m, const char* help) {
  OptionField<S> f{key, flag, "", help, FieldType::kU64, lo, hi};
  f.u64_field = m;
  return f;
}
template <class S>
OptionField<S> number_field(const char* key, const char* flag, const char* unit, double lo, double hi, double S::*m,
                            const char* help) {
  OptionField<S> f{key, flag, unit, help, FieldType::kDouble, lo, hi};
  f.double_field = m;
  return f;
}
template <class S>
OptionField<S> bool_field(const char* key, const char* flag, bool S::*m, const char* help) {
  OptionField<S> f{key, flag, "", help, FieldType::kBool};
  f.bool_field = m;
  return f;
}
template <class S>
OptionField<S> text_field(const char* key, const char* flag, const char* choices, std::string S::*m, const char* help) {
  OptionField<S> f{key, flag, "", help, FieldType::kText, 0, 0, choices};
  f.text_field = m;
  return f;
}

}  // namespace scr
