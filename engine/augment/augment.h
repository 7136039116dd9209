// Data augmentation of the paper's section 3.3, mixed per sample: a random 2D affine warp of the image and
// its labels (pose and intrinsics unchanged), a random rigid perturbation of the camera with the frame's
// scene points re-projected into the new view (3D), or the original. The sampler (options + Rng -> params)
// is apart from the warps (frame + params -> frame) so the Studio can show and edit what was drawn.
// Pure functions: no globals (the 3D warp's scratch is thread_local), so training workers call them in
// parallel. Conventions in full: docs/augmentation.md.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "core/json_io.h"
#include "core/option_fields.h"
#include "core/rng.h"
#include "data/frame.h"
#include "geometry/rigid.h"

namespace scr {

enum class AugmentMode { kOriginal, k2d, k3d };
std::string to_string(AugmentMode mode);                        // "original" | "2d" | "3d"
AugmentMode augment_mode_from_string(const std::string& text);  // throws scr::Error otherwise

// Every range and probability of the augmentation. Defaults are the paper's (section 3.3). JSON keys are the
// field names; the training config and the Studio embed this object.
struct AugmentOptions {
  // 2D: affine transform about the image centre.
  double translation_x_max = 0.2;  // t_x uniform in [-this, this] times the image width (pixels); [0, 1]
  double translation_y_max = 0.2;  // t_y uniform in [-this, this] times the image height; [0, 1]
  double rotation_max_deg = 45.0;  // in-plane rotation uniform in [-this, this] degrees; [0, 180]
  double scale_min = 0.7;          // scale uniform in [scale_min, scale_max]; both in [0.05, 20], min <= max
  double scale_max = 1.5;

  // 3D: rigid perturbation of the camera. Axis and translation direction uniform on the unit sphere.
  double angle_min_deg = 0.0;  // rotation angle uniform in [min, max] degrees; both in [0, 180]
  double angle_max_deg = 60.0;
  double translation_min_m = 0.0;  // translation length uniform in [min, max] metres (paper: 0-200 mm); [0, 10]
  double translation_max_m = 0.2;

  // Photometric (not in the paper; every sample, whatever its mode, after the warp): colour jitter as real
  // cameras' exposure and white balance vary. Each factor uniform in [1 - this, 1 + this]; [0, 1]; 0: none.
  double brightness_max = 0.0;  // every channel times the factor
  double contrast_max = 0.0;    // the deviation from the image's mean grey times the factor
  double saturation_max = 0.0;  // each pixel's deviation from its own grey (channel mean) times the factor

  // The mix per sample; each in [0, 1], summing to 1 (within 1e-6).
  double p_2d = 0.4;
  double p_3d = 0.5;
  double p_original = 0.1;

  // 3D re-projection details (not in the paper).
  double near_m = 0.01;              // points at depth <= this (metres) in the new camera are dropped; [1e-6, 100]
  double splat_max_radius_px = 3.0;  // cap on a point's splat half-extent, pixels (0: no hole closing); [0, 32]
  double splat_depth_ratio = 0.05;   // neighbours whose new depths differ by more than this fraction are
                                     // different surfaces (no splat bridges them; a splat overwrites a pixel
                                     // only if it is nearer by more than this); [0, 10]
  // 2D labels (not in the paper). 0: each output coordinate is the nearest source pixel's (the exact rule of
  // augment_2d). > 0: where the four source pixels around the sampled position are valid and their depths
  // differ by at most this fraction of the nearest, the coordinate on the sampled position's own ray instead
  // (inverse depth interpolated bilinearly, exact on a plane), so labels sit where the bilinear colour was
  // taken rather than up to half a pixel away; [0, 10]
  double subpixel_depth_ratio = 0.0;

  void check() const;  // throws scr::Error naming the field and its allowed range
  Json to_json() const;
  // Missing keys keep their defaults; an unknown key is an error naming it; `where` names the file.
  static AugmentOptions from_json(const Json& json, const std::string& where = "augment options");
};

// Every field of AugmentOptions: config key, unit, range, help (to_json, from_json, check(), scr-studio's
// --aug KEY=VALUE and the augmentation lab's sliders use it).
const std::vector<OptionField<AugmentOptions>>& augment_option_fields();

// 2D parameters. Pixel-centre coordinates (pixel (0, 0) covers [-0.5, 0.5]^2), x right, y down; the image
// centre is c = ((W - 1) / 2, (H - 1) / 2). Forward map, source pixel p to output pixel:
//   p' = c + t + s * R(theta) * (p - c),  t = (translation_x * W, translation_y * H),
//   R(theta) = [cos -sin; sin cos]  (positive theta turns the content clockwise on screen, y being down).
// The warp samples output pixel p' at src_from_out(p') (the inverse map).
struct Affine2dParams {
  double translation_x = 0.0;  // fraction of the width; +: content moves right
  double translation_y = 0.0;  // fraction of the height; +: content moves down
  double rotation_deg = 0.0;   // theta, degrees
  double scale = 1.0;          // s; > 1 magnifies about the image centre

  // 2x3 matrices [A | b] acting on (x, y, 1) for a width x height image.
  Eigen::Matrix<double, 2, 3> out_from_src(int width, int height) const;
  Eigen::Matrix<double, 2, 3> src_from_out(int width, int height) const;
};

// 3D parameters: the perturbation delta = cam_from_newcam (maps points of the new camera into the original
// camera's frame). Its rotation turns by angle_deg about rotation_axis, its translation is
// translation_m * translation_direction; both vectors unit and expressed in the original camera frame, so
// the new camera's centre sits at that translation in the original camera's frame. The new pose is
//   world_from_newcam = world_from_cam * delta.
struct Perturb3dParams {
  Eigen::Vector3d rotation_axis = Eigen::Vector3d::UnitZ();
  double angle_deg = 0.0;
  Eigen::Vector3d translation_direction = Eigen::Vector3d::UnitZ();
  double translation_m = 0.0;

  Rigid3 delta() const;  // cam_from_newcam
};

// Colour jitter factors (AugmentOptions' photometric ranges); 1 changes nothing.
struct PhotometricParams {
  double brightness = 1.0, contrast = 1.0, saturation = 1.0;
  bool identity() const { return brightness == 1.0 && contrast == 1.0 && saturation == 1.0; }
};

// One sample's draw. Both the 2D and the 3D parameters are always drawn (fixed number of draws per seed),
// so a seed gives the same geometry whatever the mix probabilities; only `mode`'s part is applied. The
// photometric factors are drawn last, so the geometry of a seed is what it was before they existed.
struct AugmentParams {
  AugmentMode mode = AugmentMode::kOriginal;
  Affine2dParams affine;                     // applied when mode == k2d
  std::array<uint8_t, 3> fill_rgb{0, 0, 0};  // 2D: the one colour of every pixel without a source
  Perturb3dParams perturb;                   // applied when mode == k3d
  uint64_t noise_seed = 0;                   // 3D: seeds the per-pixel noise colour of unreached pixels
  PhotometricParams photometric;             // applied to every sample

  Json to_json() const;  // for labels, the CLI's record and the Studio
};

// What the 3D re-projection did (counts of source points and of output pixels).
struct Reproject3dStats {
  int points = 0;            // valid source points
  int behind = 0;            // dropped: depth <= near_m in the new camera
  int outside = 0;           // in front but projecting outside the image
  int exact_pixels = 0;      // output pixels holding a source point itself (it projects into the pixel)
  int splat_pixels = 0;      // output pixels filled by a splat (coordinate re-derived on the pixel's ray)
  int unreached_pixels = 0;  // output pixels no point reaches (noise colour, invalid)
};

// Draws one sample's parameters from `rng` (16 draws: mode, 4 affine, fill, 6 perturbation, noise seed, 3
// photometric).
// options.check() is the caller's job (sample_augment_params does not validate).
AugmentParams sample_augment_params(const AugmentOptions& options, Rng& rng);

// The 2D warp. Output pixel p' has a source when (x, y) = src_from_out(p') lies in the image,
// -0.5 <= x < W - 0.5 and -0.5 <= y < H - 0.5. Colour: bilinear at (x, y) (cv::warpAffine, replicated
// border) where there is a source, exactly fill_rgb where there is none. Coordinates and mask: nearest,
// exactly: the source pixel (floor(x + 0.5), floor(y + 0.5)) if there is a source and it is valid there;
// otherwise mask 0, coordinates NaN. With subpixel_depth_ratio > 0 (AugmentOptions) a pixel whose four
// source pixels around (x, y) are valid and within that depth ratio gets instead the point on the ray of
// (x, y) in the sample's camera, at the inverse depth interpolated bilinearly between them. Pose, intrinsics
// and id unchanged.
Frame augment_2d(const Frame& sample, const Affine2dParams& params, const std::array<uint8_t, 3>& fill_rgb,
                 double subpixel_depth_ratio = 0.0);

// The 3D re-projection with the same intrinsics: every valid p_world is projected into the new camera
// (world_from_newcam = world_from_cam * delta) to its nearest pixel with a z-buffer (nearest point wins;
// depth <= near_m dropped). Pinholes where the new view is closer are closed by splats: each point also
// covers an axis-aligned box of half-extent 0.5 * (|a| + |b|) per axis (a, b: the projected offsets to its
// depth-continuous source neighbours, capped at splat_max_radius_px); a pixel a splat fills gets the point's
// colour and the coordinate on the pixel's own ray at the point's new depth (so it projects onto the
// pixel). Invariant: every valid output coordinate projects within 0.5 px (each axis) of its pixel centre.
// Unreached pixels: a random colour each (from noise_seed), mask 0, coordinates NaN. The result's pose is
// world_from_newcam; only the options' near_m, splat_max_radius_px, splat_depth_ratio are used.
Frame augment_3d(const Frame& sample, const Perturb3dParams& params, uint64_t noise_seed,
                 const AugmentOptions& options = {}, Reproject3dStats* stats = nullptr);

// The colour jitter in place on a CV_8UC3 image: saturation (each pixel's deviation from its channel mean),
// contrast (the deviation from the image's mean grey), brightness (a factor), rounded and clamped to 0-255.
void apply_photometric(cv::Mat& color, const PhotometricParams& params);

// Applies params.mode's warp (kOriginal: a deep copy), then the photometric jitter. `options` supplies the 3D
// re-projection details and the 2D labels' subpixel_depth_ratio.
Frame apply_augment(const Frame& sample, const AugmentParams& params, const AugmentOptions& options = {},
                    Reproject3dStats* stats = nullptr);

// Where an augmented sample's image was seen from, for losses that measure angles at the camera (the
// trainer's ray angle term): the camera centre in the world and the focal length in pixels of the sample's
// image. The 2D warp leaves the frame's pose and intrinsics as they were (the labels stay the source's
// points) but is a roll, a zoom by `scale` and a shift of the principal point: the centre is unchanged and
// the focal length is scale * fx. The 3D re-projection's frame holds the new camera's pose already.
// `augmented` is apply_augment(sample, params, ...)'s result (for kOriginal: the sample).
struct SampleRayCamera {
  Eigen::Vector3d centre_world = Eigen::Vector3d::Zero();
  double focal_px = 0.0;
};
SampleRayCamera sample_ray_camera(const Frame& augmented, const AugmentParams& params);

// The labels of a network whose outputs are `stride` x `stride` blocks of the sample's pixels (an output
// stride, the local network's 8): each output's coordinate is the point at its block's centre, the mean of the
// four pixels around that centre where all four are valid and their distances from `eye_world` (the sample's
// camera centre, sample_ray_camera) lie within `depth_ratio` of the nearest one (one surface: the mean of a
// plane's four points is the plane's point at the centre); NaN elsewhere. The block centre is the output
// pixel's centre under PinholeCamera::scaled_to, where the solver puts the output. stride 1: `coords` itself;
// otherwise an even stride that divides both sides. coords: CV_32FC3, NaN invalid.
cv::Mat coords_at_stride(const cv::Mat& coords, int stride, const Eigen::Vector3d& eye_world, double depth_ratio);
// The depth ratio the training's labels and the evaluation's ground truth at a stride use: 5 %.
inline constexpr double kStrideLabelDepthRatio = 0.05;
// A frame's ground truth at a network's output grid: coords_at_stride of its coordinates from its camera centre.
inline cv::Mat truth_at_stride(const Frame& frame, int stride) {
  return coords_at_stride(frame.coords, stride, frame.world_from_cam.translation, kStrideLabelDepthRatio);
}

// The one-sample call (the Studio's preview, a training worker): check options, Rng(seed), sample, apply.
struct AugmentResult {
  Frame frame;
  AugmentParams params;
};
AugmentResult augment_with_params(const Frame& sample, const AugmentOptions& options, uint64_t seed);
Frame augment(const Frame& sample, const AugmentOptions& options, uint64_t seed);

}  // namespace scr
