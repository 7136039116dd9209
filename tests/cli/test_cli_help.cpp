// Every `scr` command listed in the top-level usage answers --help with exit status 0, and no option is
// declared twice (two declarations of one name would silently shadow each other).
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <memory>
#include <regex>
#include <set>
#include <sstream>
#include <vector>

#include "common/test_support.h"
#include "core/json_io.h"
#include "data/scene.h"

namespace scr {
namespace {

// Runs `cmd`, returns (exit status, stdout + stderr, or stdout alone).
std::pair<int, std::string> capture(const std::string& cmd, bool with_stderr = true) {
  return test::run_capture(with_stderr ? cmd + " 2>&1" : cmd);
}

// The built `scr`, and the same quoted for a shell command line.
fs::path scr_binary() { return test::build_dir() / "bin" / "scr"; }
std::string scr_command() { return "'" + scr_binary().string() + "'"; }

TEST(cli, every_command_has_a_help_without_duplicate_options) {
  ASSERT_TRUE(fs::exists(scr_binary())) << scr_binary();
  auto [usage_rc, usage] = capture(scr_command());
  EXPECT_NE(usage_rc, 0) << "scr without a command should fail with its usage";
  // The command list: lines "  name [sub]   description" after "commands:".
  std::vector<std::string> commands;
  std::istringstream in(usage.substr(usage.find("commands:")));
  std::string line;
  std::regex row(R"(^  ([a-z]+(?: [a-z]+)?)\s{2,}\S.*$)");
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_match(line, m, row)) commands.push_back(m[1]);
  }
  ASSERT_GE(commands.size(), 8u) << usage;
  for (const std::string& c : commands) {
    auto [rc, help] = capture(scr_command() + " " + c + " --help");
    EXPECT_EQ(rc, 0) << c << ":\n" << help;
    EXPECT_NE(help.find("usage: scr " + c), std::string::npos) << help;
    std::set<std::string> seen;
    std::istringstream h(help);
    std::regex opt(R"(^  --([a-z0-9-]+)(?: .*)?$)");
    while (std::getline(h, line)) {
      std::smatch m;
      if (!std::regex_match(line, m, opt)) continue;
      EXPECT_TRUE(seen.insert(m[1]).second) << "scr " << c << ": --" << m[1] << " listed twice";
    }
    EXPECT_TRUE(seen.count("help")) << c;
    auto [rc_h, help_h] = capture(scr_command() + " " + c + " -h");  // -h is --help everywhere
    EXPECT_EQ(rc_h, 0) << c << " -h:\n" << help_h;
    EXPECT_EQ(help_h, help) << c;
  }
}

// Numbers a flag cannot hold are usage errors (exit 2) naming the flag, not a silent wrap-around or infinity.
TEST(cli, out_of_range_numbers_are_usage_errors_naming_the_flag) {
  std::vector<std::string> cases = {"localize --oracle --scene /nonexistent --hypotheses -99999999999"};
#ifdef SCR_TEST_TRAIN_COMMANDS  // scr train exists (built with LibTorch)
  for (const char* c : {"train --print-config --steps 99999999999", "train --print-config --lr 1e999",
                        "train --print-config --seed 99999999999999999999999"})
    cases.push_back(c);
#endif
  for (const std::string& args : cases) {
    auto [rc, text] = capture(scr_command() + " " + args);
    EXPECT_EQ(rc, 2) << args << ":\n" << text;
    const std::string flag = args.substr(args.rfind("--"), args.rfind(' ') - args.rfind("--"));
    EXPECT_NE(text.find("option " + flag), std::string::npos) << args << ":\n" << text;
    EXPECT_NE(text.find("out of range"), std::string::npos) << args << ":\n" << text;
  }
#ifdef SCR_TEST_TRAIN_COMMANDS
  auto [rc, text] = capture(scr_command() + " train --print-config --steps 2000000000");  // max_steps's largest
  EXPECT_EQ(rc, 0) << text;
#endif
}

// The solver's flags come from its registry (solver_fields): each is listed with the struct's default, and
// a value outside its range is a usage error naming the flag.
TEST(cli, solver_flags_come_from_the_registry) {
  auto [rc, help] = capture(scr_command() + " localize --help");  // (eval needs LibTorch; localize not)
  ASSERT_EQ(rc, 0) << help;
  for (const char* line : {"--hypotheses K", "--tau PX", "--refinement-steps R", "--refinement-inliers P",
                           "--refinement-min-inliers Q", "--threads N"})
    EXPECT_NE(help.find(line), std::string::npos) << line << " in:\n" << help;
  EXPECT_NE(help.find("(default: 256)"), std::string::npos) << help;
  EXPECT_NE(help.find("(default: 10)"), std::string::npos) << help;
  auto [rc_tau, tau] = capture(scr_command() + " localize --oracle --scene /nonexistent --tau 0");
  EXPECT_EQ(rc_tau, 2) << tau;
  EXPECT_NE(tau.find("--tau"), std::string::npos) << tau;
  auto [rc_k, k] = capture(scr_command() + " localize --oracle --scene /nonexistent --hypotheses 0");
  EXPECT_EQ(rc_k, 2) << k;
  EXPECT_NE(k.find("--hypotheses"), std::string::npos) << k;
}

// `scr train --print-config ARGS`, parsed; a failed run or unparsable output fails the test.
Json print_config(const std::string& args) {
  auto [rc, text] = capture(scr_command() + " train --print-config " + args, /*with_stderr=*/false);
  EXPECT_EQ(rc, 0) << args << ":\n" << text;
  try {
    return Json::parse(text);
  } catch (const std::exception& e) {
    ADD_FAILURE() << args << ": not JSON (" << e.what() << "):\n" << text;
    return Json();
  }
}

// `scr train --print-config` prints the options the preset, --config and the flags resolve to, as a config
// that --config reads back whole (scripts/demo.sh names its model folder after a hash of it).
TEST(cli, train_print_config_resolves_preset_config_and_flags) {
#ifndef SCR_TEST_TRAIN_COMMANDS
  GTEST_SKIP() << "scr was built without LibTorch (SCR_WITH_TORCH=OFF): no scr train";
#endif
  test::TempDir dir;
  const fs::path config = dir.path() / "config.json";
  save_json_file(config, Json{{"learning_rate", 0.0007},
                              {"batch_size", 12},
                              {"device", "cpu"},
                              {"augmentation", {{"translation_max_m", 0.9}}}});
  const Json cpu = print_config("--preset cpu");
  const Json paper = print_config("--preset paper");
  const Json printed = print_config("--preset cpu --steps 7 --batch 6 --config '" + config.string() + "'");
  ASSERT_TRUE(cpu.is_object() && paper.is_object() && printed.is_object());
  EXPECT_NE(cpu.at("input_width"), paper.at("input_width"));
  EXPECT_EQ(printed.at("max_steps"), 7);  // the flag
  EXPECT_EQ(printed.at("minutes"), 0);    // which turns the preset's time budget off
  EXPECT_GT(cpu.at("minutes").get<double>(), 0.0);
  EXPECT_EQ(printed.at("batch_size"), 6);  // the flag over the config
  EXPECT_EQ(printed.at("device"), "cpu");  // the config's, no flag
  EXPECT_EQ(print_config("--preset cpu --device cuda --config '" + config.string() + "'").at("device"), "cuda");
  EXPECT_DOUBLE_EQ(printed.at("learning_rate").get<double>(), 0.0007);  // the config
  EXPECT_DOUBLE_EQ(printed.at("augmentation").at("translation_max_m").get<double>(), 0.9);
  EXPECT_EQ(printed.at("width"), cpu.at("width"));  // the preset's, kept
  EXPECT_EQ(printed.at("augmentation").at("rotation_max_deg"), cpu.at("augmentation").at("rotation_max_deg"));

  // Complete: applied over the other preset it gives the same options back.
  const fs::path printed_file = dir.path() / "printed.json";
  save_json_file(printed_file, printed);
  EXPECT_EQ(print_config("--preset paper --config '" + printed_file.string() + "'"), printed);

  // Printed after the options are checked: an invalid combination is an error, not a config.
  auto [rc, text] = capture(scr_command() + " train --print-config --batch 0");
  EXPECT_NE(rc, 0) << text;
  EXPECT_NE(text.find("batch"), std::string::npos) << text;
}

// Issue 18, item 10, through the real commands: `scr eval` prints no "nan" (a mean over no pixel is "n/a"),
// `--dump` below a regular file is a named error (tests run as root: a read-only folder would be writable),
// and `scr localize` quotes an image path with a space in its pose line.
TEST(cli, eval_and_localize_output_and_unwritable_dump) {
#ifndef SCR_TEST_TRAIN_COMMANDS
  GTEST_SKIP() << "scr was built without LibTorch (SCR_WITH_TORCH=OFF): no scr train";
#endif
  test::TempDir dir;
  const fs::path scene = test::small_synthetic_scene("room", 160, 120, 4, 2);
  const fs::path model = dir.path() / "model";
  auto [trc, ttext] = capture(scr_command() + " train --preset cpu-table1 --steps 2 --scene '" + scene.string() +
                              "' --out '" + model.string() + "'");
  ASSERT_EQ(trc, 0) << ttext;
  const std::string common = " --scene '" + scene.string() + "' --model '" + model.string() + "'";
  auto [erc, etext] = capture(scr_command() + " eval" + common);
  EXPECT_EQ(erc, 0) << etext;
  EXPECT_EQ(etext.find("nan"), std::string::npos) << etext;
  const fs::path file = dir.path() / "a_file";
  std::ofstream(file) << "x";
  auto [drc, dtext] = capture(scr_command() + " eval" + common + " --dump '" + (file / "dump").string() + "'");
  EXPECT_EQ(drc, 1) << dtext;
  EXPECT_NE(dtext.find((file / "dump").string()), std::string::npos) << dtext;
  EXPECT_NE(dtext.find("cannot write"), std::string::npos) << dtext;
  EXPECT_EQ(dtext.find("internal error"), std::string::npos) << dtext;

  fs::create_directories(dir.path() / "my photos");
  const fs::path image = dir.path() / "my photos" / "a b.png";
  fs::copy_file(scene / "seq-02" / "frame-000000.color.png", image);
  auto [lrc, ltext] =
      capture(scr_command() + " localize --model '" + model.string() + "' '" + image.string() + "'", false);
  EXPECT_EQ(lrc, 0) << ltext;
  EXPECT_NE(ltext.find("\"" + image.string() + "\" "), std::string::npos) << ltext;
}

// Issue 19: `scr localize --oracle` and `scr eval` state the ground truth they scored against, on stdout and in
// summary.json: the dataset's poses, or the --poses file (here the scene's own poses moved 1 m along x).
TEST(cli, oracle_and_eval_state_the_ground_truth_they_scored_against) {
  test::TempDir dir;
  const fs::path scene = test::small_synthetic_scene("room", 160, 120, 4, 2);
  const Scene s = Scene::open(scene, test::no_cache());
  std::string moved;
  for (Split split : {Split::kTrain, Split::kTest})
    for (const FrameId& id : s.frames(split)) {
      Rigid3 pose = s.load_world_from_cam(id);
      pose.translation.x() += 1.0;
      const Rigid3 cam_from_world = pose.inverse();
      const Eigen::Vector4d q = quaternion_wxyz(cam_from_world.rotation);
      const Eigen::Vector3d& t = cam_from_world.translation;
      char line[256];
      std::snprintf(line, sizeof line, "%s %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", s.image_name(id).c_str(), q[0], q[1],
                    q[2], q[3], t[0], t[1], t[2]);
      moved += line;
    }
  const fs::path poses = dir.path() / "moved.txt";
  write_file_atomic(poses, moved);
  const std::string at = " --scene '" + scene.string() + "'";
  auto source = [&](const fs::path& out) {
    return load_json_file(out / "summary.json").at("ground_truth").at("source").get<std::string>();
  };
  auto [orc, otext] =
      capture(scr_command() + " localize --oracle --no-cache" + at + " --out '" + (dir.path() / "o1").string() + "'");
  ASSERT_EQ(orc, 0) << otext;
  EXPECT_NE(otext.find("ground truth: the dataset's pose files"), std::string::npos) << otext;
  EXPECT_EQ(source(dir.path() / "o1"), "dataset");
  std::tie(orc, otext) = capture(scr_command() + " localize --oracle --no-cache" + at + " --poses '" + poses.string() +
                                 "' --out '" + (dir.path() / "o2").string() + "'");
  ASSERT_EQ(orc, 0) << otext;
  EXPECT_NE(otext.find("ground truth: pose file " + poses.string()), std::string::npos) << otext;
  EXPECT_EQ(source(dir.path() / "o2"), "pose_files");
  // A pose file that names no frame of the scene is an error naming it.
  write_file_atomic(dir.path() / "other.txt", std::string("seq-09/frame-000001.color.png 1 0 0 0 0 0 0\n"));
  std::tie(orc, otext) = capture(scr_command() + " localize --oracle --no-cache" + at + " --poses '" +
                                 (dir.path() / "other.txt").string() + "'");
  EXPECT_EQ(orc, 1) << otext;
  EXPECT_NE(otext.find("other.txt: names none of the scene's frames"), std::string::npos) << otext;
#ifndef SCR_TEST_TRAIN_COMMANDS
  GTEST_SKIP() << "scr was built without LibTorch (SCR_WITH_TORCH=OFF): no scr train or eval";
#endif
  const fs::path model = dir.path() / "model";
  auto [trc, ttext] = capture(scr_command() + " train --preset cpu-table1 --steps 2 --no-cache" + at + " --out '" +
                              model.string() + "'");
  ASSERT_EQ(trc, 0) << ttext;
  const std::string common = at + " --model '" + model.string() + "' --no-cache";
  auto [erc, etext] = capture(scr_command() + " eval" + common + " --out '" + (dir.path() / "e1").string() + "'");
  ASSERT_EQ(erc, 0) << etext;
  EXPECT_NE(etext.find("ground truth: the dataset's pose files"), std::string::npos) << etext;
  EXPECT_EQ(source(dir.path() / "e1"), "dataset");
  std::tie(erc, etext) = capture(scr_command() + " eval" + common + " --poses '" + poses.string() + "' --out '" +
                                 (dir.path() / "e2").string() + "'");
  ASSERT_EQ(erc, 0) << etext;
  EXPECT_NE(etext.find("ground truth: pose file " + poses.string()), std::string::npos) << etext;
  const Json j = load_json_file(dir.path() / "e2" / "summary.json").at("ground_truth");
  EXPECT_EQ(j.at("source"), "pose_files");
  EXPECT_EQ(j.at("files").at(0), poses.string());
}

}  // namespace
}  // namespace scr
