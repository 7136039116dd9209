#include "data/scene_config.h"

#include "core/error.h"
#include "core/options.h"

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

PinholeCamera camera_from_json(const Json& j, PinholeCamera c, const std::string& where) {
  if (!j.is_object()) fail(where, "camera must be an object {width, height, fx, fy, cx, cy}");
  bool had_size = j.contains("width") || j.contains("height");
  json_get(j, "width", c.width, where);
  json_get(j, "height", c.height, where);
  json_get(j, "fx", c.fx, where);
  json_get(j, "fy", c.fy, where);
  // Principal point defaults to the image centre when the size is given without it.
  if (had_size) {
    c.cx = c.width / 2.0;
    c.cy = c.height / 2.0;
  }
  json_get(j, "cx", c.cx, where);
  json_get(j, "cy", c.cy, where);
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
  return j;
}

SceneConfig SceneConfig::from_json(const Json& j, const std::string& where) {
  SceneConfig c;
  if (!j.is_object()) fail(where, "scene config must be a JSON object");
  static const char* const kKeys[] = {"registration", "color",           "depth",      "color_from_depth",
                                      "depth_unit_m", "color_extension", "description"};
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool known = false;
    for (const char* k : kKeys) known = known || it.key() == k;
    if (!known) fail(where, "unknown key '" + it.key() + "'");
  }
  if (j.contains("registration")) {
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
    const Json& rows = j["color_from_depth"];
    Eigen::Matrix4d m;
    try {
      if (rows.size() != 4) throw Error("need 4 rows");
      for (int r = 0; r < 4; ++r) {
        if (rows[r].size() != 4) throw Error("need 4 columns");
        for (int k = 0; k < 4; ++k) m(r, k) = rows[r][k].get<double>();
      }
    } catch (const std::exception& e) {
      fail(where, std::string("color_from_depth must be a 4x4 array of numbers (") + e.what() + ")");
    }
    c.color_from_depth = Rigid3::from_matrix(m);
  }
  json_get(j, "depth_unit_m", c.depth_unit_m, where);
  json_get(j, "color_extension", c.color_extension, where);
  json_get(j, "description", c.description, where);
  try {
    c.check();
  } catch (const Error& e) {
    fail(where, e.what());
  }
  c.color_from_depth.rotation = nearest_rotation(c.color_from_depth.rotation);
  return c;
}

SceneConfig SceneConfig::load(const fs::path& path) { return from_json(load_json_file(path), path.string()); }

void SceneConfig::save(const fs::path& path) const { save_json_file(path, to_json()); }

}  // namespace scr
