#include "vis/inspector_table.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "eval/plots.h"

namespace scr::ui {
namespace {

double key_of(const InspectorRow& r, InspectorColumn c) {
  double v = 0;
  switch (c) {
    case InspectorColumn::kFrame:
      return 0;
    case InspectorColumn::kRotation:
      v = r.rotation_deg;
      break;
    case InspectorColumn::kTranslation:
      v = r.translation_m;
      break;
    case InspectorColumn::kInliers:
      v = r.inliers;
      break;
    case InspectorColumn::kTime:
      v = r.time_ms;
      break;
    case InspectorColumn::kCoordinates:
      v = r.coord_median_m;
      break;
  }
  return std::isfinite(v) ? v : std::numeric_limits<double>::infinity();
}

}  // namespace

InspectorFigures inspector_figures(const InspectorRun& run, int width, int height) {
  InspectorFigures f;
  f.translation = plot_cumulative(run.histograms.translation_m, "translation error (m)", run.scene_name, width, height);
  f.rotation = plot_cumulative(run.histograms.rotation_deg, "rotation error (deg)", run.scene_name, width, height);
  if (run.has_coordinates)
    f.coordinates =
        plot_histogram(run.coordinate_errors_m, 0.5, 50, "scene coordinate error (m)", run.scene_name, width, height);
  return f;
}

std::vector<fs::path> export_figures(const fs::path& dir, const InspectorRun& run) {
  fs::create_directories(dir);
  std::vector<fs::path> out{dir / "figure3_translation.png", dir / "figure3_rotation.png"};
  write_cumulative_plot(out[0], run.histograms.translation_m, "translation error (m)", run.scene_name);
  write_cumulative_plot(out[1], run.histograms.rotation_deg, "rotation error (deg)", run.scene_name);
  if (run.has_coordinates) {
    out.push_back(dir / "figure4_coordinate_error.png");
    write_histogram_plot(out[2], run.coordinate_errors_m, 0.5, 50, "scene coordinate error (m)", run.scene_name);
  }
  return out;
}

std::vector<InspectorRow> rows_from_evaluations(const std::vector<FrameEvaluation>& frames,
                                                const std::vector<FrameId>& test_frames) {
  std::map<std::string, int> index;
  for (size_t i = 0; i < test_frames.size(); ++i) index[test_frames[i].name()] = static_cast<int>(i);
  std::vector<InspectorRow> rows;
  for (const FrameEvaluation& f : frames) {
    InspectorRow r;
    r.id = FrameId::parse(f.frame);
    auto it = index.find(f.frame);
    r.index = it == index.end() ? -1 : it->second;
    r.success = f.success;
    r.within = f.within;
    r.rotation_deg = f.rotation_deg;
    r.translation_m = f.translation_m;
    r.inliers = f.inliers;
    r.time_ms = f.time_ms;
    r.world_from_cam_est = f.world_from_cam_est;
    r.world_from_cam_gt = f.world_from_cam_gt;
    rows.push_back(r);
  }
  return rows;
}

double badness(const InspectorRow& r, const PoseThresholds& t) {
  if (!r.success || !std::isfinite(r.rotation_deg) || !std::isfinite(r.translation_m))
    return std::numeric_limits<double>::infinity();
  return std::max(r.rotation_deg / t.rotation_deg, r.translation_m / t.translation_m);
}

void sort_worst_first(std::vector<InspectorRow>& rows, const PoseThresholds& t) {
  std::stable_sort(rows.begin(), rows.end(), [&](const InspectorRow& a, const InspectorRow& b) {
    const double ba = badness(a, t), bb = badness(b, t);
    if (ba != bb) return ba > bb;
    return a.id.name() < b.id.name();
  });
}

void sort_rows(std::vector<InspectorRow>& rows, InspectorColumn c, bool descending) {
  std::stable_sort(rows.begin(), rows.end(), [&](const InspectorRow& a, const InspectorRow& b) {
    if (c != InspectorColumn::kFrame) {
      const double ka = key_of(a, c), kb = key_of(b, c);
      if (ka != kb) return descending ? ka > kb : ka < kb;
      return a.id.name() < b.id.name();
    }
    return descending ? b.id.name() < a.id.name() : a.id.name() < b.id.name();
  });
}

}  // namespace scr::ui
