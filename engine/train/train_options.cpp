#include "train/train_options.h"

#include <cmath>

#include "core/error.h"
#include "core/options.h"

namespace scr {

TrainOptions TrainOptions::preset_options(const std::string& name) {
  TrainOptions o;
  if (name == "paper") {
    o.preset = "paper";
    return o;  // the struct's defaults are the paper's
  }
  if (name == "cpu") {
    // Measured on a 2-core CPU (docs/training.md): the paper's network at half width with BatchNorm and its
    // first 4 of 7 levels (at 64x48 the deeper ones run at 2x2 and 1x1 pixels and held 93 % of the weights:
    // leaving them out trains about 3x as many steps a second and fits better per second, item 33), at 64x48
    // (the solver still gets 40 x 40 correspondences in original pixel units), bf16 where the CPU has it
    // (precision auto), many small images per step rather than few large ones, a short warm-up and a cosine
    // decay from a high rate, two replicas of one LibTorch thread each (data parallel: intra-op threads do
    // not scale at this size), one loader thread, 2D ranges and 3D rotations narrower than the paper's (they
    // fit faster), a wider 3D translation (0.6 m against 0.2 m: the test paths lie about 0.5 m from the
    // training paths), sub-pixel 2D labels and eq. 1 soft-clamped at 0.5 m (gross errors pull less: 8.3
    // against 9.3 cm at 3900 steps, item 34). About 13-14 minutes on two cores with bf16 (docs/benchmarks.md).
    o.preset = "cpu";
    o.width = 0.5;
    o.levels = 4;
    o.batch_norm = true;
    o.input_width = 64;
    o.input_height = 48;
    o.learning_rate = 2e-3;
    o.schedule = "cosine";
    o.warmup_steps = 100;
    o.batch_size = 32;
    o.max_steps = 12000;
    o.augmentation.translation_x_max = 0.1;
    o.augmentation.translation_y_max = 0.1;
    o.augmentation.rotation_max_deg = 10.0;
    o.augmentation.scale_min = 0.8;
    o.augmentation.scale_max = 1.25;
    o.augmentation.angle_max_deg = 20.0;
    o.augmentation.translation_max_m = 0.6;      // the nearest training view of a test view: a median 0.5 m away
    o.augmentation.subpixel_depth_ratio = 0.05;  // 2D labels on the sampled ray (docs/training.md item 23)
    o.loss_clamp_m = 0.5;
    o.workers = 1;
    o.torch_threads = 1;
    o.replicas = 2;
    o.validate_every = 500;
    o.validation_frames = 40;
    o.checkpoint_every = 500;
    return o;
  }
  throw Error("preset '" + name + "': expected 'paper' or 'cpu'");
}

void TrainOptions::check() const {
  check_that(preset == "paper" || preset == "cpu" || preset == "custom", "preset", "must be paper, cpu or custom");
  check_range("width", width, 0.05, 4.0);
  check_range("levels", levels, 1, 7);
  check_range("input_width", input_width, 16, 4096);
  check_range("input_height", input_height, 16, 4096);
  check_range("learning_rate", learning_rate, 1e-8, 1.0);
  check_range("beta1", beta1, 0.0, 0.9999);
  check_range("beta2", beta2, 0.0, 0.999999);
  check_range("eps", eps, 1e-12, 1e-2);
  check_that(schedule == "step" || schedule == "cosine", "schedule", "must be 'step' or 'cosine'");
  check_range("lr_decay", lr_decay, 0.0, 1.0);
  check_range("lr_decay_epochs", lr_decay_epochs, 1e-3, 1e9);
  check_range("lr_min_factor", lr_min_factor, 0.0, 1.0);
  check_range("warmup_steps", warmup_steps, 0, 100000000);
  check_range("batch_size", batch_size, 1, 4096);
  check_range("epochs", epochs, 1e-3, 1e9);
  check_range("max_steps", max_steps, 0, 2000000000);
  check_range("ray_angle_weight", ray_angle_weight, 0.0, 100.0);
  check_range("loss_clamp_m", loss_clamp_m, 0.0, 1000.0);
  check_that(precision == "fp32" || precision == "bf16" || precision == "auto", "precision",
             "must be fp32, bf16 or auto");
  augmentation.check();
  check_range("workers", workers, 1, 256);
  check_range("prefetch", prefetch, 1, 1024);
  check_range("torch_threads", torch_threads, 0, 1024);
  check_range("replicas", replicas, 1, 64);
  check_that(replicas <= batch_size, "replicas", "must not exceed batch_size (each replica needs a share)");
  if (batch_norm) {
    // BatchNorm in training needs more than one value per channel in every layer; the deepest layers are
    // the input's size over 2^levels, rounded up (1x1 at 64x48 with the paper's 7 levels, 2x2 with 5).
    const int64_t f = int64_t{1} << levels;
    const int64_t deepest = ((input_width + f - 1) / f) * ((input_height + f - 1) / f);
    check_that(batch_size / replicas * deepest >= 2, "batch_size",
               "with batch_norm each replica's share of the batch must hold at least 2 images at this input size "
               "(batch_size " +
                   std::to_string(batch_size) + ", replicas " + std::to_string(replicas) + ")");
  }
  check_range("log_every", log_every, 1, 100000000);
  check_range("validate_every", validate_every, 0, 100000000);
  check_range("validation_frames", validation_frames, 1, 100000);
  check_range("checkpoint_every", checkpoint_every, 1, 100000000);
  check_that(device == "cpu" || device == "cuda" || device == "auto", "device", "must be cpu, cuda or auto");
}

Json TrainOptions::to_json() const {
  return {{"preset", preset},
          {"width", width},
          {"batch_norm", batch_norm},
          {"levels", levels},
          {"input_width", input_width},
          {"input_height", input_height},
          {"learning_rate", learning_rate},
          {"beta1", beta1},
          {"beta2", beta2},
          {"eps", eps},
          {"schedule", schedule},
          {"lr_decay", lr_decay},
          {"lr_decay_epochs", lr_decay_epochs},
          {"lr_min_factor", lr_min_factor},
          {"warmup_steps", warmup_steps},
          {"batch_size", batch_size},
          {"epochs", epochs},
          {"max_steps", max_steps},
          {"ray_angle_weight", ray_angle_weight},
          {"loss_clamp_m", loss_clamp_m},
          {"precision", precision},
          {"channels_last", channels_last},
          {"augment", augment},
          {"augmentation", augmentation.to_json()},
          {"workers", workers},
          {"prefetch", prefetch},
          {"torch_threads", torch_threads},
          {"replicas", replicas},
          {"log_every", log_every},
          {"validate_every", validate_every},
          {"validation_frames", validation_frames},
          {"checkpoint_every", checkpoint_every},
          {"seed", seed},
          {"device", device}};
}

void TrainOptions::merge_json(const Json& j, const std::string& where) {
  if (!j.is_object()) fail(where, "training config must be a JSON object");
  const Json known = to_json();
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!known.contains(it.key())) fail(where, "unknown key '" + it.key() + "'");
  json_get(j, "preset", preset, where);
  json_get(j, "width", width, where);
  json_get(j, "batch_norm", batch_norm, where);
  json_get(j, "levels", levels, where);
  json_get(j, "input_width", input_width, where);
  json_get(j, "input_height", input_height, where);
  json_get(j, "learning_rate", learning_rate, where);
  json_get(j, "beta1", beta1, where);
  json_get(j, "beta2", beta2, where);
  json_get(j, "eps", eps, where);
  json_get(j, "schedule", schedule, where);
  json_get(j, "lr_decay", lr_decay, where);
  json_get(j, "lr_decay_epochs", lr_decay_epochs, where);
  json_get(j, "lr_min_factor", lr_min_factor, where);
  json_get(j, "warmup_steps", warmup_steps, where);
  json_get(j, "batch_size", batch_size, where);
  json_get(j, "epochs", epochs, where);
  json_get(j, "max_steps", max_steps, where);
  json_get(j, "ray_angle_weight", ray_angle_weight, where);
  json_get(j, "loss_clamp_m", loss_clamp_m, where);
  json_get(j, "precision", precision, where);
  json_get(j, "channels_last", channels_last, where);
  json_get(j, "augment", augment, where);
  if (j.contains("augmentation")) {
    // Over the options so far (the preset's), like every other key: a config naming one range keeps the rest.
    if (!j["augmentation"].is_object()) fail(where, "augmentation: must be a JSON object");
    Json merged = augmentation.to_json();
    merged.update(j["augmentation"]);
    augmentation = AugmentOptions::from_json(merged, where + ": augmentation");
  }
  json_get(j, "workers", workers, where);
  json_get(j, "prefetch", prefetch, where);
  json_get(j, "torch_threads", torch_threads, where);
  json_get(j, "replicas", replicas, where);
  json_get(j, "log_every", log_every, where);
  json_get(j, "validate_every", validate_every, where);
  json_get(j, "validation_frames", validation_frames, where);
  json_get(j, "checkpoint_every", checkpoint_every, where);
  json_get(j, "seed", seed, where);
  json_get(j, "device", device, where);
  try {
    check();
  } catch (const Error& e) {
    fail(where, e.what());
  }
}

int64_t TrainOptions::total_steps(int64_t frames) const {
  if (max_steps > 0) return max_steps;
  double steps_per_epoch = std::ceil(static_cast<double>(frames) / batch_size);
  return std::max<int64_t>(1, static_cast<int64_t>(std::ceil(epochs * steps_per_epoch)));
}

double TrainOptions::learning_rate_at(int64_t step, int64_t total, int64_t frames) const {
  double lr = learning_rate;
  if (schedule == "step") {
    double epoch = static_cast<double>(step) * batch_size / std::max<int64_t>(1, frames);
    lr *= std::pow(lr_decay, std::floor(epoch / lr_decay_epochs));
  } else {
    // During the warm-up the cosine has not started (t = 0), also in a run shorter than the warm-up.
    double t = step < warmup_steps    ? 0.0
               : total > warmup_steps ? static_cast<double>(step - warmup_steps) / (total - warmup_steps)
                                      : 1.0;
    t = std::clamp(t, 0.0, 1.0);
    double floor_lr = learning_rate * lr_min_factor;
    lr = floor_lr + (learning_rate - floor_lr) * 0.5 * (1.0 + std::cos(M_PI * t));
  }
  if (warmup_steps > 0 && step < warmup_steps) lr *= static_cast<double>(step + 1) / warmup_steps;
  return lr;
}

}  // namespace scr
