// The 2D affine augmentation: nearest coordinates exactly at the inverse-mapped pixel, the mask shrinking
// where the image leaves the frame, colour bilinear with one fill colour, pose and intrinsics unchanged.
#include <gtest/gtest.h>

#include "augment_test_util.h"

namespace scr {
namespace {

using test::inconsistent_pixels;

struct NearestCheck {
  int checked = 0;     // pixels compared exactly
  int ties = 0;        // pixels whose inverse map is within 1e-6 px of a rounding tie (either neighbour accepted)
  int mismatches = 0;  // pixels whose mask or coordinate differs from the documented rule
  int valid = 0;
};

bool same_point(const cv::Vec3f& a, const cv::Vec3f& b) { return std::memcmp(&a, &b, sizeof(a)) == 0; }

// The rule of augment_2d, evaluated independently in double precision: output pixel (x, y) takes source pixel
// (floor(sx + 0.5), floor(sy + 0.5)), (sx, sy) = src_from_out(x, y), if inside the source and valid there.
NearestCheck check_nearest_rule(const Frame& src, const Frame& out, const Affine2dParams& a) {
  NearestCheck r;
  const int w = src.width(), h = src.height();
  const Eigen::Matrix<double, 2, 3> m = a.src_from_out(w, h);
  auto candidates = [](double s) {
    std::vector<int> c;
    const double f = std::floor(s + 0.5);
    c.push_back(static_cast<int>(f));
    const double frac = s + 0.5 - f;  // in [0, 1): close to 0 or 1 is a tie between two pixels
    if (frac < 1e-6) c.push_back(static_cast<int>(f) - 1);
    if (frac > 1 - 1e-6) c.push_back(static_cast<int>(f) + 1);
    return c;
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double sx = m(0, 0) * x + m(0, 1) * y + m(0, 2);
      const double sy = m(1, 0) * x + m(1, 1) * y + m(1, 2);
      std::vector<int> cx = candidates(sx), cy = candidates(sy);
      const bool tie = cx.size() > 1 || cy.size() > 1;
      const bool out_valid = out.mask.at<uint8_t>(y, x) == 255;
      const cv::Vec3f& p = out.coords.at<cv::Vec3f>(y, x);
      r.valid += out_valid;
      bool ok = false;
      for (int ix : cx)
        for (int iy : cy) {
          const bool inside = ix >= 0 && ix < w && iy >= 0 && iy < h;
          const bool src_valid = inside && src.mask.at<uint8_t>(iy, ix) == 255;
          if (src_valid ? (out_valid && same_point(p, src.coords.at<cv::Vec3f>(iy, ix))) : !out_valid) ok = true;
        }
      if (tie)
        ++r.ties;
      else
        ++r.checked;
      if (!ok) ++r.mismatches;
    }
  return r;
}

void check_2d_on(const Frame& f, int samples, uint64_t seed) {
  AugmentOptions o;
  Rng rng(seed);
  for (int i = 0; i < samples; ++i) {
    AugmentParams p = sample_augment_params(o, rng);
    Frame out = augment_2d(f, p.affine, p.fill_rgb);
    NearestCheck c = check_nearest_rule(f, out, p.affine);
    EXPECT_EQ(c.mismatches, 0) << "sample " << i;
    EXPECT_GT(c.checked, f.width() * f.height() * 0.99);
    EXPECT_GT(c.valid, 0);
    EXPECT_EQ(inconsistent_pixels(out), 0);
    EXPECT_EQ(out.world_from_cam.rotation, f.world_from_cam.rotation);
    EXPECT_EQ(out.world_from_cam.translation, f.world_from_cam.translation);
    EXPECT_EQ(out.camera.fx, f.camera.fx);
    EXPECT_EQ(out.camera.cx, f.camera.cx);
    EXPECT_EQ(out.camera.width, f.camera.width);
    // Pixels without a source (inverse map outside the image extent, beyond 1e-6 px) hold exactly the fill
    // colour; inside, the colour comes from the source.
    const Eigen::Matrix<double, 2, 3> m = p.affine.src_from_out(f.width(), f.height());
    const cv::Vec3b fill(p.fill_rgb[0], p.fill_rgb[1], p.fill_rgb[2]);
    int fill_checked = 0, fill_wrong = 0;
    const double e = 1e-6;
    for (int y = 0; y < f.height(); ++y)
      for (int x = 0; x < f.width(); ++x) {
        const double sx = m(0, 0) * x + m(0, 1) * y + m(0, 2), sy = m(1, 0) * x + m(1, 1) * y + m(1, 2);
        if (sx > -0.5 - e && sx < f.width() - 0.5 + e && sy > -0.5 - e && sy < f.height() - 0.5 + e) continue;
        ++fill_checked;
        fill_wrong += out.color.at<cv::Vec3b>(y, x) != fill;
      }
    EXPECT_EQ(fill_wrong, 0) << "of " << fill_checked;
  }
}

TEST(augment, two_d_coordinates_are_the_source_at_the_inverse_mapped_pixel_synthetic) {
  Frame f = test::synth_frame("room", 160, 120, 2);
  ASSERT_GT(f.valid_count(), 1000);
  check_2d_on(f, 12, 41);
}

TEST(augment, two_d_coordinates_are_the_source_at_the_inverse_mapped_pixel_real) {
  SCR_REQUIRE_TEST_DATA(data);
  Frame f = test::scene_frame(data / "redkitchen-mini", "seq-01/frame-000150", 320, 240);
  ASSERT_GT(f.valid_count(), 10000);
  check_2d_on(f, 8, 42);
}

// A pure translation by a quarter of the width: the first quarter of the columns has no source (mask 0,
// fill colour), the rest is the source shifted exactly (colour too: bilinear at integer offsets is exact).
TEST(augment, two_d_mask_shrinks_where_the_image_leaves_the_frame) {
  Frame f = test::synth_frame("room", 160, 120, 1);
  Affine2dParams a;
  a.translation_x = 0.25;  // 40 px to the right
  const std::array<uint8_t, 3> fill{200, 10, 30};
  Frame out = augment_2d(f, a, fill);
  int src_valid_kept = 0;
  for (int y = 0; y < 120; ++y) {
    for (int x = 0; x < 40; ++x) {
      EXPECT_EQ(out.mask.at<uint8_t>(y, x), 0);
      EXPECT_EQ(out.color.at<cv::Vec3b>(y, x), cv::Vec3b(200, 10, 30));
    }
    for (int x = 40; x < 160; ++x) {
      EXPECT_EQ(out.mask.at<uint8_t>(y, x), f.mask.at<uint8_t>(y, x - 40));
      EXPECT_EQ(out.color.at<cv::Vec3b>(y, x), f.color.at<cv::Vec3b>(y, x - 40));
      src_valid_kept += f.mask.at<uint8_t>(y, x - 40) != 0;
    }
  }
  EXPECT_EQ(out.valid_count(), src_valid_kept);
  EXPECT_LT(out.valid_count(), f.valid_count());

  // 0.4 px more: output column 40 samples source x = -0.4, still inside the image: its colour is the
  // source's edge column (replicated border, no fill colour blended in); column 39 has no source.
  Affine2dParams half;
  half.translation_x = 40.4 / 160;
  Frame ho = augment_2d(f, half, fill);
  for (int y = 0; y < 120; ++y) {
    EXPECT_EQ(ho.color.at<cv::Vec3b>(y, 40), f.color.at<cv::Vec3b>(y, 0)) << y;
    EXPECT_EQ(ho.mask.at<uint8_t>(y, 40), f.mask.at<uint8_t>(y, 0));
    EXPECT_EQ(ho.color.at<cv::Vec3b>(y, 39), cv::Vec3b(200, 10, 30));
    EXPECT_EQ(ho.mask.at<uint8_t>(y, 39), 0);
  }

  // Zooming out (scale 0.7) leaves a border ring without a source; a turn by 45 degrees loses the corners.
  Affine2dParams z;
  z.scale = 0.7;
  Frame zo = augment_2d(f, z, fill);
  EXPECT_LT(zo.valid_count(), 0.7 * 0.7 * f.valid_count() + 400);
  for (int x = 0; x < 160; ++x) EXPECT_EQ(zo.mask.at<uint8_t>(0, x), 0);
  for (int y = 0; y < 120; ++y) EXPECT_EQ(zo.mask.at<uint8_t>(y, 159), 0);
  Affine2dParams r;
  r.rotation_deg = 45;
  Frame ro = augment_2d(f, r, fill);
  EXPECT_LT(ro.valid_count(), f.valid_count());
  for (auto [x, y] : {std::pair{0, 0}, std::pair{159, 0}, std::pair{0, 119}, std::pair{159, 119}}) {
    EXPECT_EQ(ro.mask.at<uint8_t>(y, x), 0);
    EXPECT_EQ(ro.color.at<cv::Vec3b>(y, x), cv::Vec3b(200, 10, 30));
  }
}

// Colour is bilinear: close to a double-precision bilinear interpolation of the source (OpenCV quantises the
// sub-pixel position to 1/32 px), and not nearest.
TEST(augment, two_d_colour_is_bilinear) {
  Frame f = test::synth_frame("room", 160, 120, 3);
  Affine2dParams a;
  a.translation_x = 0.031;
  a.translation_y = -0.047;
  a.rotation_deg = 17.3;
  a.scale = 1.21;
  Frame out = augment_2d(f, a, {0, 0, 0});
  const Eigen::Matrix<double, 2, 3> m = a.src_from_out(160, 120);
  double sum_err = 0, sum_nearest = 0, max_err = 0;
  int n = 0;
  for (int y = 0; y < 120; ++y)
    for (int x = 0; x < 160; ++x) {
      const double sx = m(0, 0) * x + m(0, 1) * y + m(0, 2), sy = m(1, 0) * x + m(1, 1) * y + m(1, 2);
      if (!(sx >= 0 && sx < 159 && sy >= 0 && sy < 119)) continue;
      const int x0 = static_cast<int>(sx), y0 = static_cast<int>(sy);
      const double fx = sx - x0, fy = sy - y0;
      for (int k = 0; k < 3; ++k) {
        auto c = [&](int yy, int xx) { return static_cast<double>(f.color.at<cv::Vec3b>(yy, xx)[k]); };
        const double ref = (1 - fy) * ((1 - fx) * c(y0, x0) + fx * c(y0, x0 + 1)) +
                           fy * ((1 - fx) * c(y0 + 1, x0) + fx * c(y0 + 1, x0 + 1));
        const double e = std::abs(out.color.at<cv::Vec3b>(y, x)[k] - ref);
        sum_err += e;
        max_err = std::max(max_err, e);
        sum_nearest += std::abs(c(static_cast<int>(sy + 0.5), static_cast<int>(sx + 0.5)) - ref);
        ++n;
      }
    }
  ASSERT_GT(n, 10000);
  EXPECT_LT(sum_err / n, 0.6);
  EXPECT_LE(max_err, 9.0);
  EXPECT_GT(sum_nearest / n, 2 * sum_err / n);  // the check can tell nearest from bilinear
}

// Sub-pixel labels (subpixel_depth_ratio > 0): on a tilted plane every label is the plane's point on the ray
// of the inverse-mapped source position, where the colour was sampled; the nearest rule is half a pixel off.
TEST(augment, two_d_subpixel_labels_lie_on_the_sampled_ray) {
  const int w = 64, h = 48;
  const double z0 = 2.0, tilt = std::tan(30.0 * M_PI / 180.0);
  Frame f = test::plane_frame(w, h, z0, 30.0);
  Affine2dParams a;
  a.translation_x = 0.013;
  a.translation_y = -0.021;
  a.rotation_deg = 7.7;
  a.scale = 1.13;
  Frame sub = augment_2d(f, a, {0, 0, 0}, 0.05), nearest = augment_2d(f, a, {0, 0, 0});
  const Eigen::Matrix<double, 2, 3> m = a.src_from_out(w, h);
  double max_sub = 0, sum_nearest = 0;
  int n = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double sx = m(0, 0) * x + m(0, 1) * y + m(0, 2), sy = m(1, 0) * x + m(1, 1) * y + m(1, 2);
      if (!(sx >= 0 && sx < w - 1 && sy >= 0 && sy < h - 1)) continue;  // all four neighbours inside
      ASSERT_TRUE(sub.mask.at<uint8_t>(y, x)) << x << "," << y;
      // The plane z = z0 + tilt * x_cam meets the ray of (sx, sy) at z = z0 / (1 - tilt * a).
      const double ray_a = (sx - f.camera.cx) / f.camera.fx;
      const Eigen::Vector3d truth = f.world_from_cam * f.camera.backproject(sx, sy, z0 / (1.0 - tilt * ray_a));
      const cv::Vec3f s = sub.coords.at<cv::Vec3f>(y, x), q = nearest.coords.at<cv::Vec3f>(y, x);
      max_sub = std::max(max_sub, (Eigen::Vector3d(s[0], s[1], s[2]) - truth).norm());
      sum_nearest += (Eigen::Vector3d(q[0], q[1], q[2]) - truth).norm();
      ++n;
    }
  ASSERT_GT(n, w * h / 2);
  EXPECT_LT(max_sub, 1e-5);                    // float precision, metres
  EXPECT_GT(sum_nearest / n, 1000 * max_sub);  // the nearest rule is measurably off (the check can fail)
  EXPECT_TRUE(test::same_bytes(sub.color, nearest.color));
}

// Across a depth edge the four source pixels are different surfaces: the label falls back to the nearest
// source pixel (never a point between the surfaces); so do pixels next to an invalid one.
TEST(augment, two_d_subpixel_labels_fall_back_to_nearest_at_edges) {
  const int w = 64, h = 48;
  Frame f = test::frame_from_depth_fn(w, h, [](int u, int v) { return v == 10 ? 0.0 : (u < 30 ? 1.5 : 3.0); });
  Affine2dParams a;
  a.translation_x = 0.0071;
  a.translation_y = 0.0093;
  Frame sub = augment_2d(f, a, {0, 0, 0}, 0.05), nearest = augment_2d(f, a, {0, 0, 0});
  const Eigen::Matrix<double, 2, 3> m = a.src_from_out(w, h);
  int edges = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double sx = m(0, 0) * x + m(0, 1) * y + m(0, 2), sy = m(1, 0) * x + m(1, 1) * y + m(1, 2);
      const int x0 = static_cast<int>(std::floor(sx)), y0 = static_cast<int>(std::floor(sy));
      const bool straddles = (x0 <= 29 && x0 + 1 >= 30) || (y0 <= 10 && y0 + 1 >= 10);
      if (!straddles || x0 < 0 || y0 < 0 || x0 + 1 >= w || y0 + 1 >= h) continue;
      ++edges;
      EXPECT_EQ(sub.mask.at<uint8_t>(y, x), nearest.mask.at<uint8_t>(y, x));
      if (nearest.mask.at<uint8_t>(y, x)) {
        EXPECT_TRUE(same_point(sub.coords.at<cv::Vec3f>(y, x), nearest.coords.at<cv::Vec3f>(y, x))) << x << "," << y;
      }
    }
  EXPECT_GT(edges, 50);
  EXPECT_THROW(augment_2d(f, a, {0, 0, 0}, -1.0), Error);
}

TEST(augment, two_d_identity_is_the_frame) {
  Frame f = test::synth_frame("room", 160, 120, 0);
  Frame out = augment_2d(f, Affine2dParams{}, {1, 2, 3});
  EXPECT_TRUE(test::same_bytes(out.color, f.color));
  EXPECT_TRUE(test::same_bytes(out.mask, f.mask));
  for (int y = 0; y < 120; ++y)
    for (int x = 0; x < 160; ++x)
      if (f.mask.at<uint8_t>(y, x)) {
        EXPECT_TRUE(same_point(out.coords.at<cv::Vec3f>(y, x), f.coords.at<cv::Vec3f>(y, x)));
      }
}

TEST(augment, warps_reject_bad_frames) {
  Frame f = test::plane_frame(32, 24, 1.0);
  Frame bad = f;
  bad.coords = cv::Mat(24, 32, CV_32FC1, cv::Scalar(0));
  try {
    augment_2d(bad, Affine2dParams{}, {0, 0, 0});
    ADD_FAILURE() << "accepted CV_32FC1 coordinates";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("augment 2d"), std::string::npos);
  }
  bad = f;
  bad.camera.width = 64;
  EXPECT_THROW(augment_3d(bad, Perturb3dParams{}, 0), Error);
  Affine2dParams zero;
  zero.scale = 0;
  EXPECT_THROW(augment_2d(f, zero, {0, 0, 0}), Error);
}

}  // namespace
}  // namespace scr
