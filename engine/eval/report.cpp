#include "eval/report.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/error.h"
#include "data/pose_list.h"

namespace scr {
namespace {

std::string number(double x, const char* fmt) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, x);
  return buf;
}

Json finite_or_null(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

}  // namespace

std::string format_frames_csv(const std::vector<FrameEvaluation>& frames) {
  std::ostringstream os;
  os << "frame,success,within,rotation_deg,translation_m,inliers,time_ms,tx,ty,tz,qw,qx,qy,qz\n";
  for (const FrameEvaluation& f : frames) {
    Eigen::Vector4d q = quaternion_wxyz(f.world_from_cam_est.rotation);
    const Eigen::Vector3d& t = f.world_from_cam_est.translation;
    os << f.frame << ',' << (f.success ? 1 : 0) << ',' << (f.within ? 1 : 0) << ',' << number(f.rotation_deg, "%.6f")
       << ',' << number(f.translation_m, "%.6f") << ',' << f.inliers << ',' << number(f.time_ms, "%.4f");
    for (int k = 0; k < 3; ++k) os << ',' << number(t[k], "%.9f");
    for (int k = 0; k < 4; ++k) os << ',' << number(q[k], "%.9f");
    os << '\n';
  }
  return os.str();
}

void write_frames_csv(const fs::path& path, const std::vector<FrameEvaluation>& frames) {
  write_file_atomic(path, format_frames_csv(frames));
}

std::string format_summary_table(const std::vector<PoseSummary>& summaries) {
  std::ostringstream os;
  char buf[256];
  std::string within_head = "within";
  if (!summaries.empty()) {
    std::snprintf(buf, sizeof buf, "%g cm, %g deg", 100 * summaries[0].thresholds.translation_m,
                  summaries[0].thresholds.rotation_deg);
    within_head = buf;
  }
  std::snprintf(buf, sizeof buf, "%-20s %7s %7s %22s %12s %12s %10s %9s\n", "scene", "frames", "solved",
                within_head.c_str(), "median rot", "median trans", "median ms", "inliers");
  os << buf;
  for (const PoseSummary& s : summaries) {
    std::string within = number(100 * s.within_share, "%.1f") + " % (" + std::to_string(s.within) + ")";
    std::string rot = number(s.median_rotation_deg, "%.3f") + " deg";
    std::string trans = number(100 * s.median_translation_m, "%.3f") + " cm";
    std::snprintf(buf, sizeof buf, "%-20s %7d %7d %22s %12s %12s %10s %9s\n", s.name.c_str(), s.frames, s.solved,
                  within.c_str(), rot.c_str(), trans.c_str(), number(s.median_time_ms, "%.3f").c_str(),
                  number(s.mean_inliers, "%.0f").c_str());
    os << buf;
  }
  return os.str();
}

Json summary_to_json(const PoseSummary& s) {
  return Json{{"name", s.name},
              {"frames", s.frames},
              {"solved", s.solved},
              {"within", s.within},
              {"within_share", s.within_share},
              {"threshold_translation_m", s.thresholds.translation_m},
              {"threshold_rotation_deg", s.thresholds.rotation_deg},
              {"median_rotation_deg", finite_or_null(s.median_rotation_deg)},
              {"median_translation_m", finite_or_null(s.median_translation_m)},
              {"median_time_ms", finite_or_null(s.median_time_ms)},
              {"mean_inliers", s.mean_inliers}};
}

Json histograms_to_json(const ErrorHistograms& h) {
  return Json{{"translation_m", {{"edges", h.translation_m.edges}, {"share", h.translation_m.share}}},
              {"rotation_deg", {{"edges", h.rotation_deg.edges}, {"share", h.rotation_deg.share}}}};
}

Json coordinate_accuracy_to_json(const CoordinateAccuracy& a) {
  Json rows = Json::array();
  for (size_t k = 0; k < a.thresholds_m.size(); ++k)
    rows.push_back({{"threshold_m", a.thresholds_m[k]},
                    {"share_within", a.share_within(k)},
                    {"mean_error_within_m", finite_or_null(a.mean_error_within_m(k))}});
  return Json{{"compared", a.compared},
              {"predicted", a.predicted},
              {"ground_truth", a.ground_truth},
              {"mean_error_m", finite_or_null(a.mean_error_m())},
              {"thresholds", rows}};
}

std::string format_pose_estimate(const PoseEstimate& e) {
  Eigen::Vector4d q = quaternion_wxyz(e.cam_from_world.rotation);
  const Eigen::Vector3d& t = e.cam_from_world.translation;
  char buf[256];
  std::snprintf(buf, sizeof buf, " %.9f %.9f %.9f %.9f %.9f %.9f %.9f", q[0], q[1], q[2], q[3], t[0], t[1], t[2]);
  const bool quote = e.image.empty() || e.image[0] == '#' || e.image.find_first_of(" \t\"\\") != std::string::npos;
  if (!quote) return e.image + buf;
  std::string q_image = "\"";
  for (char c : e.image) {
    if (c == '"' || c == '\\') q_image += '\\';
    q_image += c;
  }
  return q_image + "\"" + buf;
}

std::string format_pose_estimates(const std::vector<PoseEstimate>& estimates) {
  std::string out;
  for (const PoseEstimate& e : estimates) out += format_pose_estimate(e) + "\n";
  return out;
}

std::vector<PoseEstimate> parse_pose_estimates(const std::string& text, const std::string& name) {
  std::vector<PoseEstimate> out;
  for (PoseListEntry& e : parse_pose_list(text, name))
    out.push_back(PoseEstimate{std::move(e.image), e.cam_from_world});
  return out;
}

void write_pose_estimates(const fs::path& path, const std::vector<PoseEstimate>& estimates) {
  write_file_atomic(path, format_pose_estimates(estimates));
}

std::vector<PoseEstimate> read_pose_estimates(const fs::path& path) {
  return parse_pose_estimates(read_file_text(path), path.string());
}

std::vector<fs::path> write_pose_files(const fs::path& dir, const std::vector<PosedImage>& estimates,
                                       const PoseFormats& formats, const std::vector<PosedImage>& truth) {
  std::vector<fs::path> written;
  if (formats.visloc) {
    std::vector<PoseEstimate> visloc;
    for (const PosedImage& p : estimates) visloc.push_back(PoseEstimate{p.name, p.world_from_cam.inverse()});
    write_pose_estimates(dir / "poses.txt", visloc);
    written.push_back(dir / "poses.txt");
  }
  if (formats.tum) {
    for (const fs::path& f : write_tum_trajectories(dir / "tum", estimates)) written.push_back(f);
    if (!truth.empty())
      for (const fs::path& f : write_tum_trajectories(dir / "tum", truth, ".gt.txt")) written.push_back(f);
  }
  if (formats.colmap)
    for (const fs::path& f : write_colmap_model(dir / "colmap", estimates)) written.push_back(f);
  return written;
}

}  // namespace scr
