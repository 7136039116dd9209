// Training options: every knob with its default beside it, JSON load/save (the config used is saved with
// the model), and the two presets: `paper` (the paper's schedule) and `cpu` (a recipe that trains usefully
// on a 2-core machine in minutes; docs/training.md says how it was found).
#pragma once

#include <optional>
#include <string>

#include "augment/augment.h"
#include "core/json_io.h"
#include "core/option_fields.h"
#include "net/model_config.h"

namespace scr {

struct TrainOptions {
  std::string preset = "cpu";  // the preset these values started from ("paper" | "cpu" | "cpu-table1")
  // The network to train (net/model_config.h): its architecture, width, BatchNorm, levels and input size, with
  // the paper's defaults (Table 1 at 640x480). Its keys are this struct's own in the config and model.json's
  // "train" (model_config_fields(), lifted); its centre is not an option (the training frames' mean sets it).
  ModelConfig model;
  // Adam.
  double learning_rate = 1e-4;  // initial learning rate; paper 1e-4
  double beta1 = 0.9;
  double beta2 = 0.999;
  double eps = 1e-8;
  // Schedule: "step" multiplies the rate by lr_decay every lr_decay_epochs epochs (paper: 0.5 every 200);
  // "cosine" decays it from learning_rate to learning_rate * lr_min_factor over the run, after
  // warmup_steps of linear warm-up.
  std::string schedule = "step";
  double lr_decay = 0.5;
  double lr_decay_epochs = 200;
  double lr_min_factor = 0.02;
  int warmup_steps = 0;
  int batch_size = 16;  // paper 16; with crops (below) the crops per step
  // More views per step at the same pixels (not in the paper; the local network only): each sample is a
  // crop_width x crop_height window of an augmented view at the input size, at a random place on the output
  // grid (both sides multiples of the output stride, inside the input), crops_per_view windows of each view.
  // A step then sees batch_size / crops_per_view views. 0 x 0: whole views (the paper's).
  int crop_width = 0;
  int crop_height = 0;
  int crops_per_view = 1;
  double epochs = 800;  // run length; an epoch is one pass over the training frames; paper 800
  int max_steps = 0;    // if > 0, the run length in steps instead of epochs
  // If > 0, the run length in time: this many minutes of training (steps, validations, checkpoints; not the
  // loading before), the steps following from the step rate measured as the run goes (train/time_budget.h),
  // the schedule fitted to them; max_steps and epochs then only set the provisional length of the first steps.
  // A config or flag that gives max_steps or epochs without minutes turns it off (merge_json).
  double minutes = 0;
  // The head phase (local network only; not in the paper, after ACE, Brachmann et al., CVPR 2023): after the
  // steps above, the encoder is frozen, its features of buffer_views augmented views fill a buffer (every
  // valid output pixel), and the head alone is trained on random pixels of it: head_steps steps of
  // head_batch pixels each, Adam from head_learning_rate with a linear warm-up (kHeadWarmupSteps) and a cosine
  // decay to lr_min_factor. Each step sees pixels of thousands of views where a step of the whole network
  // sees batch_size. With a time budget the phase takes the last head_minutes of `minutes` (buffer included)
  // and head_steps only sets its provisional length. 0 views: no head phase.
  int buffer_views = 0;
  int head_steps = 0;
  int head_batch = 8192;
  double head_learning_rate = 3e-3;
  double head_minutes = 0;
  // Loss: the paper's eq. 1 (mean Euclidean distance, metres) plus ray_angle_weight times the mean ray
  // angle error in pixels of the sample's image (net::masked_ray_angle_loss, sample_ray_camera: about the
  // reprojection error under the sample's true pose; blind to errors along the viewing ray, as the solver is).
  // Metres per pixel; 0 = eq. 1 alone (paper).
  double ray_angle_weight = 0.0;
  // Soft clamp of eq. 1 (net::masked_soft_clamped_loss): a pixel's distance d counts as d up to this many
  // metres and as sqrt(clamp * d) beyond, so gross errors pull less. 0 = eq. 1 (paper). The log's `loss`
  // stays eq. 1 whatever it is.
  double loss_clamp_m = 0.0;
  // Arithmetic of forward and backward: "fp32", "bf16" (autocast: bf16 convolutions, float32 master
  // weights, Adam state, loss and output layer) or "auto" (bf16 where the CPU reports bf16 support,
  // fp32 elsewhere and on cuda; resolve_precision in net/model.h). The resolved one is printed and saved
  // in model.json ("precision").
  std::string precision = "auto";
  bool channels_last = false;  // weights and inputs in channels-last memory format (same values). On in
                               // the cpu preset (its local network: 1.7 times the steps a second on the
                               // 2-core Zen 4, docs/training.md item 59); off in cpu-table1 (at 64x48 it
                               // measured slower in fp32 and no faster in bf16, item 33); cuDNN's bf16
                               // kernels prefer it
  // Data.
  bool augment = true;          // false: the paper's "noaug" ablation
  AugmentOptions augmentation;  // ranges and mix (paper defaults)
  int workers = 2;              // data-loading / augmentation threads
  int prefetch = 4;             // batches prepared ahead of the optimiser
  // Memory for the training frames kept resident (compact: the colour plus 3 bytes a pixel of coordinates,
  // 1.84 MB a frame at 640x480); the others are read from the scene and the coordinate cache at each use
  // (data/frame_store.h). It changes memory and speed, never a result. 0 = an eighth of the machine's
  // memory, at most 2048 MB.
  int frame_memory_mb = 0;
  int torch_threads = 0;  // LibTorch intra-op threads; 0 = its default
  int replicas = 1;       // data parallel on the CPU: this many copies of the network, each on its
                          // own thread with its share of the batch, gradients summed into one
                          // Adam step (1 = none; BatchNorm statistics are per share;
                          // ignored on cuda)
  // Monitoring and safety.
  int log_every = 20;           // steps between metrics-log lines
  int validate_every = 500;     // steps between validations (also one at the end); 0 = only at the end
  int validation_frames = 20;   // test frames (evenly spaced) used by validation
  int checkpoint_every = 500;   // steps between checkpoints (also on stop and at the end)
  uint64_t seed = 1;            // initialisation, frame order and augmentation all follow from it
  std::string device = "auto";  // cpu | cuda | auto (cuda when available)

  void check() const;  // throws scr::Error naming the field
  bool crops() const { return crop_width > 0; }
  // The training views a step sees: batch_size, or batch_size / crops_per_view with crops.
  int views_per_step() const { return crops() ? batch_size / crops_per_view : batch_size; }
  Json to_json() const;
  // Missing keys keep their current values (so a file can override a preset); unknown keys are errors.
  void merge_json(const Json& json, const std::string& where);
  static TrainOptions preset_options(const std::string& name);  // "paper" | "cpu" | "cpu-table1"; throws otherwise
  // Steps of the whole run for a training set of `frames` frames.
  int64_t total_steps(int64_t frames) const;
  // Learning rate at `step` of a run of `total` steps.
  double learning_rate_at(int64_t step, int64_t total, int64_t frames) const;
  // The head phase's rate at its step `step` of `total`: warm-up over kHeadWarmupSteps (or a tenth of a
  // shorter phase), then a cosine from head_learning_rate to head_learning_rate * lr_min_factor.
  double head_learning_rate_at(int64_t step, int64_t total) const;
  bool head_phase() const { return buffer_views > 0; }
  static constexpr int kHeadWarmupSteps = 200;
};

// Every field but "augmentation" (AugmentOptions has its own list), the network's (model_config_fields())
// among them: config key, scr train's flag, range, help. to_json, merge_json, check(), scr train's flags, scr-studio's
// --train-set and the Studio's training tab are made from it.
const std::vector<OptionField<TrainOptions>>& train_option_fields();

// The options of the run whose checkpoint `model_dir` holds: its committed set's train_state.json
// (train/checkpoint_set.h), or the folder's own in a folder of before checkpoint sets. What a resume continues,
// so that `scr train --out DIR --resume` keeps the run's length (steps or budget) and schedule instead of the
// preset's; the CLI's flags and --config then override single options, the Studio resumes them as they are.
// nullopt where the folder holds no checkpoint. Errors name the file (a set that does not verify is the
// resume's own error, later).
std::optional<TrainOptions> recorded_train_options(const fs::path& model_dir);

}  // namespace scr
