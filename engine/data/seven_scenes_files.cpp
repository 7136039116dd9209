#include "data/seven_scenes_files.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "core/error.h"
#include "core/option_fields.h"  // format_number
#include "data/text_lines.h"

namespace scr {
namespace {

struct Token {
  std::string text;
  int line;  // 1-based
};

// Splits on spaces, tabs, CR and LF; each token knows its line.
std::vector<Token> tokens(const std::string& text) {
  std::vector<Token> out;
  std::string cur;
  int line = 1;
  for (char c : text) {
    if (c == ' ' || c == '\t' || c == '\r' || c == '\n') {
      if (!cur.empty()) out.push_back({std::move(cur), line}), cur.clear();
      if (c == '\n') ++line;
    } else {
      cur.push_back(c);
    }
  }
  if (!cur.empty()) out.push_back({cur, line});
  return out;
}

std::string trim(const std::string& s) {
  size_t b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  size_t e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

}  // namespace

Rigid3 parse_pose_text(const std::string& raw_text, const std::string& name, const PoseFileOptions& options) {
  const std::vector<Token> t = tokens(without_bom(raw_text));
  auto where = [&](const Token& tok) { return name + ":" + std::to_string(tok.line); };
  // Each entry a number first, so that a file in another format says what it found ("1,0,0,0" has 4 tokens).
  std::vector<double> v(t.size());
  for (size_t i = 0; i < t.size(); ++i) {
    const char* s = t[i].text.c_str();
    char* end = nullptr;
    v[i] = std::strtod(s, &end);
    if (end != s && (*end == ',' || *end == ';'))
      fail(where(t[i]),
           std::string("expected 16 numbers separated by spaces or tabs, found '") + *end + "' in '" + t[i].text + "'");
    if (end == s || *end != '\0')
      fail(where(t[i]), "'" + t[i].text + "' is not a number (entry " + std::to_string(i + 1) + ")");
    if (!std::isfinite(v[i]))
      fail(where(t[i]), "entry " + std::to_string(i + 1) + " is " + t[i].text + " (not finite)");
  }
  if (t.size() != 16)
    fail(name, "a pose file holds 16 numbers (a 4x4 matrix), found " + std::to_string(t.size()) +
                   (t.size() < 16 ? " (truncated?)" : ""));
  Eigen::Matrix4d m;
  for (int i = 0; i < 16; ++i) m(i / 4, i % 4) = v[i];
  Eigen::RowVector4d last = m.row(3);
  if ((last - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-6)
    fail(where(t[12]), "last row of the pose matrix must be 0 0 0 1");
  Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  double err = orthonormality_error(r);
  if (err > options.max_orthonormality_error || r.determinant() <= 0) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "rotation is not a rotation (max |singular value - 1| = %.3g, det = %.3g; accepted: %.3g)", err,
                  r.determinant(), options.max_orthonormality_error);
    fail(name, buf);
  }
  for (int row = 0; row < 3; ++row) {
    const double x = m(row, 3);
    if (std::abs(x) > kMaxPoseTranslationM) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "translation %.6g m is beyond %.0f m (not a camera pose)", x,
                    kMaxPoseTranslationM);
      fail(where(t[row * 4 + 3]), buf);
    }
  }
  // The rotation made a rotation, and the translation chosen so that the pose's inverse (world-to-camera) has the
  // raw matrix's inverse translation, -r^-1 t: so the field's DSLAM pseudo ground truth (the raw matrices times
  // the colour-from-depth extrinsic, inverted) is reproduced to its six decimals, not only to ~1e-4 m. For an
  // orthonormal r (synthetic scenes, files written by format_pose_text) this is t itself.
  const Eigen::Matrix3d rotation = nearest_rotation(r);
  const Eigen::Vector3d translation = m.topRightCorner<3, 1>();
  return Rigid3(rotation, rotation * r.inverse() * translation);
}

Rigid3 read_pose_file(const fs::path& path, const PoseFileOptions& options) {
  return parse_pose_text(read_file_text(path), path.string(), options);
}

std::string format_pose_text(const Rigid3& world_from_cam) {
  Eigen::Matrix4d m = world_from_cam.matrix();
  std::string out;
  char buf[64];
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      std::snprintf(buf, sizeof buf, "%.17g", m(r, c));
      out += buf;
      out += c < 3 ? '\t' : '\n';
    }
  }
  return out;
}

void write_pose_file(const fs::path& path, const Rigid3& world_from_cam) {
  write_file_atomic(path, format_pose_text(world_from_cam));
}

std::string sequence_folder_name(int sequence_number) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "seq-%02d", sequence_number);
  return buf;
}

std::vector<std::string> parse_split_text(const std::string& text, const std::string& name) {
  std::vector<std::string> out;
  std::istringstream in(without_bom(text));
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    line = trim(line);
    if (line.empty()) continue;
    const std::string prefix = "sequence";
    bool ok = line.size() > prefix.size() && line.compare(0, prefix.size(), prefix) == 0;
    int number = 0;
    if (ok) {
      std::string digits = line.substr(prefix.size());
      ok = digits.find_first_not_of("0123456789") == std::string::npos && digits.size() <= 6;
      if (ok) number = std::stoi(digits);
    }
    if (!ok || number <= 0)
      fail(name + ":" + std::to_string(line_no), "expected a line 'sequenceN' (N >= 1), found '" + line + "'");
    out.push_back(sequence_folder_name(number));
  }
  if (out.empty()) fail(name, "split file names no sequence (empty split)");
  return out;
}

std::vector<std::string> read_split_file(const fs::path& path) {
  if (!fs::exists(path)) fail(path.string(), "split file not found");
  return parse_split_text(read_file_text(path), path.string());
}

PinholeCamera parse_intrinsics_text(const std::string& text, const std::string& name, PinholeCamera base) {
  std::istringstream in(text);
  double fx, fy, cx, cy;
  if (!(in >> fx >> fy >> cx >> cy)) fail(name, "expected four numbers: fx fy cx cy (pixels)");
  // The bounds of a scene config's camera (scene_config.cpp): focal lengths in [1, 1e6] px, principal point in
  // [-1e5, 1e5] px. 1e300 or inf would give no valid pixel and "nan cm" further on.
  if (!(fx >= 1 && fx <= 1e6 && fy >= 1 && fy <= 1e6))
    fail(name, "focal lengths must be in [1, 1000000] px, found fx " + format_number(fx) + ", fy " + format_number(fy));
  if (!(cx >= -1e5 && cx <= 1e5 && cy >= -1e5 && cy <= 1e5))
    fail(name, "principal point must be in [-100000, 100000] px, found cx " + format_number(cx) + ", cy " +
                   format_number(cy));
  base.fx = fx;
  base.fy = fy;
  base.cx = cx;
  base.cy = cy;
  return base;
}

}  // namespace scr
