// AugmentOptions (defaults, check, JSON) and the sampler (ranges, mix, determinism).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <set>

#include "augment/augment.h"

namespace scr {
namespace {

TEST(augment, options_defaults_are_the_papers) {
  AugmentOptions o;
  EXPECT_DOUBLE_EQ(o.translation_x_max, 0.2);
  EXPECT_DOUBLE_EQ(o.translation_y_max, 0.2);
  EXPECT_DOUBLE_EQ(o.rotation_max_deg, 45.0);
  EXPECT_DOUBLE_EQ(o.scale_min, 0.7);
  EXPECT_DOUBLE_EQ(o.scale_max, 1.5);
  EXPECT_DOUBLE_EQ(o.angle_min_deg, 0.0);
  EXPECT_DOUBLE_EQ(o.angle_max_deg, 60.0);
  EXPECT_DOUBLE_EQ(o.translation_min_m, 0.0);
  EXPECT_DOUBLE_EQ(o.translation_max_m, 0.2);
  EXPECT_DOUBLE_EQ(o.p_2d, 0.4);
  EXPECT_DOUBLE_EQ(o.p_3d, 0.5);
  EXPECT_DOUBLE_EQ(o.p_original, 0.1);
  EXPECT_NO_THROW(o.check());
}

// Each bad value must be rejected with a message naming the field.
TEST(augment, options_check_rejects_bad_values_naming_the_field) {
  struct Case {
    const char* name;
    std::function<void(AugmentOptions&)> set;
  };
  const double nan = std::nan("");
  const std::vector<Case> cases = {
      {"translation_x_max", [](AugmentOptions& o) { o.translation_x_max = -0.1; }},
      {"translation_x_max", [](AugmentOptions& o) { o.translation_x_max = 1.5; }},
      {"translation_y_max", [&](AugmentOptions& o) { o.translation_y_max = nan; }},
      {"rotation_max_deg", [](AugmentOptions& o) { o.rotation_max_deg = 200; }},
      {"scale_min", [](AugmentOptions& o) { o.scale_min = 0; }},
      {"scale_max", [](AugmentOptions& o) { o.scale_max = 100; }},
      {"scale_min", [](AugmentOptions& o) { o.scale_min = 1.6; }},  // > scale_max
      {"angle_min_deg", [](AugmentOptions& o) { o.angle_min_deg = 61; }},
      {"angle_max_deg", [](AugmentOptions& o) { o.angle_max_deg = -1; }},
      {"translation_min_m", [](AugmentOptions& o) { o.translation_min_m = 0.3; }},
      {"translation_max_m", [](AugmentOptions& o) { o.translation_max_m = 11; }},
      {"p_2d", [](AugmentOptions& o) { o.p_2d = -0.1; }},
      {"p_3d", [](AugmentOptions& o) { o.p_3d = 1.2; }},
      {"p_original", [&](AugmentOptions& o) { o.p_original = nan; }},
      {"p_2d + p_3d + p_original", [](AugmentOptions& o) { o.p_2d = 0.5; }},
      {"near_m", [](AugmentOptions& o) { o.near_m = 0; }},
      {"splat_max_radius_px", [](AugmentOptions& o) { o.splat_max_radius_px = 100; }},
      {"splat_depth_ratio", [](AugmentOptions& o) { o.splat_depth_ratio = -1; }},
      {"subpixel_depth_ratio", [](AugmentOptions& o) { o.subpixel_depth_ratio = -0.01; }},
  };
  for (const Case& c : cases) {
    AugmentOptions o;
    c.set(o);
    try {
      o.check();
      ADD_FAILURE() << "check() accepted a bad " << c.name;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(c.name), std::string::npos) << e.what();
    }
  }
  AugmentOptions ok;
  ok.p_2d = 0.4 + 5e-7;  // within the 1e-6 tolerance of the sum
  EXPECT_NO_THROW(ok.check());
}

TEST(augment, options_json_round_trip) {
  AugmentOptions o;
  o.translation_x_max = 0.11;
  o.translation_y_max = 0.12;
  o.rotation_max_deg = 13;
  o.scale_min = 0.9;
  o.scale_max = 1.1;
  o.angle_min_deg = 5;
  o.angle_max_deg = 25;
  o.translation_min_m = 0.01;
  o.translation_max_m = 0.05;
  o.p_2d = 0.25;
  o.p_3d = 0.25;
  o.p_original = 0.5;
  o.near_m = 0.02;
  o.splat_max_radius_px = 2;
  o.splat_depth_ratio = 0.1;
  o.subpixel_depth_ratio = 0.07;
  o.brightness_max = 0.15;
  o.contrast_max = 0.25;
  o.saturation_max = 0.3;
  Json j = Json::parse(o.to_json().dump());
  AugmentOptions r = AugmentOptions::from_json(j, "test.json");
  EXPECT_EQ(r.to_json(), o.to_json());
  EXPECT_EQ(j.size(), 19u);  // every field is written
  EXPECT_DOUBLE_EQ(r.scale_min, 0.9);
  EXPECT_DOUBLE_EQ(r.contrast_max, 0.25);
  EXPECT_DOUBLE_EQ(r.p_original, 0.5);

  // Missing keys keep their defaults.
  AugmentOptions partial = AugmentOptions::from_json(Json::parse(R"({"angle_max_deg": 30})"), "x");
  EXPECT_DOUBLE_EQ(partial.angle_max_deg, 30);
  EXPECT_DOUBLE_EQ(partial.scale_max, 1.5);
}

TEST(augment, options_json_rejects_unknown_keys_bad_types_and_bad_values) {
  auto message = [](const char* text) {
    try {
      AugmentOptions::from_json(Json::parse(text), "aug.json");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_NE(message(R"({"rotation_deg": 10})").find("unknown key 'rotation_deg'"), std::string::npos);
  EXPECT_NE(message(R"({"rotation_deg": 10})").find("aug.json"), std::string::npos);
  EXPECT_NE(message(R"({"scale_min": "big"})").find("scale_min"), std::string::npos);
  EXPECT_NE(message(R"({"p_3d": 0.6})").find("p_2d + p_3d + p_original"), std::string::npos);
  EXPECT_NE(message(R"([1, 2])").find("JSON object"), std::string::npos);
}

TEST(augment, mode_names) {
  for (AugmentMode m : {AugmentMode::kOriginal, AugmentMode::k2d, AugmentMode::k3d})
    EXPECT_EQ(augment_mode_from_string(to_string(m)), m);
  EXPECT_THROW(augment_mode_from_string("4d"), Error);
}

// Ranges over many samples: within bounds, reaching near both ends, and the mix within 4 sigma.
TEST(augment, sampled_ranges_are_respected_and_the_mix_is_right) {
  AugmentOptions o;
  Rng rng(20240501);
  const int n = 5000;
  int counts[3] = {0, 0, 0};
  double lo_t = 1, hi_t = -1, lo_r = 1e9, hi_r = -1e9, lo_s = 1e9, hi_s = -1e9, lo_a = 1e9, hi_a = -1e9, lo_l = 1e9,
         hi_l = -1e9;
  Eigen::Vector3d axis_sum = Eigen::Vector3d::Zero(), dir_sum = Eigen::Vector3d::Zero();
  double axis_z2 = 0;
  std::set<uint64_t> noise_seeds;
  for (int i = 0; i < n; ++i) {
    AugmentParams p = sample_augment_params(o, rng);
    counts[static_cast<int>(p.mode)]++;
    for (double t : {p.affine.translation_x, p.affine.translation_y}) {
      EXPECT_LE(std::abs(t), 0.2);
      lo_t = std::min(lo_t, t);
      hi_t = std::max(hi_t, t);
    }
    EXPECT_LE(std::abs(p.affine.rotation_deg), 45.0);
    EXPECT_GE(p.affine.scale, 0.7);
    EXPECT_LE(p.affine.scale, 1.5);
    EXPECT_GE(p.perturb.angle_deg, 0.0);
    EXPECT_LE(p.perturb.angle_deg, 60.0);
    EXPECT_GE(p.perturb.translation_m, 0.0);
    EXPECT_LE(p.perturb.translation_m, 0.2);
    EXPECT_NEAR(p.perturb.rotation_axis.norm(), 1.0, 1e-12);
    EXPECT_NEAR(p.perturb.translation_direction.norm(), 1.0, 1e-12);
    // The delta really turns by the drawn angle and moves by the drawn length.
    Rigid3 d = p.perturb.delta();
    EXPECT_NEAR(rotation_angle_between_deg(Eigen::Matrix3d::Identity(), d.rotation), p.perturb.angle_deg, 1e-6);
    EXPECT_NEAR(d.translation.norm(), p.perturb.translation_m, 1e-12);
    lo_r = std::min(lo_r, p.affine.rotation_deg), hi_r = std::max(hi_r, p.affine.rotation_deg);
    lo_s = std::min(lo_s, p.affine.scale), hi_s = std::max(hi_s, p.affine.scale);
    lo_a = std::min(lo_a, p.perturb.angle_deg), hi_a = std::max(hi_a, p.perturb.angle_deg);
    lo_l = std::min(lo_l, p.perturb.translation_m), hi_l = std::max(hi_l, p.perturb.translation_m);
    axis_sum += p.perturb.rotation_axis;
    dir_sum += p.perturb.translation_direction;
    axis_z2 += p.perturb.rotation_axis.z() * p.perturb.rotation_axis.z();
    noise_seeds.insert(p.noise_seed);
  }
  // The draws cover their ranges (uniform: the extremes of 5000 draws are within 1 % of the ends).
  EXPECT_LT(lo_t, -0.19);
  EXPECT_GT(hi_t, 0.19);
  EXPECT_LT(lo_r, -44.0);
  EXPECT_GT(hi_r, 44.0);
  EXPECT_LT(lo_s, 0.72);
  EXPECT_GT(hi_s, 1.48);
  EXPECT_LT(lo_a, 1.0);
  EXPECT_GT(hi_a, 59.0);
  EXPECT_LT(lo_l, 0.003);
  EXPECT_GT(hi_l, 0.197);
  // Uniform on the sphere: mean ~ 0 (each coordinate has variance 1/3), E[z^2] = 1/3.
  const double sigma_mean = std::sqrt(1.0 / 3.0 / n);
  for (int k = 0; k < 3; ++k) {
    EXPECT_LT(std::abs(axis_sum[k] / n), 4 * sigma_mean);
    EXPECT_LT(std::abs(dir_sum[k] / n), 4 * sigma_mean);
  }
  EXPECT_NEAR(axis_z2 / n, 1.0 / 3.0, 4 * std::sqrt(4.0 / 45.0 / n));  // Var(z^2) = 1/5 - 1/9
  EXPECT_EQ(noise_seeds.size(), static_cast<size_t>(n));
  // The mix: binomial counts within 4 sigma.
  const double p[3] = {0.1, 0.4, 0.5};  // kOriginal, k2d, k3d
  for (int m = 0; m < 3; ++m) EXPECT_NEAR(counts[m], n * p[m], 4 * std::sqrt(n * p[m] * (1 - p[m]))) << "mode " << m;
}

TEST(augment, custom_ranges_and_degenerate_mixes_are_respected) {
  AugmentOptions o;
  o.translation_x_max = 0.0;
  o.translation_y_max = 0.05;
  o.rotation_max_deg = 0.0;
  o.scale_min = o.scale_max = 1.25;
  o.angle_min_deg = 10;
  o.angle_max_deg = 20;
  o.translation_min_m = 0.05;
  o.translation_max_m = 0.1;
  o.p_2d = 0;
  o.p_3d = 0;
  o.p_original = 1;
  o.check();
  Rng rng(5);
  for (int i = 0; i < 2000; ++i) {
    AugmentParams p = sample_augment_params(o, rng);
    EXPECT_EQ(p.mode, AugmentMode::kOriginal);
    EXPECT_EQ(p.affine.translation_x, 0.0);
    EXPECT_LE(std::abs(p.affine.translation_y), 0.05);
    EXPECT_EQ(p.affine.rotation_deg, 0.0);
    EXPECT_EQ(p.affine.scale, 1.25);
    EXPECT_GE(p.perturb.angle_deg, 10);
    EXPECT_LE(p.perturb.angle_deg, 20);
    EXPECT_GE(p.perturb.translation_m, 0.05);
    EXPECT_LE(p.perturb.translation_m, 0.1);
  }
  o.p_original = 0;
  o.p_3d = 1;
  for (int i = 0; i < 500; ++i) EXPECT_EQ(sample_augment_params(o, rng).mode, AugmentMode::k3d);
  o.p_3d = 0;
  o.p_2d = 1;
  for (int i = 0; i < 500; ++i) EXPECT_EQ(sample_augment_params(o, rng).mode, AugmentMode::k2d);
}

TEST(augment, sampler_is_deterministic_and_independent_of_the_mix) {
  AugmentOptions o;
  Rng a(99), b(99), c(100);
  AugmentParams pa = sample_augment_params(o, a), pb = sample_augment_params(o, b), pc = sample_augment_params(o, c);
  EXPECT_EQ(pa.to_json(), pb.to_json());
  EXPECT_NE(pa.to_json(), pc.to_json());
  // Another mix changes only the mode: the geometry drawn for a seed stays.
  AugmentOptions m = o;
  m.p_2d = 0.1, m.p_3d = 0.1, m.p_original = 0.8;
  Rng d(99);
  Json jd = sample_augment_params(m, d).to_json(), ja = pa.to_json();
  jd.erase("mode");
  ja.erase("mode");
  EXPECT_EQ(jd, ja);
}

TEST(augment, affine_maps_are_inverse_and_fix_the_centre) {
  Affine2dParams a;
  a.translation_x = 0.1;
  a.translation_y = -0.15;
  a.rotation_deg = 30;
  a.scale = 1.3;
  const int w = 640, h = 480;
  Eigen::Matrix<double, 2, 3> f = a.out_from_src(w, h), g = a.src_from_out(w, h);
  for (Eigen::Vector2d p : {Eigen::Vector2d(0, 0), Eigen::Vector2d(639, 479), Eigen::Vector2d(12.3, 400.7)}) {
    Eigen::Vector2d q = f.leftCols<2>() * p + f.col(2);
    Eigen::Vector2d back = g.leftCols<2>() * q + g.col(2);
    EXPECT_NEAR((back - p).norm(), 0, 1e-9);
  }
  // The image centre moves by exactly the translation; +x (source) turns towards +y by 30 degrees.
  Eigen::Vector2d c(319.5, 239.5);
  Eigen::Vector2d c_out = f.leftCols<2>() * c + f.col(2);
  EXPECT_NEAR((c_out - c - Eigen::Vector2d(64, -72)).norm(), 0, 1e-9);
  Eigen::Vector2d dx = f.leftCols<2>() * Eigen::Vector2d(1, 0);
  EXPECT_NEAR(std::atan2(dx.y(), dx.x()) * 180 / M_PI, 30, 1e-9);
  EXPECT_NEAR(dx.norm(), 1.3, 1e-12);
}

TEST(augment, params_json_names_everything) {
  Rng rng(1);
  Json j = sample_augment_params(AugmentOptions{}, rng).to_json();
  for (const char* k : {"mode", "affine", "fill_rgb", "perturb", "noise_seed"}) EXPECT_TRUE(j.contains(k)) << k;
  for (const char* k : {"translation_x", "translation_y", "rotation_deg", "scale"})
    EXPECT_TRUE(j["affine"].contains(k));
  for (const char* k : {"rotation_axis", "angle_deg", "translation_direction", "translation_m"})
    EXPECT_TRUE(j["perturb"].contains(k));
}

}  // namespace
}  // namespace scr
