#include "export/ply.h"

#include <cstring>

#include "core/error.h"

namespace scr {

std::string format_ply(const PointCloud& cloud, const std::vector<std::string>& comments) {
  if (cloud.rgb.size() != cloud.xyz.size()) throw Error("format_ply: one colour per point is needed");
  std::string out = "ply\nformat binary_little_endian 1.0\n";
  for (std::string c : comments) {
    for (char& ch : c)
      if (ch == '\n' || ch == '\r') ch = ' ';
    out += "comment " + c + "\n";
  }
  out += "element vertex " + std::to_string(cloud.size()) +
         "\nproperty float x\nproperty float y\nproperty float z\n"
         "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";
  static_assert(sizeof(float) == 4, "PLY float is 4 bytes");
  const size_t header = out.size();
  out.resize(header + 15 * cloud.size());
  char* dst = out.data() + header;
  for (size_t i = 0; i < cloud.size(); ++i, dst += 15) {
    for (int c = 0; c < 3; ++c) {
      // Little-endian whatever the host: the float's bits, least significant byte first.
      uint32_t bits;
      std::memcpy(&bits, &cloud.xyz[3 * i + c], 4);
      for (int b = 0; b < 4; ++b) dst[4 * c + b] = static_cast<char>((bits >> (8 * b)) & 0xff);
    }
    std::memcpy(dst + 12, &cloud.rgb[3 * i], 3);
  }
  return out;
}

std::vector<std::string> cloud_comments(const std::string& scene_name, const std::string& what) {
  return {"scr: " + what, "scene: " + scene_name, "world frame, metres"};
}

void write_ply(const fs::path& path, const PointCloud& cloud, const std::vector<std::string>& comments) {
  write_file_atomic(path, format_ply(cloud, comments));
}

}  // namespace scr
