#include "data/tum_files.h"

#include <algorithm>
#include <cctype>
#include <regex>
#include <tuple>

#include "core/error.h"
#include "data/seven_scenes_files.h"
#include "data/text_lines.h"

namespace scr {

std::vector<TumStampedFile> parse_tum_file_list(const std::string& text, const std::string& name) {
  std::vector<TumStampedFile> out;
  for (const TextLine& l : field_lines(text)) {
    const std::string where = name + ":" + std::to_string(l.number);
    if (l.fields.size() != 2) fail(where, "expected 'timestamp filename'");
    out.push_back({parse_finite(l.fields[0], where, "the timestamp"), l.fields[1], l.number});
  }
  return out;
}

std::vector<TumPose> parse_tum_trajectory(const std::string& text, const std::string& name) {
  std::vector<TumPose> out;
  for (const TextLine& l : field_lines(text)) {
    const std::string where = name + ":" + std::to_string(l.number);
    if (l.fields.size() != 8) fail(where, "expected 'timestamp tx ty tz qx qy qz qw'");
    double v[8];
    for (int k = 0; k < 8; ++k) v[k] = parse_finite(l.fields[k], where, k == 0 ? "the timestamp" : "a pose entry");
    const Eigen::Vector3d t(v[1], v[2], v[3]);
    if (t.cwiseAbs().maxCoeff() > kMaxPoseTranslationM) fail(where, "translation beyond 1000000 m (not a camera pose)");
    const Eigen::Vector4d q_wxyz(v[7], v[4], v[5], v[6]);
    if (!(q_wxyz.norm() > 1e-6)) fail(where, "quaternion is zero");
    out.push_back({v[0], Rigid3(rotation_from_quaternion_wxyz(q_wxyz), t), l.number});
  }
  return out;
}

std::vector<std::pair<int, int>> associate_timestamps(const std::vector<double>& a, const std::vector<double>& b,
                                                      double max_difference_s) {
  std::vector<int> b_order(b.size());
  for (size_t j = 0; j < b.size(); ++j) b_order[j] = static_cast<int>(j);
  std::sort(b_order.begin(), b_order.end(), [&](int x, int y) { return b[x] < b[y]; });
  std::vector<std::tuple<double, double, double, int, int>> candidates;  // difference, a, b, i, j
  for (size_t i = 0; i < a.size(); ++i) {
    auto first = std::lower_bound(b_order.begin(), b_order.end(), a[i] - max_difference_s,
                                  [&](int j, double t) { return b[j] < t; });
    for (auto it = first; it != b_order.end() && b[*it] < a[i] + max_difference_s; ++it) {
      const double d = std::abs(a[i] - b[*it]);
      if (d < max_difference_s) candidates.emplace_back(d, a[i], b[*it], static_cast<int>(i), *it);
    }
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<char> used_a(a.size(), 0), used_b(b.size(), 0);
  std::vector<std::pair<int, int>> out;
  for (const auto& [d, ta, tb, i, j] : candidates) {
    if (used_a[i] || used_b[j]) continue;
    used_a[i] = used_b[j] = 1;
    out.emplace_back(i, j);
  }
  std::sort(out.begin(), out.end(), [&](const auto& x, const auto& y) {
    return a[x.first] != a[y.first] ? a[x.first] < a[y.first] : x.first < y.first;
  });
  return out;
}

std::optional<PinholeCamera> tum_camera_for(const std::string& folder_name) {
  std::string lower = folder_name;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  static const std::regex kKinect(R"((^|[^a-z])(freiburg|fr)([123])(?![0-9]))");
  std::smatch m;
  if (!std::regex_search(lower, m, kKinect)) return std::nullopt;
  switch (m[3].str()[0]) {
    case '1':
      return PinholeCamera{640, 480, 517.3, 516.5, 318.6, 255.3};
    case '2':
      return PinholeCamera{640, 480, 520.9, 521.0, 325.1, 249.7};
    default:
      return PinholeCamera{640, 480, 535.4, 539.2, 320.1, 247.6};
  }
}

PinholeCamera tum_default_camera() { return {640, 480, 525.0, 525.0, 319.5, 239.5}; }

}  // namespace scr
