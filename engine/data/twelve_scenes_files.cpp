#include "data/twelve_scenes_files.h"

#include <cmath>
#include <map>
#include <regex>
#include <sstream>

#include "core/error.h"
#include "data/text_lines.h"

namespace scr {

TwelveScenesInfo parse_twelve_scenes_info(const std::string& text, const std::string& name) {
  struct Value {
    std::vector<std::string> fields;
    int line = 0;
  };
  std::map<std::string, Value> values;
  for (const TextLine& l : field_lines(text)) {
    std::string joined;
    for (const std::string& f : l.fields) joined += (joined.empty() ? "" : " ") + f;
    const size_t eq = joined.find('=');
    const std::string where = name + ":" + std::to_string(l.number);
    if (eq == std::string::npos) fail(where, "expected 'key = value', found '" + joined + "'");
    std::string key = joined.substr(0, eq);
    while (!key.empty() && key.back() == ' ') key.pop_back();
    Value v;
    v.line = l.number;
    std::istringstream rhs(joined.substr(eq + 1));
    for (std::string f; rhs >> f;) v.fields.push_back(f);
    values[key] = v;
  }
  auto numbers = [&](const std::string& key, size_t count, bool required) -> std::vector<double> {
    auto it = values.find(key);
    if (it == values.end()) {
      if (required) fail(name, "no '" + key + " = ...' line (the 12-Scenes calibration)");
      return {};
    }
    const std::string where = name + ":" + std::to_string(it->second.line);
    if (it->second.fields.size() != count)
      fail(where,
           key + " holds " + std::to_string(it->second.fields.size()) + " values, expected " + std::to_string(count));
    std::vector<double> out;
    for (const std::string& f : it->second.fields) out.push_back(parse_finite(f, where, key));
    return out;
  };
  auto size = [&](const std::string& key) {
    const double v = numbers(key, 1, true)[0];
    if (v != std::floor(v) || v < 8 || v > 16384)
      fail(name + ":" + std::to_string(values[key].line), key + " must be an integer in [8, 16384]");
    return static_cast<int>(v);
  };
  auto camera = [&](const std::string& prefix, const std::string& intrinsic_key) {
    PinholeCamera c;
    c.width = size(prefix + "Width");
    c.height = size(prefix + "Height");
    const std::vector<double> k = numbers(intrinsic_key, 16, true);
    c.fx = k[0];
    c.cx = k[2];
    c.fy = k[5];
    c.cy = k[6];
    if (std::abs(k[1]) > 1e-9 || std::abs(k[4]) > 1e-9)
      fail(name + ":" + std::to_string(values[intrinsic_key].line), intrinsic_key + " has a skew term (not a pinhole)");
    return c;
  };
  TwelveScenesInfo info;
  info.color = camera("m_color", "m_calibrationColorIntrinsic");
  info.depth = camera("m_depth", "m_calibrationDepthIntrinsic");
  if (std::vector<double> s = numbers("m_depthShift", 1, false); !s.empty()) {
    if (!(s[0] >= 1 && s[0] <= 1e6))
      fail(name + ":" + std::to_string(values["m_depthShift"].line), "m_depthShift must be in [1, 1000000]");
    info.depth_shift = s[0];
  }
  for (const char* key : {"m_calibrationColorExtrinsic", "m_calibrationDepthExtrinsic"}) {
    const std::vector<double> m = numbers(key, 16, false);
    for (size_t i = 0; i < m.size(); ++i)
      if (std::abs(m[i] - (i % 5 == 0 ? 1.0 : 0.0)) > 1e-6) {
        info.non_identity_extrinsics.push_back(key);
        break;
      }
  }
  return info;
}

std::vector<int> parse_twelve_scenes_split(const std::string& text, const std::string& name) {
  static const std::regex kSequence(R"(^sequence\d+$)");
  static const std::regex kFrames(R"(^\[frames=(\d{1,9})\]$)");
  std::vector<int> out;
  for (const TextLine& l : field_lines(text)) {
    std::string rest;
    for (size_t i = 1; i < l.fields.size(); ++i) rest += l.fields[i];
    std::smatch m;
    if (!std::regex_match(l.fields[0], kSequence) || !std::regex_match(rest, m, kFrames))
      fail(name + ":" + std::to_string(l.number),
           "expected a line 'sequenceK [frames=N]', found '" + l.fields[0] + (rest.empty() ? "" : " " + rest) + "'");
    out.push_back(std::stoi(m[1].str()));
  }
  if (out.empty()) fail(name, "names no sequence (expected lines 'sequenceK [frames=N]')");
  return out;
}

}  // namespace scr
