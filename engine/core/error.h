// scr::Error: the one exception type of the engine. Its message names the file (or option) and the problem,
// e.g. "scene/seq-01/frame-000003.pose.txt: rotation is not orthonormal (max |s-1| = 0.02)". The CLI prints it
// and exits non-zero; the Studio shows it in a message line.
#pragma once

#include <stdexcept>
#include <string>

namespace scr {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// Throws Error("<where>: <what>").
[[noreturn]] inline void fail(const std::string& where, const std::string& what) {
  throw Error(where.empty() ? what : where + ": " + what);
}

}  // namespace scr
