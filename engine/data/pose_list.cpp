#include "data/pose_list.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include "core/error.h"
#include "core/text.h"
#include "data/seven_scenes_files.h"
#include "data/text_lines.h"

namespace scr {

std::vector<PoseListEntry> parse_pose_list(const std::string& text, const std::string& name) {
  std::vector<PoseListEntry> out;
  const std::vector<std::string> lines = text_lines(without_bom(text));
  for (size_t i = 0; i < lines.size(); ++i) {
    const std::string& line = lines[i];
    const int line_no = static_cast<int>(i) + 1;
    const std::string where = name + ":" + std::to_string(line_no);
    const size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    PoseListEntry e;
    e.line = line_no;
    size_t rest = first;
    if (line[first] == '"') {  // a quoted name: '\"' and '\\' are escapes
      bool closed = false;
      for (rest = first + 1; rest < line.size(); ++rest) {
        if (line[rest] == '\\' && rest + 1 < line.size()) {
          e.image += line[++rest];
        } else if (line[rest] == '"') {
          closed = true;
          ++rest;
          break;
        } else {
          e.image += line[rest];
        }
      }
      if (!closed) fail(where, "the image name's opening quote is not closed");
    }
    std::istringstream ls(line.substr(rest));
    double v[7];
    if (line[first] != '"') ls >> e.image;
    for (double& x : v) ls >> x;
    if (!ls) fail(where, "expected 'image qw qx qy qz tx ty tz'");
    Eigen::Vector4d q(v[0], v[1], v[2], v[3]);
    if (!(q.norm() > 1e-6) || !q.allFinite()) fail(where, "quaternion is zero or not finite");
    const Eigen::Vector3d t(v[4], v[5], v[6]);
    if (!t.allFinite() || t.cwiseAbs().maxCoeff() > kMaxPoseTranslationM)
      fail(where, "translation is not finite or beyond 1000000 m (not a camera pose)");
    double f = 0;
    if (ls >> f && f >= 1 && f <= 1e6) e.focal_px = f;
    e.cam_from_world.rotation = rotation_from_quaternion_wxyz(q);
    e.cam_from_world.translation = t;
    out.push_back(std::move(e));
  }
  return out;
}

std::vector<PoseListEntry> read_pose_list(const fs::path& path) {
  return parse_pose_list(read_file_text(path), path.string());
}

std::string pose_list_key(const std::string& image) {
  std::string key = image;
  while (key.compare(0, 2, "./") == 0) key.erase(0, 2);
  auto ends_with = [&](const std::string& suffix) {
    if (key.size() < suffix.size()) return false;
    return std::equal(suffix.rbegin(), suffix.rend(), key.rbegin(), [](char a, char b) {
      return std::tolower(static_cast<unsigned char>(a)) == std::tolower(static_cast<unsigned char>(b));
    });
  };
  for (const char* ext : {".png", ".jpg", ".jpeg"})
    if (ends_with(ext)) {
      key.resize(key.size() - std::string(ext).size());
      break;
    }
  if (ends_with(".color")) key.resize(key.size() - 6);
  return key;
}

}  // namespace scr
