// AugmentOptions (check, JSON), the parameter structs and the sampler.
#include <algorithm>
#include <cmath>

#include "augment/augment.h"
#include "core/options.h"

namespace scr {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Uniform on the unit sphere: z uniform in [-1, 1], azimuth uniform in [0, 2 pi) (2 draws).
Eigen::Vector3d uniform_unit_vector(Rng& rng) {
  double z = rng.uniform(-1.0, 1.0);
  double phi = rng.uniform(0.0, 2.0 * kPi);
  double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  return {r * std::cos(phi), r * std::sin(phi), z};
}

}  // namespace

std::string to_string(AugmentMode mode) {
  switch (mode) {
    case AugmentMode::k2d:
      return "2d";
    case AugmentMode::k3d:
      return "3d";
    case AugmentMode::kOriginal:
      break;
  }
  return "original";
}

AugmentMode augment_mode_from_string(const std::string& text) {
  if (text == "2d") return AugmentMode::k2d;
  if (text == "3d") return AugmentMode::k3d;
  if (text == "original") return AugmentMode::kOriginal;
  fail("augment mode", "'" + text + "' is not one of 2d, 3d, original");
}

const std::vector<OptionField<AugmentOptions>>& augment_option_fields() {
  using A = AugmentOptions;
  static const std::vector<OptionField<A>> fields = {
      number_field<A>("translation_x_max", "", "", 0.0, 1.0, &A::translation_x_max,
                      "2D: t_x uniform in [-this, this] times the image width"),
      number_field<A>("translation_y_max", "", "", 0.0, 1.0, &A::translation_y_max,
                      "2D: t_y uniform in [-this, this] times the image height"),
      number_field<A>("rotation_max_deg", "", "deg", 0.0, 180.0, &A::rotation_max_deg,
                      "2D: in-plane rotation uniform in [-this, this]"),
      number_field<A>("scale_min", "", "", 0.05, 20.0, &A::scale_min, "2D: scale uniform in [scale_min, scale_max]"),
      number_field<A>("scale_max", "", "", 0.05, 20.0, &A::scale_max, "2D: scale uniform in [scale_min, scale_max]"),
      number_field<A>("angle_min_deg", "", "deg", 0.0, 180.0, &A::angle_min_deg,
                      "3D: rotation angle uniform in [min, max]"),
      number_field<A>("angle_max_deg", "", "deg", 0.0, 180.0, &A::angle_max_deg,
                      "3D: rotation angle uniform in [min, max]"),
      number_field<A>("translation_min_m", "", "m", 0.0, 10.0, &A::translation_min_m,
                      "3D: translation length uniform in [min, max]"),
      number_field<A>("translation_max_m", "", "m", 0.0, 10.0, &A::translation_max_m,
                      "3D: translation length uniform in [min, max] (paper 0.2)"),
      number_field<A>("brightness_max", "", "", 0.0, 1.0, &A::brightness_max,
                      "photometric: colour times a factor uniform in [1 - this, 1 + this] (0: none; not in the paper)"),
      number_field<A>("contrast_max", "", "", 0.0, 1.0, &A::contrast_max,
                      "photometric: deviation from the mean grey times a factor in [1 - this, 1 + this]"),
      number_field<A>("saturation_max", "", "", 0.0, 1.0, &A::saturation_max,
                      "photometric: each pixel's deviation from its grey times a factor in [1 - this, 1 + this]"),
      number_field<A>("p_2d", "", "", 0.0, 1.0, &A::p_2d, "share of 2D samples (the three shares sum to 1)"),
      number_field<A>("p_3d", "", "", 0.0, 1.0, &A::p_3d, "share of 3D samples"),
      number_field<A>("p_original", "", "", 0.0, 1.0, &A::p_original, "share of unchanged samples"),
      number_field<A>("near_m", "", "m", 1e-6, 100.0, &A::near_m, "3D: points nearer than this are dropped"),
      number_field<A>("splat_max_radius_px", "", "px", 0.0, 32.0, &A::splat_max_radius_px,
                      "3D: cap on a point's splat half-extent (0: no hole closing)"),
      number_field<A>("splat_depth_ratio", "", "", 0.0, 10.0, &A::splat_depth_ratio,
                      "3D: depths differing by more than this fraction are different surfaces"),
      number_field<A>("subpixel_depth_ratio", "", "", 0.0, 10.0, &A::subpixel_depth_ratio,
                      "2D: labels on the sampled ray where the four source depths agree within this fraction (0: "
                      "nearest pixel)"),
  };
  return fields;
}

void AugmentOptions::check() const {
  fields_check(augment_option_fields(), *this);  // each field's range
  check_that(scale_min <= scale_max, "scale_min", "must be <= scale_max");
  check_that(angle_min_deg <= angle_max_deg, "angle_min_deg", "must be <= angle_max_deg");
  check_that(translation_min_m <= translation_max_m, "translation_min_m", "must be <= translation_max_m");
  check_that(std::abs(p_2d + p_3d + p_original - 1.0) <= 1e-6, "p_2d + p_3d + p_original", "must sum to 1");
}

namespace {

Json vector_json(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }

}  // namespace

Json AugmentOptions::to_json() const { return fields_to_json(augment_option_fields(), *this); }

AugmentOptions AugmentOptions::from_json(const Json& json, const std::string& where) {
  if (!json.is_object()) fail(where, "augmentation options must be a JSON object");
  AugmentOptions o;
  fields_merge_json(augment_option_fields(), json, o, where);
  try {
    o.check();
  } catch (const Error& e) {
    fail(where, e.what());
  }
  return o;
}

Eigen::Matrix<double, 2, 3> Affine2dParams::out_from_src(int width, int height) const {
  const double theta = rotation_deg * kPi / 180.0;
  Eigen::Matrix2d a;
  a << std::cos(theta), -std::sin(theta), std::sin(theta), std::cos(theta);
  a *= scale;
  const Eigen::Vector2d c(0.5 * (width - 1), 0.5 * (height - 1));
  const Eigen::Vector2d t(translation_x * width, translation_y * height);
  Eigen::Matrix<double, 2, 3> m;
  m.leftCols<2>() = a;
  m.col(2) = c + t - a * c;  // p' = c + t + A (p - c)
  return m;
}

Eigen::Matrix<double, 2, 3> Affine2dParams::src_from_out(int width, int height) const {
  const double theta = rotation_deg * kPi / 180.0;
  Eigen::Matrix2d a_inv;  // (s R)^-1 = R^T / s
  a_inv << std::cos(theta), std::sin(theta), -std::sin(theta), std::cos(theta);
  a_inv /= scale;
  const Eigen::Vector2d c(0.5 * (width - 1), 0.5 * (height - 1));
  const Eigen::Vector2d t(translation_x * width, translation_y * height);
  Eigen::Matrix<double, 2, 3> m;
  m.leftCols<2>() = a_inv;
  m.col(2) = c - a_inv * (c + t);  // p = c + A^-1 (p' - c - t)
  return m;
}

Rigid3 Perturb3dParams::delta() const {
  const Eigen::Vector3d axis = rotation_axis.normalized();
  const Eigen::Vector3d dir = translation_direction.normalized();
  return Rigid3(rotation_from_axis_angle(axis * (angle_deg * kPi / 180.0)), dir * translation_m);
}

Json AugmentParams::to_json() const {
  Json j;
  j["mode"] = to_string(mode);
  j["affine"] = {{"translation_x", affine.translation_x},
                 {"translation_y", affine.translation_y},
                 {"rotation_deg", affine.rotation_deg},
                 {"scale", affine.scale}};
  j["fill_rgb"] = Json::array({fill_rgb[0], fill_rgb[1], fill_rgb[2]});
  j["perturb"] = {{"rotation_axis", vector_json(perturb.rotation_axis)},
                  {"angle_deg", perturb.angle_deg},
                  {"translation_direction", vector_json(perturb.translation_direction)},
                  {"translation_m", perturb.translation_m}};
  j["noise_seed"] = noise_seed;
  j["photometric"] = {{"brightness", photometric.brightness},
                      {"contrast", photometric.contrast},
                      {"saturation", photometric.saturation}};
  return j;
}

AugmentParams sample_augment_params(const AugmentOptions& o, Rng& rng) {
  AugmentParams p;
  const double r = rng.uniform();
  p.mode = r < o.p_2d ? AugmentMode::k2d : (r < o.p_2d + o.p_3d ? AugmentMode::k3d : AugmentMode::kOriginal);
  // A probability of exactly 0 never selects its mode, whatever the rounding of the sums above.
  if (p.mode == AugmentMode::kOriginal && o.p_original <= 0.0)
    p.mode = o.p_3d > 0.0 ? AugmentMode::k3d : AugmentMode::k2d;

  p.affine.translation_x = rng.uniform(-o.translation_x_max, o.translation_x_max);
  p.affine.translation_y = rng.uniform(-o.translation_y_max, o.translation_y_max);
  p.affine.rotation_deg = rng.uniform(-o.rotation_max_deg, o.rotation_max_deg);
  p.affine.scale = rng.uniform(o.scale_min, o.scale_max);
  const uint64_t fill = rng.next_u64();
  p.fill_rgb = {static_cast<uint8_t>(fill >> 40), static_cast<uint8_t>(fill >> 48), static_cast<uint8_t>(fill >> 56)};

  p.perturb.rotation_axis = uniform_unit_vector(rng);
  p.perturb.angle_deg = rng.uniform(o.angle_min_deg, o.angle_max_deg);
  p.perturb.translation_direction = uniform_unit_vector(rng);
  p.perturb.translation_m = rng.uniform(o.translation_min_m, o.translation_max_m);
  p.noise_seed = rng.next_u64();
  p.photometric.brightness = 1.0 + rng.uniform(-o.brightness_max, o.brightness_max);
  p.photometric.contrast = 1.0 + rng.uniform(-o.contrast_max, o.contrast_max);
  p.photometric.saturation = 1.0 + rng.uniform(-o.saturation_max, o.saturation_max);
  return p;
}

}  // namespace scr
