// Correspondences from a coordinate image: the 40 x 40 grid, pixels in original image units at any resolution.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "solver/correspondences.h"

namespace scr {
namespace {

// A coordinate image of a fronto-parallel plane at 2 m seen by `camera` from the identity pose.
cv::Mat plane_coords(const PinholeCamera& camera) {
  cv::Mat coords(camera.height, camera.width, CV_32FC3);
  for (int v = 0; v < camera.height; ++v)
    for (int u = 0; u < camera.width; ++u) {
      Eigen::Vector3d p = camera.backproject(u, v, 2.0 + 0.01 * u);
      coords.at<cv::Vec3f>(v, u) = cv::Vec3f(p.x(), p.y(), p.z());
    }
  return coords;
}

TEST(solver, grid_pixels_are_in_original_image_units) {
  const PinholeCamera full = PinholeCamera::seven_scenes_color();
  for (auto [w, h] : {std::pair{640, 480}, std::pair{80, 60}, std::pair{160, 120}}) {
    PinholeCamera small = full.scaled_to(w, h);
    cv::Mat coords = plane_coords(small);
    coords.at<cv::Vec3f>(grid_pixel_index(0, 40, h), grid_pixel_index(1, 40, w))[0] = std::nanf("");
    std::vector<Correspondence> c = grid_correspondences(coords, small, full);
    ASSERT_EQ(c.size(), 1600u);
    EXPECT_FALSE(c[1].valid);
    int valid = 0;
    for (const Correspondence& k : c) {
      if (!k.valid) continue;
      ++valid;
      // The scene point projects onto the returned pixel in the ORIGINAL camera.
      Eigen::Vector2d q = full.project(k.p_world);
      EXPECT_NEAR(q.x(), k.pixel.x(), 1e-4) << w << "x" << h;
      EXPECT_NEAR(q.y(), k.pixel.y(), 1e-4) << w << "x" << h;
    }
    EXPECT_EQ(valid, 1599);
  }
  // At 640x480 the grid takes pixel centres 8, 24, ..., 632 and 6, 18, ..., 474.
  std::vector<Correspondence> c = grid_correspondences(plane_coords(full), full, full);
  EXPECT_DOUBLE_EQ(c[0].pixel.x(), 8);
  EXPECT_DOUBLE_EQ(c[0].pixel.y(), 6);
  EXPECT_DOUBLE_EQ(c[39].pixel.x(), 632);
  EXPECT_DOUBLE_EQ(c[1599].pixel.y(), 474);
  // At 80x60: coordinate pixel (1, 0) -> original ((1.5) * 8 - 0.5, (0.5) * 8 - 0.5).
  PinholeCamera small = full.scaled_to(80, 60);
  c = grid_correspondences(plane_coords(small), small, full);
  EXPECT_DOUBLE_EQ(c[0].pixel.x(), 11.5);
  EXPECT_DOUBLE_EQ(c[0].pixel.y(), 3.5);
}

TEST(solver, grid_is_clamped_to_small_images) {
  const PinholeCamera full = PinholeCamera::seven_scenes_color();
  PinholeCamera tiny = full.scaled_to(20, 15);
  std::vector<Correspondence> c = grid_correspondences(plane_coords(tiny), tiny, full);
  EXPECT_EQ(c.size(), 20u * 15u);
  GridOptions g;
  g.cols = 8;
  g.rows = 6;
  EXPECT_EQ(grid_correspondences(plane_coords(tiny), tiny, full, g).size(), 48u);
}

TEST(solver, grid_rejects_mismatched_cameras) {
  const PinholeCamera full = PinholeCamera::seven_scenes_color();
  PinholeCamera small = full.scaled_to(80, 60);
  cv::Mat coords = plane_coords(small);
  EXPECT_THROW(grid_correspondences(coords, full, full), Error);  // size mismatch
  PinholeCamera wrong = small;
  wrong.fx *= 1.1;
  EXPECT_THROW(grid_correspondences(coords, wrong, full), Error);
  EXPECT_THROW(grid_correspondences(cv::Mat(60, 80, CV_32FC1), small, full), Error);
}

}  // namespace
}  // namespace scr
