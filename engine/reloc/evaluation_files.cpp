#include "reloc/evaluation_files.h"

#include <cstdio>

#include "eval/plots.h"
#include "eval/report.h"

namespace scr {

void write_evaluation_files(const fs::path& out, const Scene& scene, const EvaluationRun& run) {
  std::vector<FrameEvaluation> poses;
  for (const auto& f : run.frames) poses.push_back(f.pose);
  write_frames_csv(out / "frames.csv", poses);
  std::string coords_csv = "frame,coord_median_error_m,inliers,truth_inliers\n";
  for (const auto& f : run.frames) {
    char line[160];
    std::snprintf(line, sizeof line, "%s,%.6f,%d,%d\n", f.pose.frame.c_str(), f.coord_median_error_m, f.pose.inliers,
                  f.truth_inliers);
    coords_csv += line;
  }
  write_file_atomic(out / "coordinates.csv", coords_csv);
  write_file_atomic(out / "summary.txt", format_summary_table({run.summary}));
  Json j = summary_to_json(run.summary);
  j["coordinates"] = coordinate_accuracy_to_json(run.coordinates);
  j["median_coord_error_m"] = run.median_coord_error_m;
  save_json_file(out / "summary.json", j);
  std::vector<PoseEstimate> est;
  for (const auto& f : run.frames) {
    if (!f.pose.success) continue;
    const FrameId id = FrameId::parse(f.pose.frame);
    const std::string image = id.sequence + "/" + scene.paths(id).color.filename().string();  // as the oracle's
    est.push_back(PoseEstimate{image, f.pose.world_from_cam_est.inverse()});
  }
  write_pose_estimates(out / "poses.txt", est);
}

void write_evaluation_figures(const fs::path& dir, const Scene& scene, const EvaluationRun& run) {
  std::vector<FrameEvaluation> poses;
  for (const auto& f : run.frames) poses.push_back(f.pose);
  ErrorHistograms h = error_histograms(poses);
  write_cumulative_plot(dir / "figure3_translation.png", h.translation_m, "translation error (m)", scene.name());
  write_cumulative_plot(dir / "figure3_rotation.png", h.rotation_deg, "rotation error (deg)", scene.name());
  write_histogram_plot(dir / "figure4_coordinate_error.png", run.coordinate_errors_m, 0.5, 50,
                       "scene coordinate error (m)", scene.name());
}

}  // namespace scr
