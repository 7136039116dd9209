#include "eval/scenes_table.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

#include "core/error.h"
#include "core/option_fields.h"
#include "core/progress.h"
#include "core/text.h"
#include "eval/report.h"

namespace scr {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The paper's Table 1 figures this project holds: the issue gives redkitchen, the average and the complete
// figure; the other scenes' figures were not found in a source we could check (docs/scenes.md).
struct PaperScene {
  const char* name;
  double within_share;  // NaN: the paper has the scene, this project does not hold its figure
};
const PaperScene kPaperScenes[] = {{"chess", kNaN},   {"fire", kNaN},        {"heads", kNaN}, {"office", kNaN},
                                   {"pumpkin", kNaN}, {"redkitchen", 0.604}, {"stairs", kNaN}};
constexpr PaperTotals kPaperTotals{0.629, 0.649};

std::string fixed(double x, const char* fmt) { return std::isnan(x) ? "n/a" : format_fixed(x, fmt); }
std::string percent(double share) { return std::isfinite(share) ? fixed(100 * share, "%.1f") + " %" : "n/a"; }
// "3.40 deg", "inf deg" (more than half the frames failed), "n/a" (no frame): a unit only beside a number.
std::string with_unit(double x, const char* fmt, const char* unit) {
  return std::isnan(x) ? "n/a" : fixed(x, fmt) + " " + unit;
}
std::string duration(double s) { return std::isfinite(s) ? format_duration(s) : ""; }
Json number_or_null(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }
Json optional_json(const std::optional<double>& x) { return x ? Json(*x) : Json(nullptr); }

double mean_of(const std::vector<double>& v) {
  if (v.empty()) return kNaN;
  double s = 0;
  for (double x : v) s += x;
  return s / v.size();
}

// A CSV cell: quoted (with "" for a quote) when it holds a comma, a quote or a line break.
std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}
std::string csv_number(double x) { return std::isfinite(x) ? fixed(x, "%.6g") : (std::isinf(x) ? "inf" : ""); }

// A Markdown cell: '|' escaped and line breaks folded, so a message cannot break the table.
std::string md_cell(std::string s) {
  std::string out;
  for (char c : s) {
    if (c == '|')
      out += "\\|";
    else if (c == '\n' || c == '\r')
      out += ' ';
    else
      out += c;
  }
  return out;
}

std::string threshold_label(double m) { return fixed(100 * m, "%g") + " cm"; }

}  // namespace

std::string to_string(SceneState state) {
  switch (state) {
    case SceneState::kDone:
      return "done";
    case SceneState::kFailed:
      return "failed";
    case SceneState::kMissing:
      return "missing";
  }
  return "missing";
}

SceneTableRow read_scene_evaluation(const std::string& name, const fs::path& eval_dir) {
  const fs::path summary_file = eval_dir / "summary.json";
  const fs::path frames_file = eval_dir / "frames.csv";
  const Json summary = load_json_file(summary_file);
  const std::string where = summary_file.string();
  if (!summary.is_object()) fail(where, "not a JSON object");
  auto number = [&](const char* key) {
    if (!summary.contains(key) || !summary.at(key).is_number())
      fail(where, std::string("key '") + key + "' is missing or not a number");
    return summary.at(key).get<double>();
  };
  PoseThresholds thresholds;
  thresholds.translation_m = number("threshold_translation_m");
  thresholds.rotation_deg = number("threshold_rotation_deg");
  const double frames_said = number("frames");
  if (!summary.contains("coordinates")) fail(where, "key 'coordinates' is missing");
  SceneTableRow row;
  row.name = name;
  row.coordinates = coordinate_accuracy_from_json(summary.at("coordinates"), where + ": coordinates");
  row.frames = read_frames_csv(frames_file);
  if (static_cast<double>(row.frames.size()) != frames_said)
    fail(frames_file.string(), "holds " + std::to_string(row.frames.size()) + " frames, but " +
                                   summary_file.filename().string() + " says " + format_number(frames_said));
  std::set<std::string> seen;
  for (const FrameEvaluation& f : row.frames)
    if (!seen.insert(f.frame).second) fail(frames_file.string(), "frame " + f.frame + " is listed twice");
  row.summary = summarize_poses(name, row.frames, thresholds);
  row.state = SceneState::kDone;
  return row;
}

std::optional<double> paper_within_share(const std::string& scene) {
  const std::string n = lower(scene);
  for (const PaperScene& p : kPaperScenes)
    if (n == p.name && std::isfinite(p.within_share)) return p.within_share;
  return std::nullopt;
}

std::optional<PaperTotals> paper_totals(const std::vector<std::string>& names) {
  std::set<std::string> given, paper;
  for (const std::string& n : names) given.insert(lower(n));
  for (const PaperScene& p : kPaperScenes) paper.insert(p.name);
  if (given != paper || names.size() != paper.size()) return std::nullopt;
  return kPaperTotals;
}

ScenesTable make_scenes_table(std::vector<SceneTableRow> rows, const PoseThresholds& thresholds) {
  thresholds.check();
  ScenesTable t;
  t.thresholds = thresholds;
  std::vector<std::vector<FrameEvaluation>> all_frames;
  std::vector<double> within, rot, trans;
  std::vector<std::vector<double>> coord_shares;
  const SceneTableRow* first = nullptr;
  std::vector<std::string> names;
  for (SceneTableRow& r : rows) {
    names.push_back(r.name);
    if (r.state != SceneState::kDone) continue;
    if (!first) {
      first = &r;
      coord_shares.resize(r.coordinates.thresholds_m.size());
    } else if (r.coordinates.thresholds_m != first->coordinates.thresholds_m) {
      fail(r.name, "its coordinate thresholds differ from those of " + first->name + " (one table needs one set)");
    }
    r.summary = summarize_poses(r.name, r.frames, thresholds);
    ++t.done;
    within.push_back(r.summary.within_share);
    rot.push_back(r.summary.median_rotation_deg);
    trans.push_back(r.summary.median_translation_m);
    for (size_t k = 0; k < coord_shares.size(); ++k) coord_shares[k].push_back(r.coordinates.share_within(k));
    all_frames.push_back(r.frames);
    t.complete_coordinates.add(r.coordinates);
  }
  t.average_within_share = mean_of(within);
  t.average_median_rotation_deg = mean_of(rot);
  t.average_median_translation_m = mean_of(trans);
  for (const auto& s : coord_shares) t.average_coordinate_share.push_back(mean_of(s));
  t.complete = summarize_complete(all_frames, thresholds);
  t.paper = paper_totals(names);
  t.rows = std::move(rows);
  return t;
}

std::string format_scenes_markdown(const ScenesTable& t) {
  std::ostringstream os;
  const std::vector<double>& cth = t.complete_coordinates.thresholds_m;
  char within_head[64];
  std::snprintf(within_head, sizeof within_head, "%g cm, %g deg", 100 * t.thresholds.translation_m,
                t.thresholds.rotation_deg);
  os << "| scene | test frames | " << within_head << " | paper | median rotation | median translation |";
  for (double d : cth) os << " coordinates within " << threshold_label(d) << " |";
  os << " training | evaluation | Figure 3 |\n|---|---:|---:|---:|---:|---:|";
  for (size_t k = 0; k < cth.size(); ++k) os << "---:|";
  os << "---:|---:|---|\n";
  for (const SceneTableRow& r : t.rows) {
    const std::optional<double> paper = paper_within_share(r.name);
    const std::string paper_cell = paper ? percent(*paper) : "";
    os << "| " << md_cell(r.name) << " | ";
    if (r.state != SceneState::kDone) {
      os << " | **" << to_string(r.state) << "** | " << paper_cell << " | | |";
      for (size_t k = 0; k < cth.size(); ++k) os << " |";
      os << " | | |\n";
      continue;
    }
    const PoseSummary& s = r.summary;
    os << s.frames << " | " << percent(s.within_share) << " (" << s.within << ") | " << paper_cell << " | "
       << with_unit(s.median_rotation_deg, "%.2f", "deg") << " | "
       << with_unit(100 * s.median_translation_m, "%.1f", "cm") << " |";
    for (size_t k = 0; k < cth.size(); ++k) os << " " << percent(r.coordinates.share_within(k)) << " |";
    os << " " << duration(r.train_s) << " | " << duration(r.eval_s) << " | ";
    if (!r.figure3_rotation.empty())
      os << "[rotation](" << r.figure3_rotation << "), [translation](" << r.figure3_translation << ")";
    os << " |\n";
  }
  auto paper_total = [&](bool complete) {
    return t.paper ? percent(complete ? t.paper->complete : t.paper->average) : std::string();
  };
  os << "| **Average** (" << t.done << (t.done == 1 ? " scene" : " scenes") << ") | | "
     << percent(t.average_within_share) << " | " << paper_total(false) << " | "
     << with_unit(t.average_median_rotation_deg, "%.2f", "deg") << " | "
     << with_unit(100 * t.average_median_translation_m, "%.1f", "cm") << " |";
  for (double s : t.average_coordinate_share) os << " " << percent(s) << " |";
  os << " | | |\n";
  const PoseSummary& c = t.complete;
  os << "| **Complete** | " << c.frames << " | " << percent(c.frames ? c.within_share : kNaN) << " (" << c.within
     << ") | " << paper_total(true) << " | " << with_unit(c.median_rotation_deg, "%.2f", "deg") << " | "
     << with_unit(100 * c.median_translation_m, "%.1f", "cm") << " |";
  for (size_t k = 0; k < cth.size(); ++k)
    os << " " << percent(t.complete_coordinates.compared ? t.complete_coordinates.share_within(k) : kNaN) << " |";
  os << " | | |\n";
  bool heading = false;
  for (const SceneTableRow& r : t.rows) {
    if (r.state == SceneState::kDone) continue;
    if (!heading) os << "\nNot in the average and the complete figures:\n\n";
    heading = true;
    os << "- " << md_cell(r.name) << ": " << to_string(r.state) << ": " << md_cell(r.message) << "\n";
  }
  os << "\nAverage: the mean of the scenes' figures; Complete: all their test frames (and coordinates) pooled. "
        "The paper's column: its Table 1 where this project holds the figure (docs/scenes.md).\n";
  return os.str();
}

std::string format_scenes_csv(const ScenesTable& t) {
  std::ostringstream os;
  const std::vector<double>& cth = t.complete_coordinates.thresholds_m;
  os << "scene,state,frames,within,within_share,paper_within_share,median_rotation_deg,median_translation_m";
  for (double d : cth) os << ",coord_within_" << fixed(d, "%g") << "m";
  os << ",train_s,eval_s,message\n";
  for (const SceneTableRow& r : t.rows) {
    const std::optional<double> paper = paper_within_share(r.name);
    os << csv_cell(r.name) << ',' << to_string(r.state) << ',';
    if (r.state == SceneState::kDone) {
      const PoseSummary& s = r.summary;
      os << s.frames << ',' << s.within << ',' << csv_number(s.within_share) << ',' << (paper ? csv_number(*paper) : "")
         << ',' << csv_number(s.median_rotation_deg) << ',' << csv_number(s.median_translation_m);
      for (size_t k = 0; k < cth.size(); ++k) os << ',' << csv_number(r.coordinates.share_within(k));
    } else {
      os << ",,," << (paper ? csv_number(*paper) : "") << ",,";
      for (size_t k = 0; k < cth.size(); ++k) os << ',';
    }
    os << ',' << csv_number(r.train_s) << ',' << csv_number(r.eval_s) << ',' << csv_cell(r.message) << '\n';
  }
  os << "Average,," << t.done << ",," << csv_number(t.average_within_share) << ','
     << (t.paper ? csv_number(t.paper->average) : "") << ',' << csv_number(t.average_median_rotation_deg) << ','
     << csv_number(t.average_median_translation_m);
  for (double s : t.average_coordinate_share) os << ',' << csv_number(s);
  os << ",,,\"frames column: the number of scenes averaged\"\n";
  const PoseSummary& c = t.complete;
  os << "Complete,," << c.frames << ',' << c.within << ',' << csv_number(c.frames ? c.within_share : kNaN) << ','
     << (t.paper ? csv_number(t.paper->complete) : "") << ',' << csv_number(c.median_rotation_deg) << ','
     << csv_number(c.median_translation_m);
  for (size_t k = 0; k < cth.size(); ++k)
    os << ',' << csv_number(t.complete_coordinates.compared ? t.complete_coordinates.share_within(k) : kNaN);
  os << ",,,\n";
  return os.str();
}

Json scenes_table_to_json(const ScenesTable& t) {
  Json scenes = Json::array();
  for (const SceneTableRow& r : t.rows) {
    Json j = {{"name", r.name},
              {"state", to_string(r.state)},
              {"paper_within_share", optional_json(paper_within_share(r.name))},
              {"train_s", number_or_null(r.train_s)},
              {"eval_s", number_or_null(r.eval_s)}};
    if (r.state == SceneState::kDone) {
      j["frames"] = r.summary.frames;
      j["within"] = r.summary.within;
      j["within_share"] = r.summary.within_share;
      j["median_rotation_deg"] = number_or_null(r.summary.median_rotation_deg);
      j["median_translation_m"] = number_or_null(r.summary.median_translation_m);
      j["coordinates"] = coordinate_accuracy_to_json(r.coordinates);
      if (!r.figure3_rotation.empty())
        j["figure3"] = {{"rotation", r.figure3_rotation}, {"translation", r.figure3_translation}};
    } else {
      j["message"] = r.message;
    }
    scenes.push_back(j);
  }
  Json average = {{"scenes", t.done},
                  {"within_share", number_or_null(t.average_within_share)},
                  {"paper_within_share", t.paper ? Json(t.paper->average) : Json(nullptr)},
                  {"median_rotation_deg", number_or_null(t.average_median_rotation_deg)},
                  {"median_translation_m", number_or_null(t.average_median_translation_m)}};
  Json shares = Json::array();
  for (size_t k = 0; k < t.average_coordinate_share.size(); ++k)
    shares.push_back({{"threshold_m", t.complete_coordinates.thresholds_m[k]},
                      {"share_within", number_or_null(t.average_coordinate_share[k])}});
  average["coordinates"] = shares;
  Json complete = summary_to_json(t.complete);
  complete["paper_within_share"] = t.paper ? Json(t.paper->complete) : Json(nullptr);
  complete["coordinates"] = coordinate_accuracy_to_json(t.complete_coordinates);
  return Json{
      {"thresholds", {{"translation_m", t.thresholds.translation_m}, {"rotation_deg", t.thresholds.rotation_deg}}},
      {"scenes", scenes},
      {"average", average},
      {"complete", complete}};
}

}  // namespace scr
