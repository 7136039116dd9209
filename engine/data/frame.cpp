#include "data/frame.h"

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

FrameId FrameId::parse(const std::string& text) {
  std::smatch m;
  static const std::regex kFull(R"(^(seq-\d+)/frame-(\d+)(\..*)?$)");
  static const std::regex kShort(R"(^(\d+)/(\d+)$)");
  if (std::regex_match(text, m, kFull)) return {m[1], std::stoi(m[2])};
  if (std::regex_match(text, m, kShort)) return {sequence_folder_name(std::stoi(m[1])), std::stoi(m[2])};
  throw Error("frame '" + text + "': expected seq-XX/frame-NNNNNN");
}

}  // namespace scr
