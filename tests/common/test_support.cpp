#include <sys/wait.h>

#include <cstdio>
#include "common/test_support.h"

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <map>
#include <mutex>

#include "core/error.h"
#include "core/rng.h"
#include "data/synth.h"
#include "geometry/rigid.h"

namespace scr::test {

std::optional<fs::path> test_data_dir() {
  const char* env = std::getenv("SCR_TEST_DATA");
  if (!env || !*env) return std::nullopt;
  fs::path p(env);
  if (!fs::is_directory(p)) return std::nullopt;
  return p;
}

TempDir::TempDir() {
  static std::atomic<int> counter{0};
  path_ = fs::temp_directory_path() / ("scr-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  fs::remove_all(path_);
  fs::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

fs::path small_synthetic_scene(const std::string& preset, int width, int height, int train_frames, int test_frames,
                               uint64_t seed) {
  static std::mutex mutex;
  static std::map<std::string, fs::path> made;
  static TempDir root;
  std::lock_guard<std::mutex> lock(mutex);
  std::string key = preset + "-" + std::to_string(width) + "x" + std::to_string(height) + "-" +
                    std::to_string(train_frames) + "-" + std::to_string(test_frames) + "-" + std::to_string(seed);
  if (auto it = made.find(key); it != made.end()) return it->second;
  SynthOptions o;
  o.preset = preset;
  o.seed = seed;
  o.width = width;
  o.height = height;
  o.train_sequences = 1;
  o.train_frames = train_frames;
  o.test_sequences = 1;
  o.test_frames = test_frames;
  fs::path dir = root.path() / key;
  render_synthetic_scene(o, dir);
  made[key] = dir;
  return dir;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

fs::path copy_small_scene(const TempDir& dir) {
  const fs::path src = small_synthetic_scene("room", 160, 120, 6, 3);
  const fs::path dst = dir.path() / "scene";
  fs::copy(src, dst, fs::copy_options::recursive);
  return dst;
}

SceneConfig made_up_calibrated_config() {
  SceneConfig config;
  config.registration = Registration::kCalibrated;
  config.color = {320, 240, 262.5, 262.5, 160, 120};
  config.depth = {320, 240, 292.5, 292.5, 160, 120};
  config.color_from_depth =
      Rigid3(rotation_from_axis_angle(Eigen::Vector3d(0, 2.0 * M_PI / 180, 0)), Eigen::Vector3d(-0.05, 0.0, 0.0));
  return config;
}

SceneOptions no_cache() {
  SceneOptions o;
  o.use_cache = false;
  return o;
}

std::pair<int, std::string> run_capture(const std::string& cmd) {
  std::string out;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return {-1, ""};
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) out.append(buf, n);
  const int status = ::pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

fs::path build_dir() {
  const char* env = std::getenv("SCR_BUILD_DIR");
  return env ? fs::path(env) : fs::current_path();
}

std::string python_with(const std::string& modules) {
  for (const char* python : {"python3", "/usr/bin/python3"}) {
    const std::string cmd = std::string(python) + " -c 'import " + modules + "' > /dev/null 2>&1";
    if (run_capture(cmd).first == 0) return python;
  }
  return "";
}

}  // namespace scr::test
