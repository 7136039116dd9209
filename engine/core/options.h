// Helpers for options structs. Every options struct in the engine documents each field's default beside it
// and has `void check() const` that throws scr::Error naming the field and the allowed range.
#pragma once

#include <cmath>
#include <sstream>
#include <string>

#include "core/error.h"

namespace scr {

// Throws unless lo <= value <= hi (and value is finite). `name` is the option's config key.
template <typename T>
void check_range(const std::string& name, T value, T lo, T hi) {
  bool ok = value >= lo && value <= hi;
  if constexpr (std::is_floating_point_v<T>) ok = ok && std::isfinite(value);
  if (!ok) {
    std::ostringstream os;
    os << "option " << name << " = " << value << " is outside [" << lo << ", " << hi << "]";
    throw Error(os.str());
  }
}

// Throws unless `ok`, with message "option <name>: <what>".
inline void check_that(bool ok, const std::string& name, const std::string& what) {
  if (!ok) throw Error("option " + name + ": " + what);
}

}  // namespace scr
