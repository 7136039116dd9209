// Bad input (issue 18): each case is a named scr::Error naming the file (never another exception), or, for a
// stray file that is not a frame, a warning and the scene still opens. kBadInputCases counts them for
// docs/reliability.md.
#include <gtest/gtest.h>

#include <fstream>

#include "common/test_support.h"
#include "core/error.h"
#include "core/json_io.h"
#include "data/frame.h"
#include "data/scene.h"
#include "data/scene_config.h"
#include "data/seven_scenes_files.h"

namespace scr {
namespace {

using test::error_of;
using test::no_cache;

void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(data, stray_frame_number_too_large_is_skipped_and_the_scene_opens) {
  test::TempDir tmp;
  fs::path scene = test::copy_small_scene(tmp);
  const Scene before = Scene::open(scene, no_cache());
  fs::path seq = scene / before.frames(Split::kTrain).front().sequence;
  fs::copy_file(before.paths(before.frames(Split::kTrain).front()).color, seq / "frame-99999999999.color.png");
  size_t frames = 0;
  EXPECT_EQ(error_of([&] { frames = Scene::open(scene, no_cache()).frames(Split::kTrain).size(); }), "");
  EXPECT_EQ(frames, before.frames(Split::kTrain).size());
  // 9 digits still fit, and leading zeros are not digits that count.
  EXPECT_EQ(FrameId::parse("seq-01/frame-000000000000000007").number, 7);
  EXPECT_TRUE(has(error_of([] { FrameId::parse("seq-01/frame-99999999999"); }), "too large"));
  EXPECT_TRUE(has(error_of([] { FrameId::parse("99999999999/1"); }), "too large"));
}

TEST(data, self_linking_sequence_folder_is_a_named_error) {
  test::TempDir tmp;
  fs::path scene = test::copy_small_scene(tmp);
  const Scene before = Scene::open(scene, no_cache());
  fs::path seq = scene / before.frames(Split::kTest).front().sequence;
  fs::remove_all(seq);
  fs::create_symlink(seq.filename(), seq);  // seq-0N -> seq-0N
  std::string e = error_of([&] { Scene::open(scene, no_cache()); });
  EXPECT_TRUE(has(e, seq.string())) << e;
  EXPECT_TRUE(has(e, "cannot open the sequence folder")) << e;
}

TEST(data, absurd_pose_translation_is_rejected_naming_file_and_line) {
  std::string e = error_of([] { parse_pose_text("1 0 0 0\n0 1 0 1e300\n0 0 1 0\n0 0 0 1\n", "p.pose.txt"); });
  EXPECT_TRUE(has(e, "p.pose.txt:2")) << e;
  EXPECT_TRUE(has(e, "translation")) << e;
  EXPECT_TRUE(
      has(error_of([] { parse_pose_text("1 0 0 2e6\n0 1 0 0\n0 0 1 0\n0 0 0 1\n", "p.pose.txt"); }), "p.pose.txt:1"));
  EXPECT_TRUE(
      has(error_of([] { parse_pose_text("1 0 0 0\n0 1 0 0\n0 0 1 inf\n0 0 0 1\n", "p.pose.txt"); }), "p.pose.txt:3"));
  EXPECT_NO_THROW(parse_pose_text("1 0 0 -999999\n0 1 0 0\n0 0 1 0\n0 0 0 1\n", "ok.pose.txt"));
}

TEST(data, comma_separated_pose_says_what_it_found) {
  std::string e = error_of([] { parse_pose_text("1,0,0,0\n0,1,0,0\n0,0,1,0\n0,0,0,1\n", "c.pose.txt"); });
  EXPECT_TRUE(has(e, "c.pose.txt:1")) << e;
  EXPECT_TRUE(has(e, "separated by spaces or tabs, found ','")) << e;
  EXPECT_FALSE(has(e, "truncated")) << e;
}

TEST(data, utf8_bom_is_accepted_in_split_and_pose_files) {
  std::vector<std::string> seqs;
  EXPECT_EQ(error_of([&] { seqs = parse_split_text("\xEF\xBB\xBFsequence1\nsequence2\n", "TrainSplit.txt"); }), "");
  EXPECT_EQ(seqs, (std::vector<std::string>{"seq-01", "seq-02"}));
  EXPECT_NO_THROW(
      parse_pose_text("\xEF\xBB\xBF"
                      "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n",
                      "bom.pose.txt"));
}

TEST(data, absurd_per_frame_intrinsics_are_rejected_naming_the_file) {
  for (const char* bad : {"1e300 585 320 240", "585 585 1e300 240", "585 inf 320 240", "0.5 585 320 240"}) {
    test::TempDir tmp;
    fs::path scene = test::copy_small_scene(tmp);
    const Scene s = Scene::open(scene, no_cache());
    const FrameId id = s.frames(Split::kTest).front();
    write(s.paths(id).intrinsics, bad);
    std::string e = error_of([&] { s.full_camera(id); });
    EXPECT_TRUE(has(e, s.paths(id).intrinsics.string())) << bad << ": " << e;
    EXPECT_TRUE(has(e, "must be in") || has(e, "expected four numbers")) << bad << ": " << e;
  }
}

// The error of reading `text` as a scene config file (or ""); an error must name the file.
std::string config_error(const std::string& text) {
  test::TempDir tmp;
  fs::path p = tmp.path() / "scr_scene.json";
  write(p, text);
  std::string e = error_of([&] { SceneConfig::load(p); });
  if (!e.empty()) {
    EXPECT_TRUE(has(e, p.string())) << e;
  }
  return e;
}

TEST(data, scene_config_numbers_are_strict) {
  const std::string cam = R"("fx": 525, "fy": 525, "cx": 320, "cy": 240)";
  EXPECT_EQ(config_error(R"({"registration": "none", "color": {"width": 640, "height": 480, )" + cam + "}}"), "");
  EXPECT_TRUE(has(config_error(R"({"color": {"width": 640.9, "height": 480}})"), "key 'width'"));
  EXPECT_TRUE(has(config_error(R"({"color": {"width": true, "height": 480}})"), "not an integer"));
  EXPECT_TRUE(has(config_error(R"({"color": {"width": 1e20, "height": 480}})"), "out of range"));
  EXPECT_TRUE(has(config_error(R"({"color": {"width": 1e999, "height": 480}})"), "invalid JSON"));
  EXPECT_TRUE(has(config_error(R"({"depth": {"fx": 1e300}})"), "key 'fx'"));
  EXPECT_TRUE(has(config_error(R"({"depth": {"cy": "240"}})"), "key 'cy'"));
  EXPECT_TRUE(has(config_error(R"({"depth_unit_m": "0.001"})"), "key 'depth_unit_m'"));
  EXPECT_TRUE(has(config_error(R"({"registration": 1})"), "registration"));
  EXPECT_TRUE(has(config_error(R"({"description": 5})"), "key 'description'"));
}

TEST(data, scene_config_color_from_depth_is_checked) {
  const std::string id3 = "[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]";
  EXPECT_EQ(config_error(R"({"color_from_depth": [)" + id3 + ", [0, 0, 0, 1]]}"), "");
  EXPECT_TRUE(has(config_error(R"({"color_from_depth": [)" + id3 + ", [0, 0, 5, 1]]}"), "last row must be 0 0 0 1"));
  EXPECT_TRUE(has(config_error(R"({"color_from_depth": [[1, 0, 0, 1e300], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]})"),
                  "translation"));
  EXPECT_TRUE(has(config_error(R"({"color_from_depth": [)" + id3 + ", [0, 0, 0, \"1\"]]}"), "4x4 array of numbers"));
  EXPECT_TRUE(has(config_error(R"({"color_from_depth": 3})"), "4x4 array of numbers"));
}

}  // namespace
}  // namespace scr
