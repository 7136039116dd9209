#include "data/scene_config.h"

#include "core/error.h"
#include "core/option_fields.h"
#include "core/options.h"
#include "data/seven_scenes_files.h"

namespace scr {

Json camera_to_json(const PinholeCamera& c) {
  return {{"width", c.width}, {"height", c.height}, {"fx", c.fx}, {"fy", c.fy}, {"cx", c.cx}, {"cy", c.cy}};
}

Json rigid_to_json(const Rigid3& transform) {
  const Eigen::Matrix4d m = transform.matrix();
  Json rows = Json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return rows;
}

namespace {

// A camera's keys, read strictly (core/option_fields.h): width and height integral in [8, 16384] (not 640.9,
// not true, not 1e20), focal lengths in [1, 1e6] px, principal point in [-1e5, 1e5] px; what check() allows.
const std::vector<OptionField<PinholeCamera>>& camera_fields() {
  static const std::vector<OptionField<PinholeCamera>> fields = {
      int_field<PinholeCamera>("width", "", "px", 8, 16384, &PinholeCamera::width, "image width"),
      int_field<PinholeCamera>("height", "", "px", 8, 16384, &PinholeCamera::height, "image height"),
      number_field<PinholeCamera>("fx", "", "px", 1, 1e6, &PinholeCamera::fx, "focal length, x"),
      number_field<PinholeCamera>("fy", "", "px", 1, 1e6, &PinholeCamera::fy, "focal length, y"),
      number_field<PinholeCamera>("cx", "", "px", -1e5, 1e5, &PinholeCamera::cx, "principal point, x"),
      number_field<PinholeCamera>("cy", "", "px", -1e5, 1e5, &PinholeCamera::cy, "principal point, y"),
  };
  return fields;
}

const std::vector<OptionField<SceneConfig>>& scene_config_fields() {
  static const std::vector<OptionField<SceneConfig>> fields = {
      number_field<SceneConfig>("depth_unit_m", "", "m", 1e-6, 1.0, &SceneConfig::depth_unit_m,
                                "metres per depth PNG unit"),
      text_field<SceneConfig>("color_extension", "", "", &SceneConfig::color_extension,
                              ".color.png, .color.jpg or empty"),
      text_field<SceneConfig>("description", "", "", &SceneConfig::description, "free text"),
      int_field<SceneConfig>("test_every", "", "", 2, 1000000, &SceneConfig::test_every,
                             "TUM RGB-D layout: every Nth frame (in time order) is a test frame"),
  };
  return fields;
}

PinholeCamera camera_from_json(const Json& j, PinholeCamera c, const std::string& where) {
  if (!j.is_object()) fail(where, "camera must be an object {width, height, fx, fy, cx, cy}");
  auto given = [&](const char* key) { return j.contains(key) && !j[key].is_null(); };
  const bool had_size = given("width") || given("height");
  fields_merge_json(camera_fields(), j, c, where);
  // Principal point defaults to the image centre when the size is given without it.
  if (had_size && !given("cx")) c.cx = c.width / 2.0;
  if (had_size && !given("cy")) c.cy = c.height / 2.0;
  return c;
}

void check_camera(const PinholeCamera& c, const std::string& name) {
  check_range(name + ".width", c.width, 8, 16384);
  check_range(name + ".height", c.height, 8, 16384);
  check_range(name + ".fx", c.fx, 1.0, 1e6);
  check_range(name + ".fy", c.fy, 1.0, 1e6);
  check_range(name + ".cx", c.cx, -1e5, 1e5);
  check_range(name + ".cy", c.cy, -1e5, 1e5);
}

}  // namespace

std::string to_string(Registration r) { return r == Registration::kCalibrated ? "calibrated" : "none"; }

Registration registration_from_string(const std::string& s) {
  if (s == "calibrated") return Registration::kCalibrated;
  if (s == "none") return Registration::kNone;
  throw Error("registration '" + s + "': expected 'calibrated' or 'none'");
}

Rigid3 kinect_color_from_depth() {
  Eigen::Matrix4d m;
  m << 0.99996518012567637, 0.0026765126468950343, -0.0079041012313000904, -0.025558943178152542,
      -0.0027409311281316700, 0.99996302803027592, -0.0081504520778013286, 0.00010109636268061706,
      0.0078819942130445332, 0.0081718328771890631, 0.99993554558014031, 0.0020318321729487039, 0, 0, 0, 1;
  Rigid3 t = Rigid3::from_matrix(m);
  t.rotation = nearest_rotation(t.rotation);
  return t;
}

void SceneConfig::check() const {
  check_camera(color, "color");
  check_camera(depth, "depth");
  check_range("depth_unit_m", depth_unit_m, 1e-6, 1.0);
  check_that(color_extension.empty() || color_extension == ".color.png" || color_extension == ".color.jpg",
             "color_extension", "must be \".color.png\", \".color.jpg\" or empty (detect)");
  check_that(orthonormality_error(color_from_depth.rotation) < 1e-3, "color_from_depth", "rotation is not orthonormal");
  check_range("test_every", test_every, 2, 1000000);
  for (const std::string& p : poses) check_that(!p.empty(), "poses", "a pose file name is empty");
}

Json SceneConfig::to_json() const {
  Json j;
  j["registration"] = to_string(registration);
  j["color"] = camera_to_json(color);
  j["depth"] = camera_to_json(depth);
  j["color_from_depth"] = rigid_to_json(color_from_depth);
  j["depth_unit_m"] = depth_unit_m;
  j["color_extension"] = color_extension;
  j["description"] = description;
  if (!poses.empty()) j["poses"] = poses;
  if (test_every != SceneConfig().test_every) j["test_every"] = test_every;
  return j;
}

SceneConfig SceneConfig::from_json(const Json& j, const std::string& where, const SceneConfig& base) {
  SceneConfig c = base;
  if (!j.is_object()) fail(where, "scene config must be a JSON object");
  fields_merge_json(scene_config_fields(), j, c, where,
                    {"registration", "color", "depth", "color_from_depth", "poses"});
  if (j.contains("poses") && !j["poses"].is_null()) {
    // One file name or a list of them.
    const Json& p = j["poses"];
    const std::string bad = "poses must be a pose file name or a list of them, found " + p.dump();
    c.poses.clear();
    if (p.is_string()) {
      c.poses.push_back(p.get<std::string>());
    } else if (p.is_array()) {
      for (const Json& e : p) {
        if (!e.is_string()) fail(where, bad);
        c.poses.push_back(e.get<std::string>());
      }
    } else {
      fail(where, bad);
    }
  }
  if (j.contains("registration")) {
    if (!j["registration"].is_string())
      fail(where, "registration: " + j["registration"].dump() + " is not text ('calibrated' or 'none')");
    try {
      c.registration = registration_from_string(j["registration"].get<std::string>());
    } catch (const std::exception& e) {
      fail(where, e.what());
    }
  }
  if (j.contains("color")) c.color = camera_from_json(j["color"], c.color, where + ": color");
  if (j.contains("depth")) c.depth = camera_from_json(j["depth"], c.depth, where + ": depth");
  if (c.registration == Registration::kNone) {
    // Registered depth: one camera. Given only one of the two, it is both.
    if (j.contains("color") && !j.contains("depth")) c.depth = c.color;
    if (j.contains("depth") && !j.contains("color")) c.color = c.depth;
  }
  if (j.contains("color_from_depth")) {
    // A 4x4 array of finite numbers, last row 0 0 0 1, |t| within the pose bound; the rotation is checked
    // by check().
    const Json& rows = j["color_from_depth"];
    const std::string bad = "color_from_depth must be a 4x4 array of numbers (an array of 4 rows of 4)";
    if (!rows.is_array() || rows.size() != 4) fail(where, bad);
    Eigen::Matrix4d m;
    for (int r = 0; r < 4; ++r) {
      if (!rows[r].is_array() || rows[r].size() != 4) fail(where, bad);
      for (int k = 0; k < 4; ++k) {
        if (!rows[r][k].is_number()) fail(where, bad + ", found " + rows[r][k].dump());
        m(r, k) = rows[r][k].get<double>();
      }
    }
    if (!m.allFinite()) fail(where, "color_from_depth: entries must be finite");
    if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-6)
      fail(where, "color_from_depth: the last row must be 0 0 0 1");
    if (m.topRightCorner<3, 1>().cwiseAbs().maxCoeff() > kMaxPoseTranslationM)
      fail(where, "color_from_depth: translation beyond 1000000 m");
    c.color_from_depth = Rigid3::from_matrix(m);
  }
  try {
    c.check();
  } catch (const Error& e) {
    fail(where, e.what());
  }
  c.color_from_depth.rotation = nearest_rotation(c.color_from_depth.rotation);
  return c;
}

SceneConfig SceneConfig::from_json(const Json& j, const std::string& where) {
  return from_json(j, where, SceneConfig());
}

SceneConfig SceneConfig::load(const fs::path& path, const SceneConfig& base) {
  return from_json(load_json_file(path), path.string(), base);
}

SceneConfig SceneConfig::load(const fs::path& path) { return load(path, SceneConfig()); }

void SceneConfig::save(const fs::path& path) const { save_json_file(path, to_json()); }

}  // namespace scr
