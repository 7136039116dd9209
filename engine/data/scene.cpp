#include "data/scene.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <regex>
#include <sstream>

#include "core/error.h"
#include "core/log.h"
#include "core/option_fields.h"
#include "core/options.h"
#include "data/image_io.h"
#include "data/registration.h"

namespace scr {
namespace {

std::string file_stamp(const fs::path& p) {
  std::error_code ec;
  auto size = fs::file_size(p, ec);
  if (ec) return "missing";
  auto mtime = fs::last_write_time(p, ec).time_since_epoch().count();
  return std::to_string(size) + "@" + std::to_string(mtime);
}

PinholeCamera parse_intrinsics_file(const fs::path& path, PinholeCamera base) {
  std::istringstream in(read_file_text(path));
  double fx, fy, cx, cy;
  if (!(in >> fx >> fy >> cx >> cy)) fail(path.string(), "expected four numbers: fx fy cx cy (pixels)");
  // The bounds of a scene config's camera (scene_config.cpp): focal lengths in [1, 1e6] px, principal point in
  // [-1e5, 1e5] px. 1e300 or inf would give no valid pixel and "nan cm" further on.
  if (!(fx >= 1 && fx <= 1e6 && fy >= 1 && fy <= 1e6))
    fail(path.string(),
         "focal lengths must be in [1, 1000000] px, found fx " + format_number(fx) + ", fy " + format_number(fy));
  if (!(cx >= -1e5 && cx <= 1e5 && cy >= -1e5 && cy <= 1e5))
    fail(path.string(), "principal point must be in [-100000, 100000] px, found cx " + format_number(cx) + ", cy " +
                            format_number(cy));
  base.fx = fx;
  base.fy = fy;
  base.cx = cx;
  base.cy = cy;
  return base;
}

}  // namespace

std::string to_string(Split split) { return split == Split::kTrain ? "train" : "test"; }

Split split_from_string(const std::string& s) {
  if (s == "train") return Split::kTrain;
  if (s == "test") return Split::kTest;
  throw Error("unknown split '" + s + "': expected 'train' or 'test'");
}

void SceneOptions::check() const {
  check_that((width == 0) == (height == 0), "width/height", "set both or neither");
  if (width) {
    check_range("width", width, 8, 16384);
    check_range("height", height, 8, 16384);
  }
  if (!registration.empty()) registration_from_string(registration);
  check_range("pose.max_orthonormality_error", pose.max_orthonormality_error, 0.0, 0.5);
}

Scene Scene::open(const fs::path& dir, const SceneOptions& options) {
  options.check();
  Scene s;
  s.options_ = options;
  std::error_code ec;
  const bool is_dir = fs::is_directory(dir, ec);
  if (ec && ec != std::errc::no_such_file_or_directory)
    fail(dir.string(), "cannot open the scene folder (" + ec.message() + ")");
  if (!is_dir) fail(dir.string(), "scene folder not found (or not a folder)");
  s.dir_ = fs::absolute(dir).lexically_normal();
  if (s.dir_.filename().empty()) s.dir_ = s.dir_.parent_path();

  fs::path config_file = options.config_file;
  if (config_file.empty() && fs::exists(s.dir_ / "scr_scene.json", ec)) config_file = s.dir_ / "scr_scene.json";
  if (!config_file.empty()) s.config_ = SceneConfig::load(config_file);
  if (!options.registration.empty()) s.config_.registration = registration_from_string(options.registration);

  auto list_split = [&](const char* file, std::vector<std::string>& seqs, std::vector<FrameId>& frames) {
    fs::path split_path = s.dir_ / file;
    std::vector<std::string> named = read_split_file(split_path);
    for (const std::string& seq : named) {
      fs::path seq_dir = s.dir_ / seq;
      std::error_code ec;
      const bool is_dir = fs::is_directory(seq_dir, ec);
      if (ec && ec != std::errc::no_such_file_or_directory)  // a symlink loop, no permission
        fail(seq_dir.string(), "cannot open the sequence folder (" + ec.message() + ")");
      if (!is_dir) {
        std::string msg = split_path.string() + ": names " + seq + " but " + seq_dir.string() + " does not exist";
        if (!options.skip_bad_frames) throw Error(msg);
        log_warn(msg, " (skipped)");
        continue;
      }
      seqs.push_back(seq);
      static const std::regex kColor(R"(^frame-(\d+)\.color\.(png|jpg)$)");
      fs::directory_iterator it(seq_dir, ec), end;
      for (; !ec && it != end; it.increment(ec)) {
        std::smatch m;
        std::string fname = it->path().filename().string();
        if (!std::regex_match(fname, m, kColor)) continue;
        std::string ext = ".color." + m[2].str();
        if (s.color_ext_.empty()) s.color_ext_ = s.config_.color_extension.empty() ? ext : s.config_.color_extension;
        if (ext != s.color_ext_) continue;
        // A frame number must fit FrameId's int (7-Scenes: 6 digits). A stray file with a larger number is
        // not a frame of this scene: skipped with a warning that names it, so one odd file does not make the
        // scene unopenable.
        const std::string digits = m[1].str();
        const size_t nz = std::min(digits.find_first_not_of('0'), digits.size());
        if (digits.size() - nz > 9) {
          log_warn(it->path().string(), ": frame number ", digits,
                   " is too large (at most 999999999): not a frame (skipped)");
          continue;
        }
        frames.push_back({seq, std::stoi(digits.substr(nz).empty() ? "0" : digits.substr(nz))});
      }
      if (ec) fail(seq_dir.string(), "cannot list the sequence folder (" + ec.message() + ")");
    }
    std::sort(frames.begin(), frames.end());
    if (frames.empty())
      fail(split_path.string(), "split has no frames (no frame-NNNNNN.color.png/.jpg in its sequences)");
  };
  list_split("TrainSplit.txt", s.train_seqs_, s.train_);
  list_split("TestSplit.txt", s.test_seqs_, s.test_);

  if (options.use_cache) {
    fs::path root = options.cache_dir.empty() ? default_cache_dir() : options.cache_dir;
    s.cache_ = CoordinateCache(root / "coords-v2" / hex64(fnv1a64(s.dir_.string())));
  }
  return s;
}

const PinholeCamera& Scene::full_camera() const {
  return config_.registration == Registration::kCalibrated ? config_.color : config_.depth;
}

PinholeCamera Scene::camera() const {
  if (options_.width == 0) return full_camera();
  return full_camera().scaled_to(options_.width, options_.height);
}

Scene::FramePaths Scene::paths(const FrameId& id) const {
  fs::path base = dir_ / id.sequence / id.stem();
  FramePaths p;
  p.color = base.string() + color_ext_;
  p.depth = base.string() + ".depth.png";
  p.pose = base.string() + ".pose.txt";
  p.intrinsics = base.string() + ".intrinsics.txt";
  return p;
}

PinholeCamera Scene::full_camera(const FrameId& id) const {
  fs::path intr = paths(id).intrinsics;
  std::error_code ec;
  if (fs::exists(intr, ec)) return parse_intrinsics_file(intr, full_camera());
  return full_camera();
}

Rigid3 Scene::load_world_from_cam(const FrameId& id) const {
  return color_world_from_cam(read_pose_file(paths(id).pose, options_.pose), config_);
}

cv::Mat Scene::load_depth(const FrameId& id) const { return read_depth_image(paths(id).depth); }

std::string Scene::cache_key(const FrameId& id, const PinholeCamera& out) const {
  FramePaths p = paths(id);
  std::ostringstream key;
  key.precision(17);
  key << "v1|" << p.depth.string() << '|' << file_stamp(p.depth) << '|' << file_stamp(p.pose) << '|'
      << file_stamp(p.intrinsics) << '|' << config_.to_json().dump() << '|' << out.width << 'x' << out.height << '|'
      << out.fx << ',' << out.fy << ',' << out.cx << ',' << out.cy << '|' << options_.pose.max_orthonormality_error;
  return key.str();
}

Frame Scene::load(const FrameId& id) const {
  FramePaths p = paths(id);
  Frame f;
  f.id = id;
  PinholeCamera full = full_camera(id);
  PinholeCamera out = options_.width ? full.scaled_to(options_.width, options_.height) : full;

  cv::Mat color = read_color_image(p.color);
  if (color.cols != full.width || color.rows != full.height)
    fail(p.color.string(), "image is " + std::to_string(color.cols) + "x" + std::to_string(color.rows) +
                               ", the scene's camera is " + std::to_string(full.width) + "x" +
                               std::to_string(full.height));
  if (out.width != full.width || out.height != full.height)
    cv::resize(color, f.color, cv::Size(out.width, out.height), 0, 0, cv::INTER_AREA);
  else
    f.color = color;

  Rigid3 world_from_file_cam = read_pose_file(p.pose, options_.pose);
  f.world_from_cam = color_world_from_cam(world_from_file_cam, config_);
  f.camera = out;

  std::string key;
  fs::path rel =
      fs::path(std::to_string(out.width) + "x" + std::to_string(out.height) + "-" + to_string(config_.registration)) /
      id.sequence / (id.stem() + ".bin");
  if (cache_.enabled()) {
    key = cache_key(id, out);
    if (auto hit = cache_.get(rel, key); hit && hit->cols == out.width && hit->rows == out.height) {
      f.coords = *hit;
      f.mask.create(out.height, out.width, CV_8UC1);
      for (int v = 0; v < out.height; ++v) {
        const cv::Vec3f* c = f.coords.ptr<cv::Vec3f>(v);
        uint8_t* m = f.mask.ptr<uint8_t>(v);
        for (int u = 0; u < out.width; ++u) m[u] = std::isnan(c[u][0]) ? 0 : 255;
      }
      return f;
    }
  }
  cv::Mat depth = read_depth_image(p.depth);
  CoordinateImage ci;
  try {
    ci = compute_scene_coordinates(depth, world_from_file_cam, config_, full, out);
  } catch (const Error& e) {
    fail(p.depth.string(), e.what());
  }
  f.coords = ci.coords;
  f.mask = ci.mask;
  if (cache_.enabled()) cache_.put(rel, key, f.coords);
  return f;
}

std::optional<Frame> Scene::load_or_skip(const FrameId& id) const {
  try {
    return load(id);
  } catch (const Error& e) {
    if (!options_.skip_bad_frames) throw;
    log_warn(e.what(), " (frame ", id.name(), " skipped)");
    return std::nullopt;
  }
}

}  // namespace scr
