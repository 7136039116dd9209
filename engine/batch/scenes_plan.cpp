#include "batch/scenes_plan.h"

#include <cmath>

#include "core/error.h"

namespace scr {
namespace {

constexpr const char* kPlanFormat = "scr-scenes-plan-1";

template <class T>
T get_key(const Json& j, const char* key, const std::string& where) {
  if (!j.contains(key)) fail(where, std::string("key '") + key + "' is missing");
  try {
    return j.at(key).get<T>();
  } catch (const std::exception&) {
    fail(where, std::string("key '") + key + "': " + j.at(key).dump() + " is not of the expected type");
  }
}

void differences(const Json& a, const Json& b, const std::string& key, const std::string& there,
                 std::vector<std::string>& out) {
  if (a.is_object() && b.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it)
      differences(it.value(), b.contains(it.key()) ? b.at(it.key()) : Json(),
                  key.empty() ? it.key() : key + "." + it.key(), there, out);
    for (auto it = b.begin(); it != b.end(); ++it)
      if (!a.contains(it.key()))
        differences(Json(), it.value(), key.empty() ? it.key() : key + "." + it.key(), there, out);
    return;
  }
  if (a == b) return;
  auto text = [](const Json& j) { return j.is_null() ? std::string("(none)") : j.dump(); };
  std::string ta = text(a), tb = text(b);
  if (ta.size() > 120) ta = ta.substr(0, 117) + "...";
  if (tb.size() > 120) tb = tb.substr(0, 117) + "...";
  out.push_back(key + ": " + ta + " here, " + tb + " in " + there);
}

}  // namespace

Json ScenesPlan::to_json() const {
  Json list = Json::array();
  for (const SceneEntry& s : scenes) list.push_back({{"name", s.name}, {"dir", s.dir.string()}});
  return Json{{"format", kPlanFormat},
              {"source", source.string()},
              {"scenes", list},
              {"train", train},
              {"scene_options",
               {{"config_file", scene.config_file.string()},
                {"registration", scene.registration},
                {"use_cache", scene.use_cache},
                {"cache_dir", scene.cache_dir.string()},
                {"skip_bad_frames", scene.skip_bad_frames},
                {"max_orthonormality_error", scene.pose.max_orthonormality_error}}},
              {"eval", {{"frames", eval_frames}, {"seed", eval_seed}}}};
}

ScenesPlan ScenesPlan::from_json(const Json& j, const std::string& where) {
  if (!j.is_object()) fail(where, "not a JSON object");
  if (get_key<std::string>(j, "format", where) != kPlanFormat)
    fail(where, std::string("not a scenes plan of this version (format '") + kPlanFormat + "' expected)");
  ScenesPlan p;
  p.source = get_key<std::string>(j, "source", where);
  const Json list = get_key<Json>(j, "scenes", where);
  if (!list.is_array() || list.empty()) fail(where, "key 'scenes' is not a list of scenes");
  for (const Json& s : list) {
    const std::string at = where + ": scenes[" + std::to_string(p.scenes.size()) + "]";
    p.scenes.push_back({get_key<std::string>(s, "name", at), get_key<std::string>(s, "dir", at)});
  }
  p.train = get_key<Json>(j, "train", where);
  if (!p.train.is_object()) fail(where, "key 'train' is not an object");
  const Json so = get_key<Json>(j, "scene_options", where);
  const std::string at = where + ": scene_options";
  p.scene.config_file = get_key<std::string>(so, "config_file", at);
  p.scene.registration = get_key<std::string>(so, "registration", at);
  p.scene.use_cache = get_key<bool>(so, "use_cache", at);
  p.scene.cache_dir = get_key<std::string>(so, "cache_dir", at);
  p.scene.skip_bad_frames = get_key<bool>(so, "skip_bad_frames", at);
  p.scene.pose.max_orthonormality_error = get_key<double>(so, "max_orthonormality_error", at);
  const Json ev = get_key<Json>(j, "eval", where);
  p.eval_frames = get_key<int>(ev, "frames", where + ": eval");
  p.eval_seed = get_key<uint64_t>(ev, "seed", where + ": eval");
  if (p.eval_frames < 0) fail(where + ": eval", "frames must be 0 (all) or more");
  try {
    p.scene.check();
  } catch (const Error& e) {
    fail(at, e.what());
  }
  return p;
}

std::optional<size_t> ScenesPlan::find(const std::string& name) const {
  for (size_t i = 0; i < scenes.size(); ++i)
    if (scenes[i].name == name) return i;
  return std::nullopt;
}

fs::path plan_file(const fs::path& out) { return out / "plan.json"; }

ScenesPlan load_plan(const fs::path& out) {
  const fs::path f = plan_file(out);
  std::error_code ec;
  if (!fs::exists(f, ec))
    fail(out.string(),
         "holds no plan.json: not a scenes bench folder (scr bench scenes ROOT --out " + out.string() + " makes one)");
  return ScenesPlan::from_json(load_json_file(f), f.string());
}

std::vector<std::string> plan_differences(const Json& here, const Json& there, const std::string& there_name) {
  std::vector<std::string> out;
  differences(here, there, "", there_name, out);
  return out;
}

void save_plan(const fs::path& out, const ScenesPlan& plan, bool replace) {
  const fs::path f = plan_file(out);
  const Json j = plan.to_json();
  std::error_code ec;
  if (!replace && fs::exists(f, ec)) {
    // Where the scenes were found and the coordinate cache do not change any result: not compared.
    auto compared = [](Json p) {
      p.erase("source");
      if (p.contains("scene_options") && p["scene_options"].is_object()) {
        p["scene_options"].erase("cache_dir");
        p["scene_options"].erase("use_cache");
      }
      return p;
    };
    const Json old = load_json_file(f);
    const std::vector<std::string> diff = plan_differences(compared(j), compared(old), f.string());
    if (diff.empty()) {
      if (old != j) save_json_file(f, j);
      return;
    }
    std::string list;
    for (size_t i = 0; i < diff.size() && i < 8; ++i) list += "\n  " + diff[i];
    if (diff.size() > 8) list += "\n  (" + std::to_string(diff.size() - 8) + " more)";
    fail(out.string(), "holds the results of another plan; differences:" + list +
                           "\n(use another --out, or --force to start this plan over in it)");
  }
  save_json_file(f, j);
}

SceneOutputs scene_outputs(const fs::path& out, const std::string& scene) {
  SceneOutputs o;
  o.dir = out / "scenes" / scene;
  o.model = o.dir / "model";
  o.eval = o.dir / "eval";
  o.status = o.dir / "status.json";
  return o;
}

double scenes_eta_s(int scenes_after_current, double current_elapsed_s, double current_remaining_s,
                    const std::vector<double>& done_scene_s) {
  if (!std::isfinite(current_remaining_s) || current_remaining_s < 0) return std::numeric_limits<double>::quiet_NaN();
  double per_scene = current_elapsed_s + current_remaining_s;
  if (!done_scene_s.empty()) {
    double sum = 0;
    for (double s : done_scene_s) sum += s;
    per_scene = sum / done_scene_s.size();
  }
  return current_remaining_s + std::max(0, scenes_after_current) * per_scene;
}

}  // namespace scr
