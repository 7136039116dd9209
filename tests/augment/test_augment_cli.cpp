// scr augment: the files it writes are the engine's sample for the same seed (colour, coordinates, mask,
// pose), and bad options exit non-zero. Skips when the scr binary is not built.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>

#include "augment_test_util.h"
#include "data/image_io.h"
#include "data/npy.h"
#include "data/seven_scenes_files.h"

namespace scr {
namespace {

int run(const std::string& cmd) { return WEXITSTATUS(std::system((cmd + " > /dev/null 2>&1").c_str())); }

TEST(augment, cli_writes_the_engines_sample) {
  const fs::path scr = test::build_dir() / "bin" / "scr";
  if (!fs::exists(scr)) GTEST_SKIP() << "scr binary not built at " << scr;
  test::TempDir tmp;
  const fs::path scene = test::small_synthetic_scene();
  const std::string id = "seq-01/frame-000003";
  const Frame f = test::scene_frame(scene, id, 160, 120);
  for (const char* mode : {"2d", "3d"}) {
    const fs::path out = tmp.path() / mode;
    ASSERT_EQ(run(scr.string() + " augment --no-cache --scene " + scene.string() + " --frame " + id + " --mode " +
                  mode + " --seed 5 --angle-max-deg 20 --out " + out.string()),
              0)
        << mode;
    AugmentOptions o;
    o.angle_max_deg = 20;
    Rng rng(5);
    AugmentParams p = sample_augment_params(o, rng);
    p.mode = augment_mode_from_string(mode);
    const Frame e = apply_augment(f, p, o);
    const std::string base = (out / "frame-000003").string();
    EXPECT_TRUE(test::same_bytes(read_color_image(base + ".color.png"), e.color)) << mode;
    EXPECT_TRUE(test::same_bytes(read_npy(base + ".coords.npy"), e.coords)) << mode;
    cv::Mat mask_rgb = read_color_image(base + ".mask.png"), mask;  // grey PNG, read back as RGB
    cv::extractChannel(mask_rgb, mask, 0);
    EXPECT_TRUE(test::same_bytes(mask, e.mask)) << mode;
    const Rigid3 pose = read_pose_file(base + ".pose.txt");
    EXPECT_LT((pose.rotation - e.world_from_cam.rotation).cwiseAbs().maxCoeff(), 1e-12) << mode;
    EXPECT_LT((pose.translation - e.world_from_cam.translation).cwiseAbs().maxCoeff(), 1e-12) << mode;
    const Json record = load_json_file(base + ".augment.json");
    EXPECT_EQ(record["params"], p.to_json());
    EXPECT_EQ(record["valid_pixels"].get<int>(), e.valid_count());
  }
  EXPECT_EQ(run(scr.string() + " augment --help"), 0);
  EXPECT_EQ(run(scr.string() + " augment --scene " + scene.string() + " --frame " + id + " --out " +
                tmp.path().string() + " --p-2d 0.9"),
            1);  // the mix no longer sums to 1
  EXPECT_EQ(run(scr.string() + " augment --scene " + scene.string() + " --frame " + id + " --out " +
                tmp.path().string() + " --mode 4d"),
            2);
}

}  // namespace
}  // namespace scr
