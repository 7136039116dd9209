// The mix: apply a sample's drawn mode, and the one-sample call.
#include "augment/augment.h"
#include "augment/frame_check.h"

namespace scr {

Frame apply_augment(const Frame& sample, const AugmentParams& params, const AugmentOptions& options,
                    Reproject3dStats* stats) {
  switch (params.mode) {
    case AugmentMode::k2d:
      return augment_2d(sample, params.affine, params.fill_rgb, options.subpixel_depth_ratio);
    case AugmentMode::k3d:
      return augment_3d(sample, params.perturb, params.noise_seed, options, stats);
    case AugmentMode::kOriginal:
      break;
  }
  check_augment_input(sample, "augment");
  Frame out;
  out.id = sample.id;
  out.camera = sample.camera;
  out.world_from_cam = sample.world_from_cam;
  out.color = sample.color.clone();
  out.coords = sample.coords.clone();
  out.mask = sample.mask.clone();
  return out;
}

SampleRayCamera sample_ray_camera(const Frame& augmented, const AugmentParams& params) {
  SampleRayCamera c;
  c.centre_world = augmented.world_from_cam.translation;  // the camera centre: world_from_cam * 0
  c.focal_px = augmented.camera.fx * (params.mode == AugmentMode::k2d ? params.affine.scale : 1.0);
  return c;
}

AugmentResult augment_with_params(const Frame& sample, const AugmentOptions& options, uint64_t seed) {
  options.check();
  Rng rng(seed);
  AugmentResult r;
  r.params = sample_augment_params(options, rng);
  r.frame = apply_augment(sample, r.params, options);
  return r;
}

Frame augment(const Frame& sample, const AugmentOptions& options, uint64_t seed) {
  return augment_with_params(sample, options, seed).frame;
}

}  // namespace scr
