#include "data/frame.h"

#include <algorithm>
#include <cstdio>
#include <regex>

#include "core/error.h"
#include "data/seven_scenes_files.h"

namespace scr {

std::string FrameId::stem() const {
  char buf[32];
  std::snprintf(buf, sizeof buf, "frame-%06d", number);
  return buf;
}

std::string FrameId::name() const { return sequence + "/" + stem(); }

namespace {

// A frame or sequence number of `text` (digits only, by the regex); at most 9 digits after leading zeros, so
// that it fits an int.
int frame_number(const std::string& digits, const std::string& text) {
  const size_t nz = std::min(digits.find_first_not_of('0'), digits.size());
  if (digits.size() - nz > 9)
    throw Error("frame '" + text + "': number " + digits + " is too large (at most 999999999)");
  return nz == digits.size() ? 0 : std::stoi(digits.substr(nz));
}

}  // namespace

FrameId FrameId::parse(const std::string& text) {
  std::smatch m;
  static const std::regex kFull(R"(^([^/]+)/frame-(\d+)(\..*)?$)");
  static const std::regex kShort(R"(^(\d+)/(\d+)$)");
  if (std::regex_match(text, m, kFull)) return {m[1], frame_number(m[2], text)};
  if (std::regex_match(text, m, kShort))
    return {sequence_folder_name(frame_number(m[1], text)), frame_number(m[2], text)};
  throw Error("frame '" + text + "': expected SEQUENCE/frame-NNNNNN (e.g. seq-01/frame-000150)");
}

}  // namespace scr
