// An options struct's fields, each named once: its config key, its command-line flag, the paper's symbol, unit,
// help and allowed range (numbers) or choices (text), and the member it is (directly, or inside a member
// struct: SolverOptions::ransac.hypotheses). The JSON configs, `scr`'s and `scr-studio`'s flags, the Studio's
// editors and each struct's check() are all made from one such list per struct (train_option_fields(),
// augment_option_fields(), solver_fields(), ...), so a name, a default or a range is written once. A struct
// that holds another lists the other's fields through lift_fields().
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
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "core/error.h"
#include "core/json_io.h"

namespace scr {

enum class FieldType { kInt, kU64, kDouble, kBool, kText };

// The FieldType of a member's C++ type (what OptionField::get checks its T against).
template <class T>
constexpr FieldType field_type_of() {
  if constexpr (std::is_same_v<T, int>) {
    return FieldType::kInt;
  } else if constexpr (std::is_same_v<T, uint64_t>) {
    return FieldType::kU64;
  } else if constexpr (std::is_same_v<T, double>) {
    return FieldType::kDouble;
  } else if constexpr (std::is_same_v<T, bool>) {
    return FieldType::kBool;
  } else {
    static_assert(std::is_same_v<T, std::string>, "an option field holds int, uint64_t, double, bool or std::string");
    return FieldType::kText;
  }
}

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
  const char* symbol = "";   // the paper's symbol ("K", "tau"), also accepted as a key; "" when none
  // The member, of the C++ type `type` names (int, uint64_t, double, bool, std::string): set by the helpers
  // below, which take a member pointer or a member(outer, inner) path, so the type always matches.
  std::function<void*(S&)> ref = nullptr;

  bool is_number() const { return type == FieldType::kInt || type == FieldType::kU64 || type == FieldType::kDouble; }

  // The member itself; T must be the type `type` names (a mismatch throws std::logic_error naming the key,
  // instead of reading the member as another type).
  template <class T>
  T& get(S& s) const {
    check_type<T>();
    return *static_cast<T*>(ref(s));
  }
  template <class T>
  const T& get(const S& s) const {
    check_type<T>();
    return *static_cast<const T*>(ref(const_cast<S&>(s)));  // read only
  }
  template <class T>
  void check_type() const {
    if (type != field_type_of<T>())
      throw std::logic_error(std::string("option field '") + key + "': read as another type than it holds");
  }
  // A number field's value as a double (integers exactly up to 2^53).
  double number(const S& s) const {
    return type == FieldType::kInt   ? get<int>(s)
           : type == FieldType::kU64 ? static_cast<double>(get<uint64_t>(s))
                                     : get<double>(s);
  }

  // The value as text ("256", "0.0001", "true", "cosine"): what --help prints as the default.
  std::string text(const S& s) const {
    std::ostringstream os;
    switch (type) {
      case FieldType::kInt:
        return std::to_string(get<int>(s));
      case FieldType::kU64:
        return std::to_string(get<uint64_t>(s));
      case FieldType::kDouble:
        os << get<double>(s);
        return os.str();
      case FieldType::kBool:
        return get<bool>(s) ? "true" : "false";
      case FieldType::kText:
        return get<std::string>(s);
    }
    return "";
  }

  Json json(const S& s) const {
    switch (type) {
      case FieldType::kInt:
        return get<int>(s);
      case FieldType::kU64:
        return get<uint64_t>(s);
      case FieldType::kDouble:
        return get<double>(s);
      case FieldType::kBool:
        return get<bool>(s);
      case FieldType::kText:
        return get<std::string>(s);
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
    if (type == FieldType::kInt) get<int>(s) = static_cast<int>(v);
    if (type == FieldType::kU64) get<uint64_t>(s) = static_cast<uint64_t>(v);  // (integral, inside [lo, hi])
    if (type == FieldType::kDouble) get<double>(s) = v;
  }

  void set_u64(S& s, uint64_t x, bool overflow, const std::string& name) const {
    if (overflow || static_cast<double>(x) < lo || static_cast<double>(x) > hi)
      throw Error(name + ": " + (overflow ? std::string("the value") : std::to_string(x)) +
                  " is out of range (expected " + allowed() + ")");
    get<uint64_t>(s) = x;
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
          get<bool>(s) = true;
        } else if (t == "false" || t == "0" || t == "off" || t == "no") {
          get<bool>(s) = false;
        } else {
          throw Error(name + ": '" + t + "' is not true or false (1 / 0 also do)");
        }
        return;
      case FieldType::kText:
        if (!allows_choice(t)) throw Error(name + ": '" + t + "' is not " + allowed());
        get<std::string>(s) = t;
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
        get<bool>(s) = j.get<bool>();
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
      const double v = number(s);
      if (!(v >= lo && v <= hi)) {  // NaN fails too
        throw Error(std::string("option ") + key + " = " + format_number(v) + " is outside [" + format_number(lo) +
                    ", " + format_number(hi) + "]");
      }
    } else if (type == FieldType::kText && !allows_choice(get<std::string>(s))) {
      throw Error(std::string("option ") + key + ": '" + get<std::string>(s) + "' is not " + allowed());
    }
  }

  bool allows_choice(const std::string& t) const {
    if (!*choices) return true;
    std::string c = std::string("|") + choices + "|";
    return !t.empty() && t.find('|') == std::string::npos && c.find("|" + t + "|") != std::string::npos;
  }
};

// The field of this key, flag or symbol; nullptr when none.
template <class S>
const OptionField<S>* find_field(const std::vector<OptionField<S>>& fields, const std::string& name) {
  for (const OptionField<S>& f : fields)
    if (name == f.key || (*f.flag && name == f.flag) || (*f.symbol && name == f.symbol)) return &f;
  return nullptr;
}

// The fields of a struct N as fields of a struct S that holds an N in `outer` (TrainOptions::model,
// SolverOptions::ransac): the same keys, flags, ranges and help, so the inner struct's list stays the one
// place they are written.
template <class S, class N>
std::vector<OptionField<S>> lift_fields(const std::vector<OptionField<N>>& inner, N S::*outer) {
  std::vector<OptionField<S>> out;
  for (const OptionField<N>& f : inner) {
    OptionField<S> g{f.key, f.flag, f.unit, f.help, f.type, f.lo, f.hi, f.choices, f.symbol};
    g.ref = [outer, r = f.ref](S& s) { return r(s.*outer); };
    out.push_back(std::move(g));
  }
  return out;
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

// Where a field lives in S: a member pointer (&S::batch_size, converted implicitly) or a path into a member
// struct, member(&SolverOptions::ransac, &RansacOptions::hypotheses).
template <class S, class T>
struct Member {
  std::function<void*(S&)> ref;
  Member(T S::*m) : ref([m](S& s) -> void* { return &(s.*m); }) {}  // NOLINT: implicit by design
  explicit Member(std::function<void*(S&)> r) : ref(std::move(r)) {}
};
template <class S, class N, class T>
Member<S, T> member(N S::*outer, T N::*inner) {
  return Member<S, T>([outer, inner](S& s) -> void* { return &((s.*outer).*inner); });
}

// Helpers that build a field (the lists read as tables).
template <class S>
OptionField<S> int_field(const char* key, const char* flag, const char* unit, double lo, double hi, Member<S, int> m,
                         const char* help) {
  OptionField<S> f{key, flag, unit, help, FieldType::kInt, lo, hi};
  f.ref = std::move(m.ref);
  return f;
}
template <class S>
OptionField<S> u64_field(const char* key, const char* flag, double lo, double hi, Member<S, uint64_t> m,
                         const char* help) {
  OptionField<S> f{key, flag, "", help, FieldType::kU64, lo, hi};
  f.ref = std::move(m.ref);
  return f;
}
template <class S>
OptionField<S> number_field(const char* key, const char* flag, const char* unit, double lo, double hi,
                            Member<S, double> m, const char* help) {
  OptionField<S> f{key, flag, unit, help, FieldType::kDouble, lo, hi};
  f.ref = std::move(m.ref);
  return f;
}
template <class S>
OptionField<S> bool_field(const char* key, const char* flag, Member<S, bool> m, const char* help) {
  OptionField<S> f{key, flag, "", help, FieldType::kBool};
  f.ref = std::move(m.ref);
  return f;
}
template <class S>
OptionField<S> text_field(const char* key, const char* flag, const char* choices, Member<S, std::string> m,
                          const char* help) {
  OptionField<S> f{key, flag, "", help, FieldType::kText, 0, 0, choices};
  f.ref = std::move(m.ref);
  return f;
}
// The same field with the paper's symbol for it (accepted as a key and shown as the flag's value name).
template <class S>
OptionField<S> with_symbol(OptionField<S> f, const char* symbol) {
  f.symbol = symbol;
  return f;
}

}  // namespace scr
