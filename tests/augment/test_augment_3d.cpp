// The 3D re-projection augmentation: every valid coordinate projects into its own pixel with the new pose,
// nothing from behind the camera, nearest point wins, no pinholes where the view gets closer, noise where no
// point lands; and the mix / one-sample call: deterministic bytes, thread-safe.
#include <gtest/gtest.h>

#include <set>
#include <thread>

#include "augment_test_util.h"

namespace scr {
namespace {

using test::check_reprojection;
using test::inconsistent_pixels;
using test::isolated_invalid_pixels;

Perturb3dParams perturb(const Eigen::Vector3d& axis, double angle_deg, const Eigen::Vector3d& t_m) {
  Perturb3dParams p;
  p.rotation_axis = axis.normalized();
  p.angle_deg = angle_deg;
  p.translation_m = t_m.norm();
  p.translation_direction = p.translation_m > 0 ? Eigen::Vector3d(t_m.normalized()) : Eigen::Vector3d::UnitZ();
  return p;
}

void expect_same_pose(const Rigid3& a, const Rigid3& b) {
  EXPECT_LT((a.rotation - b.rotation).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((a.translation - b.translation).cwiseAbs().maxCoeff(), 1e-12);
}

// The invariant over many default-range samples of one frame.
void check_3d_invariant_on(const Frame& f, int samples, uint64_t seed, double min_valid_share) {
  AugmentOptions o;
  Rng rng(seed);
  double valid_share = 0;
  for (int i = 0; i < samples; ++i) {
    AugmentParams p = sample_augment_params(o, rng);
    Reproject3dStats st;
    Frame out = augment_3d(f, p.perturb, p.noise_seed, o, &st);
    test::ReprojectionCheck c = check_reprojection(out);
    EXPECT_EQ(c.off_pixel, 0) << "sample " << i << ": max error " << c.max_error_px << " px";
    EXPECT_EQ(c.behind, 0) << "sample " << i;
    EXPECT_LE(c.max_error_px, 0.5 + 1e-3);
    EXPECT_EQ(inconsistent_pixels(out), 0);
    expect_same_pose(out.world_from_cam, f.world_from_cam * p.perturb.delta());
    EXPECT_EQ(out.camera.fx, f.camera.fx);
    EXPECT_EQ(out.camera.cy, f.camera.cy);
    EXPECT_EQ(st.points, f.valid_count());
    EXPECT_EQ(st.exact_pixels + st.splat_pixels, out.valid_count());
    EXPECT_EQ(st.unreached_pixels, f.width() * f.height() - out.valid_count());
    valid_share += static_cast<double>(out.valid_count()) / (f.width() * f.height()) / samples;
  }
  EXPECT_GT(valid_share, min_valid_share);  // the views are not (mostly) empty
}

TEST(augment, three_d_coordinates_project_into_their_pixel_synthetic) {
  check_3d_invariant_on(test::synth_frame("room", 160, 120, 4), 25, 7, 0.3);
  check_3d_invariant_on(test::synth_frame("stairs", 160, 120, 2), 10, 8, 0.2);
}

TEST(augment, three_d_coordinates_project_into_their_pixel_synthetic_scene_files) {
  // Through the data layer: the synthetic scene's files (16-bit depth in mm), read with Scene::load.
  Frame f = test::scene_frame(test::small_synthetic_scene("room", 160, 120), "seq-01/frame-000003", 160, 120);
  check_3d_invariant_on(f, 15, 9, 0.3);
}

TEST(augment, three_d_coordinates_project_into_their_pixel_real) {
  SCR_REQUIRE_TEST_DATA(data);
  for (const char* id : {"seq-01/frame-000150", "seq-02/frame-000195"}) {
    Frame f = test::scene_frame(data / "redkitchen-mini", id, 320, 240);
    ASSERT_GT(f.valid_count(), 10000) << id;
    check_3d_invariant_on(f, 12, 10, 0.3);
  }
}

// Zero perturbation: every source point goes back to its own pixel (coordinates on the pixel rays).
TEST(augment, three_d_identity_is_the_frame) {
  Frame f = test::synth_frame("room", 160, 120, 5);
  Reproject3dStats st;
  Frame out = augment_3d(f, Perturb3dParams{}, 1, AugmentOptions{}, &st);
  EXPECT_TRUE(test::same_bytes(out.mask, f.mask));
  EXPECT_EQ(st.splat_pixels, 0);
  for (int y = 0; y < 120; ++y)
    for (int x = 0; x < 160; ++x) {
      if (!f.mask.at<uint8_t>(y, x)) continue;
      EXPECT_EQ(std::memcmp(&out.coords.at<cv::Vec3f>(y, x), &f.coords.at<cv::Vec3f>(y, x), 12), 0);
      EXPECT_EQ(out.color.at<cv::Vec3b>(y, x), f.color.at<cv::Vec3b>(y, x));
    }
}

// Moving towards a plane magnifies it: without splats the forward projection leaves pinholes; with them the
// new view (which sees only part of the plane) is completely valid.
TEST(augment, three_d_no_pinholes_moving_towards_a_plane) {
  Frame f = test::plane_frame(320, 240, 1.5);
  Perturb3dParams forward = perturb(Eigen::Vector3d::UnitX(), 0, {0, 0, 0.2});
  Frame out = augment_3d(f, forward, 3);
  EXPECT_EQ(out.valid_count(), 320 * 240);
  EXPECT_EQ(check_reprojection(out).off_pixel, 0);

  AugmentOptions no_splat;
  no_splat.splat_max_radius_px = 0;
  Frame holes = augment_3d(f, forward, 3, no_splat);
  EXPECT_GT(isolated_invalid_pixels(holes.mask), 1000);  // the test can see pinholes
  EXPECT_EQ(check_reprojection(holes).off_pixel, 0);

  // A tilted plane, turned and approached: no isolated invalid pixel anywhere.
  Frame tilted = test::plane_frame(320, 240, 1.2, 35);
  for (const Perturb3dParams& p :
       {perturb({0, 1, 0}, 20, {0.05, 0, 0.2}), perturb({1, 1, 0}, 30, {-0.1, 0.05, 0.15}),
        perturb({0, 0, 1}, 45, {0, 0, 0.2}), perturb({0.3, -1, 0.2}, 60, {0.1, -0.1, 0.1})}) {
    Frame o = augment_3d(tilted, p, 4);
    EXPECT_EQ(isolated_invalid_pixels(o.mask), 0) << p.angle_deg;
    EXPECT_EQ(test::pinholes_in_surfaces(o), 0) << p.angle_deg;
    EXPECT_GT(o.valid_count(), 5000);
    EXPECT_EQ(check_reprojection(o).off_pixel, 0);
    EXPECT_EQ(check_reprojection(o).behind, 0);
  }
}

TEST(augment, three_d_no_pinholes_in_a_synthetic_room) {
  // The room has depth edges: moving in reveals one-pixel slivers of background beside them (no source saw
  // them: they stay invalid); inside surfaces there must be no pinhole. Without splats there are many.
  AugmentOptions no_splat;
  no_splat.splat_max_radius_px = 0;
  for (int index : {0, 4, 8}) {
    Frame f = test::synth_frame("room", 320, 240, index);
    for (const Perturb3dParams& p :
         {perturb({0.2, 1, 0}, 10, {0.02, 0, 0.2}), perturb({1, 0, 0.3}, 25, {0, 0.1, 0.15})}) {
      Frame out = augment_3d(f, p, 5);
      EXPECT_EQ(test::pinholes_in_surfaces(out), 0) << index;
      EXPECT_EQ(check_reprojection(out).off_pixel, 0);
    }
    EXPECT_GT(test::pinholes_in_surfaces(augment_3d(f, perturb({0.2, 1, 0}, 10, {0.02, 0, 0.2}), 5, no_splat)), 100);
  }
}

// Points that end up behind the new camera are dropped; had they been projected they would land mirrored
// inside the image.
TEST(augment, three_d_drops_points_behind_the_camera) {
  const int w = 160, h = 120;
  Frame f = test::frame_from_depth_fn(w, h, [](int u, int) { return u < 80 ? 0.1 : 2.0; });
  Reproject3dStats st;
  Frame out = augment_3d(f, perturb({1, 0, 0}, 0, {0, 0, 0.3}), 6, AugmentOptions{}, &st);
  EXPECT_EQ(st.behind, 80 * h);
  EXPECT_EQ(check_reprojection(out).behind, 0);
  // Every valid coordinate is from the far half (depth 2 - 0.3 in the new camera).
  const Rigid3 new_from_world = out.world_from_cam.inverse();
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (out.mask.at<uint8_t>(y, x)) {
        const cv::Vec3f& p = out.coords.at<cv::Vec3f>(y, x);
        EXPECT_NEAR((new_from_world * Eigen::Vector3d(p[0], p[1], p[2])).z(), 1.7, 1e-4);
      }
}

// z-buffer: at every output pixel the depth is at most that of any source point whose projection rounds
// into the pixel (the nearest wins); a foreground square in front of a wall occludes the wall after a
// sideways move.
TEST(augment, three_d_nearest_point_wins) {
  const int w = 160, h = 120;
  Frame f = test::frame_from_depth_fn(
      w, h, [](int u, int v) { return (u >= 60 && u < 100 && v >= 40 && v < 80) ? 1.0 : 2.5; });
  const Perturb3dParams p = perturb({0, 1, 0}, 5, {0.15, 0.02, 0});
  Frame out = augment_3d(f, p, 7);
  const Rigid3 new_from_world = out.world_from_cam.inverse();
  std::vector<double> nearest(w * h, std::numeric_limits<double>::infinity());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const cv::Vec3f& c = f.coords.at<cv::Vec3f>(y, x);
      Eigen::Vector3d q = new_from_world * Eigen::Vector3d(c[0], c[1], c[2]);
      Eigen::Vector2d uv = out.camera.project(q);
      int iu = static_cast<int>(std::floor(uv.x() + 0.5)), iv = static_cast<int>(std::floor(uv.y() + 0.5));
      if (iu >= 0 && iu < w && iv >= 0 && iv < h) nearest[iv * w + iu] = std::min(nearest[iv * w + iu], q.z());
    }
  int foreground = 0, checked = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!std::isfinite(nearest[y * w + x])) continue;
      ASSERT_TRUE(out.mask.at<uint8_t>(y, x)) << x << "," << y;
      const cv::Vec3f& c = out.coords.at<cv::Vec3f>(y, x);
      const double z = (new_from_world * Eigen::Vector3d(c[0], c[1], c[2])).z();
      EXPECT_LE(z, nearest[y * w + x] + 1e-5) << x << "," << y;
      ++checked;
      foreground += z < 1.5;
    }
  EXPECT_GT(checked, w * h / 2);
  EXPECT_GT(foreground, 1000);
}

TEST(augment, three_d_unreached_pixels_are_noise) {
  Frame f = test::plane_frame(160, 120, 2.0);
  // Turn away by 30 degrees: about a third of the view sees past the plane's edge.
  Reproject3dStats st;
  Frame a = augment_3d(f, perturb({0, 1, 0}, 30, {0, 0, 0}), 11, AugmentOptions{}, &st);
  Frame b = augment_3d(f, perturb({0, 1, 0}, 30, {0, 0, 0}), 12);
  ASSERT_GT(st.unreached_pixels, 1000);
  std::set<uint32_t> colours;
  int differ = 0;
  for (int y = 0; y < 120; ++y)
    for (int x = 0; x < 160; ++x) {
      if (a.mask.at<uint8_t>(y, x)) continue;
      const cv::Vec3b& c = a.color.at<cv::Vec3b>(y, x);
      colours.insert(c[0] | c[1] << 8 | c[2] << 16);
      differ += c != b.color.at<cv::Vec3b>(y, x);
    }
  EXPECT_GT(colours.size(), st.unreached_pixels * 0.95);  // a different colour each
  EXPECT_GT(differ, st.unreached_pixels * 0.95);          // and another noise for another seed
  EXPECT_TRUE(test::same_bytes(a.mask, b.mask));
}

TEST(augment, same_seed_same_bytes_different_seed_different) {
  Frame f = test::synth_frame("room", 160, 120, 1);
  AugmentOptions o;
  std::set<AugmentMode> seen;
  for (uint64_t seed = 0; seed < 12; ++seed) {
    AugmentResult a = augment_with_params(f, o, seed), b = augment_with_params(f, o, seed);
    EXPECT_TRUE(test::same_frame_bytes(a.frame, b.frame)) << seed;
    EXPECT_EQ(a.params.to_json(), b.params.to_json());
    seen.insert(a.params.mode);
    Frame c = augment(f, o, seed + 1000);
    EXPECT_FALSE(test::same_bytes(a.frame.color, c.color)) << seed;
  }
  EXPECT_EQ(seen.size(), 3u);  // the seeds reach all three modes
  // Forced modes through apply_augment: each different from the frame, also for the same draw.
  Rng rng(3);
  AugmentParams p = sample_augment_params(o, rng);
  p.mode = AugmentMode::k2d;
  Frame two = apply_augment(f, p, o);
  p.mode = AugmentMode::k3d;
  Frame three = apply_augment(f, p, o);
  p.mode = AugmentMode::kOriginal;
  Frame orig = apply_augment(f, p, o);
  EXPECT_TRUE(test::same_frame_bytes(orig, f));
  EXPECT_NE(orig.color.data, f.color.data);  // a deep copy
  EXPECT_FALSE(test::same_bytes(two.color, f.color));
  EXPECT_FALSE(test::same_bytes(three.color, f.color));
  expect_same_pose(two.world_from_cam, f.world_from_cam);
  expect_same_pose(three.world_from_cam, f.world_from_cam * p.perturb.delta());
}

TEST(augment, same_seed_same_bytes_real) {
  auto f = test::redkitchen_frame();
  if (!f) GTEST_SKIP() << "SCR_TEST_DATA is not set: skipping real-data test";
  AugmentOptions o;
  o.p_2d = 0.5, o.p_3d = 0.5, o.p_original = 0;
  for (uint64_t seed : {1, 2, 3, 4}) {
    EXPECT_TRUE(test::same_frame_bytes(augment(*f, o, seed), augment(*f, o, seed))) << seed;
    EXPECT_FALSE(test::same_bytes(augment(*f, o, seed).color, augment(*f, o, seed + 1).color)) << seed;
  }
}

// Workers call augment in parallel (each has its own scratch): results equal the sequential ones.
TEST(augment, parallel_calls_give_the_sequential_bytes) {
  Frame f = test::synth_frame("room", 160, 120, 2);
  AugmentOptions o;
  const int n = 32;
  std::vector<Frame> seq(n), par(n);
  for (int i = 0; i < n; ++i) seq[i] = augment(f, o, Rng::derive(77, i));
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int i = t; i < n; i += 4) par[i] = augment(f, o, Rng::derive(77, i));
    });
  for (auto& th : threads) th.join();
  for (int i = 0; i < n; ++i) EXPECT_TRUE(test::same_frame_bytes(seq[i], par[i])) << i;
}

TEST(augment, one_sample_call_checks_its_options) {
  Frame f = test::plane_frame(32, 24, 1.0);
  AugmentOptions o;
  o.p_2d = 0.9;
  EXPECT_THROW(augment(f, o, 1), Error);
}

}  // namespace
}  // namespace scr

namespace scr {

// sample_ray_camera: the camera an augmented image was seen from. Fits u = F * X / Z + c' (and the same in v)
// over every valid label, in the camera frame at the returned centre (rotation: the frame's pose), and
// checks F against the returned focal length: the 2D warp's zoom scales it, the 3D re-projection keeps it
// but moves the centre.
TEST(augment, sample_ray_camera_is_the_camera_the_labels_project_through) {
  const int w = 64, h = 48;
  const Frame f = test::synth_frame("room", w, h, 2);
  struct Fit {
    double focal_u = 0, focal_v = 0, max_residual_px = 0;
  };
  auto fit = [&](const Frame& a, const SampleRayCamera& rc) {
    std::vector<std::array<double, 4>> s;  // X/Z, u, Y/Z, v
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) {
        if (!a.mask.at<uint8_t>(v, u)) continue;
        const cv::Vec3f p = a.coords.at<cv::Vec3f>(v, u);
        const Eigen::Vector3d d =
            a.world_from_cam.rotation.transpose() * (Eigen::Vector3d(p[0], p[1], p[2]) - rc.centre_world);
        s.push_back({d.x() / d.z(), static_cast<double>(u), d.y() / d.z(), static_cast<double>(v)});
      }
    EXPECT_GT(s.size(), static_cast<size_t>(w * h / 3));
    Fit r;
    double line[2][2];
    for (int axis = 0; axis < 2; ++axis) {
      double ma = 0, mu = 0;
      for (const auto& q : s) ma += q[2 * axis], mu += q[2 * axis + 1];
      ma /= s.size(), mu /= s.size();
      double cov = 0, var = 0;
      for (const auto& q : s)
        cov += (q[2 * axis] - ma) * (q[2 * axis + 1] - mu), var += (q[2 * axis] - ma) * (q[2 * axis] - ma);
      line[axis][0] = cov / var;
      line[axis][1] = mu - line[axis][0] * ma;
    }
    r.focal_u = line[0][0];
    r.focal_v = line[1][0];
    for (const auto& q : s)
      for (int axis = 0; axis < 2; ++axis)
        r.max_residual_px =
            std::max(r.max_residual_px, std::abs(line[axis][0] * q[2 * axis] + line[axis][1] - q[2 * axis + 1]));
    return r;
  };
  AugmentOptions o;
  o.subpixel_depth_ratio = 0.05;  // 2D labels on the sampled rays (else up to half a pixel off)
  // 2D: a zoom by 1.2 and a shift, no roll (a roll would mix the two axes of the fit).
  AugmentParams p2;
  p2.mode = AugmentMode::k2d;
  p2.affine.scale = 1.2;
  p2.affine.translation_x = 0.05;
  p2.affine.translation_y = -0.03;
  const Frame a2 = apply_augment(f, p2, o);
  const SampleRayCamera r2 = sample_ray_camera(a2, p2);
  const Fit f2 = fit(a2, r2);
  EXPECT_NEAR(r2.focal_px, 1.2 * f.camera.fx, 1e-9);
  EXPECT_NEAR(f2.focal_u, r2.focal_px, 0.01 * r2.focal_px);
  EXPECT_NEAR(f2.focal_v, r2.focal_px, 0.01 * r2.focal_px);
  EXPECT_LT(f2.max_residual_px, 0.6);  // nearest labels at depth edges: within half a pixel
  EXPECT_EQ(r2.centre_world, f.world_from_cam.translation);
  // 3D: a new camera 0.4 m away, turned by 10 deg; labels project within half a pixel of their pixels.
  AugmentParams p3;
  p3.mode = AugmentMode::k3d;
  p3.perturb.rotation_axis = Eigen::Vector3d(0.3, 1.0, 0.2).normalized();
  p3.perturb.angle_deg = 10.0;
  p3.perturb.translation_direction = Eigen::Vector3d(1.0, -0.2, 0.5).normalized();
  p3.perturb.translation_m = 0.4;
  const Frame a3 = apply_augment(f, p3, o);
  const SampleRayCamera r3 = sample_ray_camera(a3, p3);
  const Fit f3 = fit(a3, r3);
  EXPECT_DOUBLE_EQ(r3.focal_px, f.camera.fx);
  EXPECT_NEAR(f3.focal_u, f.camera.fx, 0.01 * f.camera.fx);
  EXPECT_LT(f3.max_residual_px, 0.6);
  EXPECT_GT((r3.centre_world - f.world_from_cam.translation).norm(), 0.39);
  // The check can fail: from the original camera's centre the 3D labels do not line up.
  SampleRayCamera wrong = r3;
  wrong.centre_world = f.world_from_cam.translation;
  EXPECT_GT(fit(a3, wrong).max_residual_px, 2.0);
  // Original: the frame's own camera.
  AugmentParams p0;
  const SampleRayCamera r0 = sample_ray_camera(f, p0);
  EXPECT_DOUBLE_EQ(r0.focal_px, f.camera.fx);
  EXPECT_LT(fit(f, r0).max_residual_px, 0.01);
}

}  // namespace scr
