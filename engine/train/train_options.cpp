#include "train/train_options.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/option_fields.h"
#include "core/options.h"
#include "net/model_config.h"
#include "train/checkpoint_set.h"

namespace scr {

const std::vector<OptionField<TrainOptions>>& train_option_fields() {
  using T = TrainOptions;
  // Key, flag, (unit,) range or choices, member, help. The ranges are check()'s; the cross-field rules are in
  // check() below. "augmentation" is AugmentOptions' own list (augment_option_fields()); the network's fields
  // are ModelConfig's (model_config_fields()), lifted after the preset.
  static const std::vector<OptionField<T>> fields = [] {
    std::vector<OptionField<T>> f = {
        text_field<T>("preset", "", "paper|cpu|cpu-table1|custom", &T::preset,
                      "the preset these values started from (scr train --preset picks one)"),
    };
    for (OptionField<T>& m : lift_fields(model_config_fields(), &T::model)) f.push_back(std::move(m));
    const std::vector<OptionField<T>> rest = {
        number_field<T>("learning_rate", "lr", "", 1e-8, 1.0, &T::learning_rate, "initial learning rate (Adam)"),
        number_field<T>("beta1", "beta1", "", 0.0, 0.9999, &T::beta1, "Adam's beta1"),
        number_field<T>("beta2", "beta2", "", 0.0, 0.999999, &T::beta2, "Adam's beta2"),
        number_field<T>("eps", "eps", "", 1e-12, 1e-2, &T::eps, "Adam's epsilon"),
        text_field<T>("schedule", "schedule", "step|cosine", &T::schedule,
                      "learning-rate schedule: step (times lr_decay every lr_decay_epochs) or cosine (to "
                      "lr_min_factor, after the warm-up)"),
        number_field<T>("lr_decay", "lr-decay", "", 0.0, 1.0, &T::lr_decay, "step schedule: the factor"),
        number_field<T>("lr_decay_epochs", "lr-decay-epochs", "", 1e-3, 1e9, &T::lr_decay_epochs,
                        "step schedule: epochs between decays"),
        number_field<T>("lr_min_factor", "lr-min-factor", "", 0.0, 1.0, &T::lr_min_factor,
                        "cosine schedule: the last rate over the first"),
        int_field<T>("warmup_steps", "warmup-steps", "", 0, 100000000, &T::warmup_steps, "steps of linear warm-up"),
        int_field<T>("batch_size", "batch", "", 1, 4096, &T::batch_size,
                     "images per step (with crops: crops per step)"),
        int_field<T>(
            "crop_width", "crop-width", "px", 0, kMaxInputSide, &T::crop_width,
            "train on crop_width x crop_height windows of the augmented views (local network; multiples of its "
            "output stride; 0: whole views)"),
        int_field<T>("crop_height", "crop-height", "px", 0, kMaxInputSide, &T::crop_height, "the crops' height"),
        int_field<T>("crops_per_view", "crops-per-view", "", 1, 4096, &T::crops_per_view,
                     "crops of each augmented view (a step sees batch / crops_per_view views)"),
        number_field<T>("epochs", "epochs", "", 1e-3, 1e9, &T::epochs, "run length in epochs (when max_steps is 0)"),
        int_field<T>("max_steps", "steps", "", 0, 2000000000, &T::max_steps,
                     "run length in steps (0: epochs decide; --steps overrides epochs)"),
        number_field<T>("minutes", "minutes", "min", 0.0, 1e6, &T::minutes,
                        "run length in time: train for this many minutes, the steps fitted to the measured step rate "
                        "and the schedule to the steps (0: max_steps or epochs decide)"),
        int_field<T>("buffer_views", "buffer-views", "", 0, 10000000, &T::buffer_views,
                     "head phase (local network): augmented views whose features fill the buffer (0: no head phase)"),
        int_field<T>("head_steps", "head-steps", "", 0, 100000000, &T::head_steps,
                     "head phase: steps on the buffer (with --minutes only the provisional length)"),
        int_field<T>("head_batch", "head-batch", "", 1, 1000000, &T::head_batch, "head phase: pixels per step"),
        number_field<T>("head_learning_rate", "head-lr", "", 1e-8, 1.0, &T::head_learning_rate,
                        "head phase: Adam's rate after the warm-up"),
        number_field<T>("head_minutes", "head-minutes", "min", 0.0, 1e6, &T::head_minutes,
                        "head phase under a time budget: the last this many minutes of --minutes (buffer included)"),
        number_field<T>("ray_angle_weight", "ray-angle-weight", "", 0.0, 100.0, &T::ray_angle_weight,
                        "add this times the mean ray angle error (pixels of each sample's image) to the loss (metres "
                        "per pixel; 0 = eq. 1 only, the paper's; docs/training.md)"),
        number_field<T>("loss_clamp_m", "loss-clamp", "m", 0.0, 1000.0, &T::loss_clamp_m,
                        "soft clamp of eq. 1: a pixel's error d counts as d up to this many metres and as sqrt(M d) "
                        "beyond, so gross errors pull less (0 = eq. 1, the paper's)"),
        text_field<T>("precision", "precision", "fp32|bf16|auto", &T::precision,
                      "bf16 = autocast (bf16 convolutions, float32 weights, Adam state, loss and output layer); auto = "
                      "bf16 where the CPU reports avx512_bf16 or amx_bf16, fp32 elsewhere and on cuda"),
        bool_field<T>("channels_last", "channels-last", &T::channels_last,
                      "channels-last memory format for weights and inputs"),
        bool_field<T>("augment", "", &T::augment, "2D / 3D augmentation (scr train --no-augment turns it off)"),
        int_field<T>("workers", "workers", "", 1, 256, &T::workers, "data / augmentation threads"),
        int_field<T>("prefetch", "prefetch", "", 1, 1024, &T::prefetch, "batches prepared ahead of the optimiser"),
        int_field<T>("frame_memory_mb", "frame-memory", "MB", 0, 100000000, &T::frame_memory_mb,
                     "memory for the training frames kept resident, MB; the others are read from the scene and "
                     "the coordinate cache at each use (0: an eighth of the machine's memory, at most 2048)"),
        int_field<T>("torch_threads", "threads", "", 0, 1024, &T::torch_threads,
                     "LibTorch intra-op threads (0 = its default)"),
        int_field<T>("replicas", "replicas", "", 1, 64, &T::replicas,
                     "CPU data parallel: network copies, one thread each, sharing the batch (1 = none)"),
        int_field<T>("log_every", "log-every", "", 1, 100000000, &T::log_every, "steps between metrics-log lines"),
        int_field<T>("validate_every", "validate-every", "", 0, 100000000, &T::validate_every,
                     "steps between validations (0: only at the end)"),
        int_field<T>("validation_frames", "validation-frames", "", 1, 100000, &T::validation_frames,
                     "test frames used by validation"),
        int_field<T>("checkpoint_every", "checkpoint-every", "", 1, 100000000, &T::checkpoint_every,
                     "steps between checkpoints (also on stop and at the end)"),
        u64_field<T>("seed", "seed", 0, 18446744073709549568.0, &T::seed,  // the largest double below 2^64
                     "seed of initialisation, frame order and augmentation"),
        text_field<T>("device", "device", "cpu|cuda|auto", &T::device, "cpu | cuda | auto (cuda when available)"),
    };
    f.insert(f.end(), rest.begin(), rest.end());
    return f;
  }();
  return fields;
}

TrainOptions TrainOptions::preset_options(const std::string& name) {
  TrainOptions o;
  if (name == "paper") {
    o.preset = "paper";
    return o;  // the struct's defaults are the paper's
  }
  if (name == "cpu-table1") {
    // The cpu preset before the local network (docs/training.md items 1-39), measured on a 2-core CPU: the
    // paper's network at half width with BatchNorm and its first 4 of 7 levels (at 64x48 the deeper ones run
    // at 2x2 and 1x1 pixels and held 93 % of the weights: leaving them out trains about 3x as many steps a
    // second and fits better per second, item 33), at 64x48 (the solver still gets 40 x 40 correspondences in
    // original pixel units), bf16 where the CPU has it (precision auto), many small images per step rather
    // than few large ones, a short warm-up and a cosine decay from a high rate, two replicas of one LibTorch
    // thread each (data parallel: intra-op threads do not scale at this size), one loader thread, 2D ranges
    // and 3D rotations narrower than the paper's (they fit faster), a wider 3D translation (0.6 m against
    // 0.2 m: the test paths lie about 0.5 m from the training paths), sub-pixel 2D labels and eq. 1
    // soft-clamped at 0.5 m (gross errors pull less: 8.3 against 9.3 cm at 3900 steps, item 34). 12000 steps:
    // 7.5 minutes on a 2-core Zen 4 with bf16, 19 in fp32 on an AVX2-only one (docs/benchmarks.md).
    o.preset = "cpu-table1";
    o.model.width = 0.5;
    o.model.levels = 4;
    o.model.batch_norm = true;
    o.model.input_width = 64;
    o.model.input_height = 48;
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
  if (name == "cpu") {
    // 15 minutes on the machine it runs on (docs/training.md items 40-): the local network (output stride 8,
    // a 60-pixel receptive field: 36 % of the 168-pixel-high input) at 224x168 (item 55: 0.77 times
    // 256x192's pixels, about 1.3 times the steps in the budget; 84, 72 and 85 % on redkitchen-dev with three
    // seeds where 256x192 gave 76-79 %, 78 % on the room), BatchNorm, bf16 where the CPU has it, batch 16 on
    // one network of two LibTorch threads in channels-last memory format (item 59: 1.7 times the steps a
    // second there; 94 % with the seed that reached 72 % without), Adam 5e-3 with 100 warm-up steps and a
    // cosine decay, eq. 1 soft-clamped at 0.5 m; 2D augmentation on every sample (scale 0.67-1.5, rotation
    // +-15 deg, shift +-10 %, ACE's ranges) with colour jitter of +-20 %. No head phase: at equal time it lost
    // 11 points on redkitchen-dev and did not gain on the room (items 42-44); --buffer-views 6000 turns it on
    // for the last head_minutes (4) of the budget.
    o.preset = "cpu";
    o.model.architecture = kLocal;
    o.model.width = 1.0;
    o.model.batch_norm = true;
    o.model.input_width = 224;
    o.model.input_height = 168;
    o.learning_rate = 5e-3;
    o.schedule = "cosine";
    o.warmup_steps = 100;
    o.batch_size = 16;
    o.max_steps = 0;
    o.epochs = 100;  // the provisional length of the first steps only: the budget decides
    o.minutes = 15;
    o.buffer_views = 0;  // no head phase (the four below apply where --buffer-views turns it on)
    o.head_minutes = 4;
    o.head_steps = 12000;  // provisional, as the epochs
    o.head_batch = 8192;
    o.head_learning_rate = 3e-3;
    o.augmentation.p_2d = 1.0;
    o.augmentation.p_3d = 0.0;
    o.augmentation.p_original = 0.0;
    o.augmentation.translation_x_max = 0.1;
    o.augmentation.translation_y_max = 0.1;
    o.augmentation.rotation_max_deg = 15.0;
    o.augmentation.scale_min = 1.0 / 1.5;
    o.augmentation.scale_max = 1.5;
    o.augmentation.brightness_max = 0.2;
    o.augmentation.contrast_max = 0.2;
    o.augmentation.saturation_max = 0.2;
    o.augmentation.subpixel_depth_ratio = 0.05;
    o.loss_clamp_m = 0.5;
    o.workers = 1;
    o.torch_threads = 2;
    o.replicas = 1;
    o.channels_last = true;  // item 59: 1.7 times the steps a second of the default layout on the Zen 4 VM
    o.validate_every = 500;
    o.validation_frames = 40;
    o.checkpoint_every = 500;
    return o;
  }
  throw Error("preset '" + name + "': expected 'paper', 'cpu' or 'cpu-table1'");
}

void TrainOptions::check() const {
  fields_check(train_option_fields(), *this);  // each field's range or choices
  augmentation.check();
  model.check();  // the network's own rules: the input a multiple of its stride, at most kMaxInputPixels
  const int stride = model.output_stride();
  const std::string& architecture = model.architecture;
  const int input_width = model.input_width, input_height = model.input_height, levels = model.levels;
  if (crop_width > 0 || crop_height > 0) {
    check_that(crop_width > 0 && crop_height > 0, "crop_width x crop_height", "must be both 0 or both positive");
    check_that(architecture == kLocal, "crop_width", "crops need the local network (architecture local)");
    check_that(crop_width % stride == 0 && crop_height % stride == 0, "crop_width x crop_height",
               "must be multiples of " + std::to_string(stride) + " (the output stride)");
    check_that(crop_width <= input_width && crop_height <= input_height, "crop_width x crop_height",
               "must lie inside the input (" + std::to_string(input_width) + "x" + std::to_string(input_height) + ")");
    check_that(batch_size % crops_per_view == 0, "batch_size", "must be a multiple of crops_per_view with crops");
    check_that(ray_angle_weight == 0, "ray_angle_weight",
               "must be 0 with crops (the ray angle term needs whole views)");
    check_that(buffer_views == 0, "buffer_views", "a head phase takes whole views (crop_width 0)");
  } else {
    check_that(crops_per_view == 1, "crops_per_view", "must be 1 without crops (crop_width 0)");
  }
  if (buffer_views > 0) {
    check_that(architecture == kLocal, "buffer_views", "a head phase needs the local network (architecture local)");
    check_that(minutes > 0 ? head_minutes > 0 && head_minutes < minutes : head_steps > 0,
               minutes > 0 ? "head_minutes" : "head_steps",
               minutes > 0 ? "must be above 0 and below minutes for a head phase under a time budget"
                           : "must be above 0 for a head phase (buffer_views > 0)");
  }
  check_that(replicas <= batch_size, "replicas", "must not exceed batch_size (each replica needs a share)");
  if (model.batch_norm && architecture != kLocal) {
    // BatchNorm in training needs more than one value per channel in every layer; the deepest layers are
    // the input's size over 2^levels, rounded up (1x1 at 64x48 with the paper's 7 levels, 2x2 with 5).
    const int64_t f = int64_t{1} << levels;
    const int64_t deepest = ((input_width + f - 1) / f) * ((input_height + f - 1) / f);
    check_that(batch_size / replicas * deepest >= 2, "batch_size",
               "with batch_norm each replica's share of the batch must hold at least 2 images at this input size "
               "(batch_size " +
                   std::to_string(batch_size) + ", replicas " + std::to_string(replicas) + ")");
  }
}

Json TrainOptions::to_json() const {
  Json j = fields_to_json(train_option_fields(), *this);
  j["augmentation"] = augmentation.to_json();
  return j;
}

void TrainOptions::merge_json(const Json& j, const std::string& where) {
  if (!j.is_object()) fail(where, "training config must be a JSON object");
  TrainOptions o = *this;  // all or nothing: a bad key leaves these options as they were
  fields_merge_json(train_option_fields(), j, o, where, {"augmentation"});
  // A run length in steps or epochs is more specific than the time budget of what it is merged over (the
  // cpu preset's 15 minutes): without a "minutes" of its own, it turns the budget off.
  if ((j.contains("max_steps") || j.contains("epochs")) && !j.contains("minutes")) o.minutes = 0;
  if (j.contains("augmentation") && !j["augmentation"].is_null()) {
    // Over the options so far (the preset's), like every other key: a config naming one range keeps the rest.
    if (!j["augmentation"].is_object()) fail(where, "augmentation: must be a JSON object");
    Json merged = o.augmentation.to_json();
    merged.update(j["augmentation"]);
    o.augmentation = AugmentOptions::from_json(merged, where + ": augmentation");
  }
  try {
    o.check();
  } catch (const Error& e) {
    fail(where, e.what());
  }
  *this = o;
}

int64_t TrainOptions::total_steps(int64_t frames) const {
  if (max_steps > 0) return max_steps;
  double steps_per_epoch = std::ceil(static_cast<double>(frames) / views_per_step());
  return std::max<int64_t>(1, static_cast<int64_t>(std::ceil(epochs * steps_per_epoch)));
}

double TrainOptions::head_learning_rate_at(int64_t step, int64_t total) const {
  const int64_t warmup = std::min<int64_t>(kHeadWarmupSteps, std::max<int64_t>(1, total / 10));
  if (step < warmup) return head_learning_rate * static_cast<double>(step + 1) / warmup;
  const double t = total > warmup ? std::clamp(static_cast<double>(step - warmup) / (total - warmup), 0.0, 1.0) : 1.0;
  const double floor_lr = head_learning_rate * lr_min_factor;
  return floor_lr + (head_learning_rate - floor_lr) * 0.5 * (1.0 + std::cos(M_PI * t));
}

double TrainOptions::learning_rate_at(int64_t step, int64_t total, int64_t frames) const {
  double lr = learning_rate;
  if (schedule == "step") {
    double epoch = static_cast<double>(step) * views_per_step() / std::max<int64_t>(1, frames);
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

std::optional<TrainOptions> recorded_train_options(const fs::path& model_dir) {
  fs::path state_file;
  if (const std::optional<training::CheckpointManifest> m = training::read_checkpoint_manifest(model_dir))
    state_file = model_dir / m->set / "train_state.json";
  else if (fs::exists(model_dir / "train_state.json"))
    state_file = model_dir / "train_state.json";
  else
    return std::nullopt;
  const training::TrainState state = training::read_train_state(state_file);
  TrainOptions o;
  o.merge_json(state.options, state_file.string() + ": options");  // every key the run recorded
  return o;
}

}  // namespace scr
