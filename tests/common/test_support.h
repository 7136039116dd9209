// Shared helpers for the test suites: the real-data folder, temporary folders, small synthetic scenes.
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <optional>
#include <string>

#include "core/fs.h"
#include "data/scene.h"

namespace scr::test {

// $SCR_TEST_DATA (../shared/data in CI) if set and present.
std::optional<fs::path> test_data_dir();

// Skips the current test with a message when $SCR_TEST_DATA is not set.
#define SCR_REQUIRE_TEST_DATA(var)                                                     \
  auto var##_opt = ::scr::test::test_data_dir();                                       \
  if (!var##_opt) GTEST_SKIP() << "SCR_TEST_DATA is not set: skipping real-data test"; \
  const ::scr::fs::path var = *var##_opt

// A fresh empty folder below the system temp dir, removed when the object goes away.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// A small synthetic scene rendered once per test process (and reused): `preset` at width x height with
// `train_frames` / `test_frames` in one training and one test sequence. Lives in the process's temp folder.
fs::path small_synthetic_scene(const std::string& preset = "room", int width = 160, int height = 120,
                               int train_frames = 12, int test_frames = 6, uint64_t seed = 7);

// A writable copy (in `dir`/scene) of a small synthetic room: for tests that break a scene's files.
fs::path copy_small_scene(const TempDir& dir);

// Scene options that neither read nor write the scene-coordinate cache.
SceneOptions no_cache();

// A made-up calibrated (Kinect-like) camera pair at 320x240: colour focal 262.5 px, depth focal 292.5 px, the
// depth camera 5 cm and 2 degrees off the colour camera.
SceneConfig made_up_calibrated_config();

// Runs `f`; returns the message of the scr::Error it throws, or "" when it throws none.
std::string error_of(const std::function<void()>& f);

// The binary folder of the build (for running `scr` from tests): $SCR_BUILD_DIR.
fs::path build_dir();

// Runs the shell command `cmd` and returns (exit status, its stdout); -1 when it did not exit normally.
// Add " 2>&1" to `cmd` to read stderr too.
std::pair<int, std::string> run_capture(const std::string& cmd);

// A Python interpreter that imports `modules` ("numpy", "torch, numpy"): python3 on PATH, else /usr/bin/python3
// (Debian's python3-numpy / python3-torch live there when PATH has another python3); "" when neither does.
std::string python_with(const std::string& modules);

}  // namespace scr::test
