// Issue 18, the writing side: image names with spaces in pose lines parse back, and a report into a folder
// that cannot be made is a named error (tests run as root, so a path below a regular file stands in for a
// read-only folder).
#include <gtest/gtest.h>

#include <fstream>

#include "common/test_support.h"
#include "core/error.h"
#include "eval/oracle.h"
#include "eval/report.h"

namespace scr {
namespace {

TEST(eval, pose_lines_quote_image_names_with_spaces_and_parse_back) {
  Rigid3 cam_from_world(rotation_from_axis_angle(Eigen::Vector3d(0.1, 0.2, 0.3)), Eigen::Vector3d(1, 2, 3));
  const std::vector<std::string> names = {"my photos/a b.png", "plain/a.png", "q\"uote\\d.png", "#hash.png", ""};
  std::vector<PoseEstimate> in;
  for (const std::string& n : names) in.push_back({n, cam_from_world});
  const std::string text = format_pose_estimates(in);
  EXPECT_EQ(format_pose_estimate(in[0]).rfind("\"my photos/a b.png\" ", 0), 0u) << text;
  EXPECT_EQ(format_pose_estimate(in[1]).rfind("plain/a.png ", 0), 0u) << text;
  std::vector<PoseEstimate> out;
  EXPECT_EQ(test::error_of([&] { out = parse_pose_estimates(text, "poses.txt"); }), "") << text;
  ASSERT_EQ(out.size(), in.size()) << text;
  for (size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(out[i].image, names[i]);
    EXPECT_LT((out[i].cam_from_world.translation - cam_from_world.translation).norm(), 1e-6);
  }
  EXPECT_NE(test::error_of([] { parse_pose_estimates("\"open 1 0 0 0 0 0 0\n", "p.txt"); }).find("p.txt:1"),
            std::string::npos);
}

TEST(eval, oracle_report_into_an_unwritable_folder_is_a_named_error) {
  test::TempDir tmp;
  const fs::path file = tmp.path() / "a_file";
  std::ofstream(file) << "x";
  const fs::path dir = file / "report";
  const std::string e = test::error_of([&] { write_oracle_report(dir, OracleRun{}, OracleOptions{}); });
  EXPECT_NE(e.find(dir.string()), std::string::npos) << e;
  EXPECT_NE(e.find("cannot write"), std::string::npos) << e;
}

}  // namespace
}  // namespace scr
