// Text helpers for the readers of line-based files (frames CSV, pose files, scene lists, squeue's output).
#pragma once

#include <string>
#include <vector>

namespace scr {

// The lines of a text, without their line ends (LF or CRLF); a last line without one counts too. Line N of a
// file (for messages) is element N - 1.
std::vector<std::string> text_lines(const std::string& text);

}  // namespace scr
