#include "train/training_parts.h"

#include <chrono>
#include <cmath>
#include <exception>
#include <fstream>
#include <optional>
#include <sstream>

#include "core/log.h"
#include "core/progress.h"
#include "core/text.h"
#include "net/torch_compat.h"
#include "reloc/relocalizer.h"
#include "train/checkpoint_set.h"

namespace scr::training {

std::unique_ptr<FrameStore> load_training_frames(const Scene& scene, const TrainOptions& o,
                                                 const std::function<bool()>& should_stop, const MessageFn& message) {
  const auto& ids = scene.frames(Split::kTrain);
  const int64_t budget =
      o.frame_memory_mb > 0 ? static_cast<int64_t>(o.frame_memory_mb) << 20 : default_frame_memory_bytes();
  message("loading " + std::to_string(ids.size()) + " training frames at " + std::to_string(scene.options().width) +
          "x" + std::to_string(scene.options().height));
  // Progress with an estimate of the time left, every tenth of a long load (the first run of a scene
  // registers every frame; later ones read the cache).
  const auto t0 = std::chrono::steady_clock::now();
  size_t next_tenth = 1;
  auto progress = [&](size_t done, size_t all) {
    if (all < 200 || done == 0 || done >= all || done * 10 < next_tenth * all) return;
    next_tenth = done * 10 / all + 1;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    message("loading training frames: " + std::to_string(done) + " of " + std::to_string(all) + " in " +
            format_duration(s) + ", about " + format_duration(s * (all - done) / done) + " left");
  };
  auto store = std::make_unique<FrameStore>(scene, ids, budget, should_stop, progress);
  if (store->stopped()) return store;
  if (store->size() == 0) fail(scene.dir().string(), "no usable training frames");
  const auto mb = [](int64_t bytes) { return format_fixed(bytes / double(1 << 20), "%.0f") + " MB"; };
  message(std::to_string(store->resident_frames()) + " of " + std::to_string(store->size()) +
          " training frames in memory (" + mb(store->resident_bytes()) + " of the " + mb(budget) + " budget" +
          (o.frame_memory_mb > 0 ? "" : ", the default: an eighth of this machine's memory, at most 2 GB") + "; " +
          format_fixed(store->bytes_per_frame() / double(1 << 20), "%.2f") + " MB a frame)" +
          (store->resident_frames() < store->size() ? "; the others are read from the scene and the coordinate cache "
                                                      "at each use"
                                                    : ""));
  if (store->resident_frames() < store->size() && !scene.options().use_cache)
    message("the coordinate cache is off (--no-cache): frames not in memory are registered again at each use");
  return store;
}

void prepare_model_folder(const TrainRequest& request, const MessageFn& message) {
  const fs::path& out = request.out_dir;
  std::error_code ec;
  if (!request.resume && !request.init_model.empty() && fs::equivalent(request.init_model, out, ec))
    fail(out.string(), "the init model folder is the output folder (train into another one)");
  const std::string held = held_model_file(out);
  if (!request.resume && !request.force && !held.empty())
    fail(out.string(), "holds a model (" + held +
                           "): resume its run (--resume) or replace it (--force), or train into another folder");
  const Leftovers left = remove_checkpoint_leftovers(out);
  if (!left.removed.empty())
    message("removed " + std::to_string(left.removed.size()) + " leftover(s) of ended runs in " + out.string() + " (" +
            std::to_string((left.bytes + (1 << 20) - 1) >> 20) + " MB: unfinished writes, superseded sets)");
}

void check_optimizer_state(torch::optim::Adam& adam, net::CoordNet& net, int64_t step, const fs::path& file) {
  auto shape = [](at::IntArrayRef sizes) {
    std::string text = "[";
    for (size_t i = 0; i < sizes.size(); ++i) text += (i ? ", " : "") + std::to_string(sizes[i]);
    return text + "]";
  };
  for (const auto& p : net->named_parameters()) {
    torch::optim::OptimizerParamState* state = net::compat::find_param_state(adam.state(), p.value());
    if (!state) {
      if (step == 0) continue;  // Adam makes its state at the first step
      fail(file.string(), "no optimiser state for tensor '" + p.key() + "' at step " + std::to_string(step) +
                              " (a damaged checkpoint?)");
    }
    const auto& a = static_cast<const torch::optim::AdamParamState&>(*state);
    for (const torch::Tensor& moment : {a.exp_avg(), a.exp_avg_sq()})
      if (!moment.defined() || moment.sizes() != p.value().sizes())
        fail(file.string(), "the optimiser state of tensor '" + p.key() + "' has shape " +
                                (moment.defined() ? shape(moment.sizes()) : std::string("none")) +
                                ", the network's is " + shape(p.value().sizes()) +
                                ": an optimiser state of another network (width, levels or BatchNorm)");
    if (a.step() != step)
      fail(file.string(), "the optimiser state has taken " + std::to_string(a.step()) +
                              " steps, train_state.json says step " + std::to_string(step) +
                              ": files of different checkpoints");
  }
}

RunStart start_run(const TrainRequest& request, const FrameStore& frames, const MessageFn& message) {
  const TrainOptions& o = request.options;
  const fs::path& out = request.out_dir;
  const Json options_json = o.to_json();
  RunStart start;
  auto make_adam = [&]() {
    start.adam = std::make_unique<torch::optim::Adam>(
        start.model.impl()->net->parameters(),
        torch::optim::AdamOptions(o.learning_rate).betas({o.beta1, o.beta2}).eps(o.eps));
  };
  // What there is to resume: the set checkpoint.json names, or in a folder of before checkpoint sets the
  // files beside the model.
  std::optional<CheckpointManifest> manifest;
  if (request.resume) manifest = read_checkpoint_manifest(out);  // errors name checkpoint.json
  const bool legacy = request.resume && !manifest && fs::exists(out / "train_state.json");
  start.resumed = manifest.has_value() || legacy;
  if (start.resumed) {
    fs::path set_dir = out;
    if (manifest) {
      verify_checkpoint_set(out, *manifest);  // errors name the file that is not the committed one
      set_dir = out / manifest->set;
      start.checkpoint_set = manifest->set;
    } else {
      message((out / "train_state.json").string() + ": a checkpoint of before checkpoint sets (no " +
              kCheckpointManifest + "): its files cannot be verified as one set");
    }
    const fs::path checkpoint = set_dir / "checkpoint.pt", state_file = set_dir / "train_state.json";
    const TrainState state = read_train_state(state_file);
    state.check_options(options_json, state_file.string());
    start.step = state.step;
    start.elapsed_s = state.elapsed_s;
    start.head_steps = state.head_steps;
    start.model = Model::load(set_dir, o.device);
    make_adam();
    try {
      // Onto the model's device whatever device wrote it (a checkpoint written on cuda resumes on the CPU).
      torch::load(*start.adam, checkpoint.string(), start.model.impl()->device);
    } catch (const c10::Error& e) {
      fail(checkpoint.string(), std::string("cannot read optimiser state (corrupt?): ") +
                                    std::string(e.what_without_backtrace()).substr(0, 200));
    }
    check_optimizer_state(*start.adam, start.model.impl()->net, start.step, checkpoint);
    if (manifest) link_checkpoint_set(out, *manifest);  // the folder's own files are this set's
    if (const int dropped = drop_metrics_after(out / "metrics.jsonl", start.step); dropped > 0)
      message("metrics.jsonl: dropped " + std::to_string(dropped) + " row(s) logged after step " +
              std::to_string(start.step) + ", the checkpoint's");
    message("resumed from " + (manifest ? set_dir : checkpoint).string() + " at step " + std::to_string(start.step));
    if (!request.init_model.empty()) message("init model " + request.init_model.string() + " ignored: resuming");
    // Where the weights started, kept across --resume.
    if (fs::exists(set_dir / "model.json")) start.init_record = read_model_file(set_dir / "model.json").init_model;
    return start;
  }
  if (request.resume) message("no checkpoint in " + out.string() + ": starting a new run");
  if (!request.init_model.empty()) {
    const fs::path& init = request.init_model;
    if (fs::exists(init) && fs::equivalent(init, out))
      fail(out.string(), "the init model folder is the output folder (train into another one)");
    start.model = Model::load(init, o.device);  // errors name the folder's files
    const ModelConfig& ic = start.model.config();
    const ModelConfig& m = o.model;
    if (ic.architecture != m.architecture || ic.width != m.width || ic.batch_norm != m.batch_norm ||
        ic.levels != m.levels)
      fail((init / "model.json").string(),
           "init_model has architecture " + ic.architecture + ", width " + std::to_string(ic.width) + ", batch_norm " +
               (ic.batch_norm ? "on" : "off") + ", levels " + std::to_string(ic.levels) +
               "; the options say architecture " + m.architecture + ", width " + std::to_string(m.width) +
               ", batch_norm " + (m.batch_norm ? "on" : "off") + ", levels " + std::to_string(m.levels));
    start.model.impl()->config.input_width = m.input_width;  // the network is fully convolutional
    start.model.impl()->config.input_height = m.input_height;
    start.init_record = fs::absolute(init).string();
    message("starting from " + init.string() + " (its weights, BatchNorm statistics and scene centre)");
  } else {
    ModelConfig mc = o.model;
    mc.centre = frames.mean_coordinate();
    start.model = Model::create(mc, o.device, o.seed);
  }
  make_adam();
  // A new run replaces what the folder holds (prepare_model_folder let it), so that a kill before its first
  // checkpoint leaves nothing of the old run to resume.
  if (const std::string held = held_model_file(out); !held.empty()) {
    remove_model_files(out);
    message("replacing the model in " + out.string());
  }
  std::ofstream(out / "metrics.jsonl", std::ios::trunc);  // a new run starts a new log
  return start;
}

StepRunner::StepRunner(Model::Impl& impl, const TrainOptions& o, const MessageFn& message) : impl_(impl), o_(o) {
  // One LibTorch thread per replica scales where intra-op threads do not (docs/training.md).
  const int replicas = impl.device.is_cuda() ? 1 : o.replicas;
  if (replicas != o.replicas)
    message("replicas = " + std::to_string(o.replicas) + " is a CPU setting: on " + impl.device_name +
            " one network takes the whole batch");
  for (int r = 1; r < replicas; ++r) {
    net::CoordNet c(impl.config);
    c->to(impl.device);
    net::set_channels_last(*c, impl.channels_last);
    c->train();
    copies_.push_back(c);
  }
  // Only the weights are copied: the copies run in training mode only, where BatchNorm uses its share's
  // statistics, so their running statistics are never read.
  params_ = impl.net->parameters();
  for (auto& c : copies_) copy_params_.push_back(c->parameters());
  sync_copies();
  threads_ = std::make_unique<ReplicaThreads>(static_cast<int>(copies_.size()));
}

void StepRunner::sync_copies() {
  torch::NoGradGuard no_grad;
  for (auto& cp : copy_params_)
    for (size_t i = 0; i < params_.size(); ++i) cp[i].copy_(params_[i]);
}

// With loss_clamp_m the optimised term is the soft-clamped eq. 1 and the logged one eq. 1 itself; the ray
// angle term is added when its weight is not 0. The parts' values are kept apart for the log.
torch::Tensor StepRunner::loss_of(const torch::Tensor& pred, const torch::Tensor& target, const torch::Tensor& mask,
                                  const torch::Tensor& cam_centres, const torch::Tensor& focals_px, double weight,
                                  LossParts& parts) const {
  const torch::Tensor dist = net::pixel_distances(pred, target);  // once, for both terms
  torch::Tensor loss = net::masked_mean(net::soft_clamp(dist, o_.loss_clamp_m), mask);
  if (o_.loss_clamp_m > 0) {
    torch::NoGradGuard no_grad;
    parts.euclidean_m = weight * net::masked_mean(dist, mask).item<double>();
  } else {
    parts.euclidean_m = weight * loss.item<double>();
  }
  if (o_.ray_angle_weight > 0) {
    torch::Tensor angle = net::masked_ray_angle_loss(pred, target, mask, cam_centres, focals_px);
    parts.ray_angle_px = weight * angle.item<double>();
    loss = loss + o_.ray_angle_weight * angle;
  }
  return loss * weight;
}

// bf16: autocast on the calling thread, which is thread-local state, so each replica's thread sets it for
// its own forward; the output is float32.
torch::Tensor StepRunner::forward_in_precision(net::CoordNet& m, const torch::Tensor& x) const {
  net::AutocastScope autocast(impl_.device, impl_.bf16());
  return m->forward(x);
}

// Forward and backward of the whole batch; the gradient is that of the mean over all valid pixels.
LossParts StepRunner::forward_backward(const torch::Tensor& x, const torch::Tensor& target, const torch::Tensor& mask,
                                       const torch::Tensor& cam_centres, const torch::Tensor& focals_px) {
  LossParts total;
  if (copies_.empty()) {
    loss_of(forward_in_precision(impl_.net, x), target, mask, cam_centres, focals_px, 1.0, total).backward();
    return total;
  }
  const int64_t n = static_cast<int64_t>(copies_.size()) + 1;
  // tensor_split: n shares whose sizes differ by at most one (chunk could leave a share of one image
  // or fewer shares than replicas); TrainOptions::check() bounds the smallest one.
  const auto xs = x.tensor_split(n, 0), ts = target.tensor_split(n, 0), ms = mask.tensor_split(n, 0);
  const auto cs = cam_centres.tensor_split(n, 0), fs = focals_px.tensor_split(n, 0);
  const double valid_total = std::max(1.0, mask.sum().item<double>());
  std::vector<LossParts> parts(xs.size());
  std::vector<std::exception_ptr> errors(xs.size());
  const std::function<void(size_t)> run_share = [&](size_t i) {
    try {
      net::CoordNet& m = i == 0 ? impl_.net : copies_[i - 1];
      // The model's gradients were zeroed by Adam; a copy's still hold the last step's.
      if (i > 0)
        for (auto& p : copy_params_[i - 1]) p.mutable_grad() = torch::Tensor();
      // The loss is a mean over the share's valid pixels: weigh it by the share's part.
      const double w = std::max(1.0, ms[i].sum().item<double>()) / valid_total;
      loss_of(forward_in_precision(m, xs[i]), ts[i], ms[i], cs[i], fs[i], w, parts[i]).backward();
    } catch (...) {
      errors[i] = std::current_exception();
    }
  };
  threads_->run(run_share);  // share 0 on this thread, the others on the copies' threads
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
  torch::NoGradGuard no_grad;
  for (size_t k = 1; k < xs.size(); ++k)
    for (size_t i = 0; i < params_.size(); ++i)
      if (copy_params_[k - 1][i].grad().defined()) params_[i].mutable_grad().add_(copy_params_[k - 1][i].grad());
  for (const LossParts& p : parts) {
    total.euclidean_m += p.euclidean_m;
    total.ray_angle_px += p.ray_angle_px;
  }
  return total;
}

LossParts StepRunner::step(const Batch& b, torch::optim::Adam& adam, double learning_rate, TimeSplit& split,
                           const std::function<void(double&)>& lap) {
  for (auto& group : adam.param_groups()) static_cast<torch::optim::AdamOptions&>(group.options()).lr(learning_rate);
  // To the device (on cuda asynchronous copies from the loader's pinned tensors; on the CPU no copy).
  const torch::Tensor x = net::to_model_input(impl_, b.colors);
  const torch::Tensor target = b.target.to(impl_.device, /*non_blocking=*/true);
  const torch::Tensor mask = b.mask.to(impl_.device, true);
  const torch::Tensor cam_centres = b.cam_centres.to(impl_.device, true);
  const torch::Tensor focals_px = b.focals_px.to(impl_.device, true);
  lap(split.prepare);
  std::lock_guard<std::mutex> lock(impl_.mutex);
  adam.zero_grad();
  const LossParts parts = forward_backward(x, target, mask, cam_centres, focals_px);
  lap(split.forward_backward);
  adam.step();
  lap(split.optimiser);
  sync_copies();
  lap(split.sync);
  return parts;
}

Checkpointer::Checkpointer(fs::path out_dir, Json extra, Json options, std::string current_set)
    : out_(std::move(out_dir)),
      extra_(std::move(extra)),
      options_(std::move(options)),
      current_(std::move(current_set)) {}

fs::path Checkpointer::save(const Model& model, torch::optim::Adam& adam, const Progress& progress) {
  const int64_t step = progress.step, total_steps = progress.total_steps;
  const fs::path set = new_checkpoint_set_dir(out_, step);
  CheckpointManifest committed;
  try {
    model.save(set, extra_);  // weights.pt, model.json
    std::ostringstream bytes;
    torch::save(adam, bytes);
    write_file_atomic(set / "checkpoint.pt", bytes.str());  // temporary file + rename, unique per call
    save_json_file(set / "train_state.json", {{"step", step},
                                              {"total_steps", total_steps},
                                              {"elapsed_s", progress.elapsed_s},
                                              {"head_steps", progress.head_steps},
                                              {"complete", progress.complete},
                                              {"options", options_}});
    committed = commit_checkpoint_set(out_, set, step, total_steps);  // its last act, the manifest's rename, commits
  } catch (...) {
    std::error_code ec;
    fs::remove_all(set, ec);  // not committed: checkpoint.json still names the previous set
    throw;
  }
  link_checkpoint_set(out_, committed);
  if (!current_.empty() && current_ != committed.set) {
    std::error_code ec;
    fs::remove_all(out_ / current_, ec);  // superseded; what a failure here leaves, the next run removes
  }
  current_ = committed.set;
  return set;
}

ValidationMetrics validate(const Scene& scene, const Model& model, int frames,
                           const std::function<bool()>& should_stop) {
  EvaluationOptions eval_options;
  eval_options.max_frames = frames;
  EvaluationRun r = evaluate_model(scene, model, eval_options, {}, should_stop);
  ValidationMetrics m;
  m.frames = static_cast<int>(r.frames.size());
  m.median_coord_error_m = r.median_coord_error_m;
  m.within_share = r.summary.within_share;
  m.median_rotation_deg = r.summary.median_rotation_deg;
  m.median_translation_m = r.summary.median_translation_m;
  return m;
}

std::shared_ptr<TrainSnapshot> make_snapshot(const Model& model, const Frame& source, int64_t step) {
  auto s = std::make_shared<TrainSnapshot>();
  s->step = step;
  s->frame = source.id;
  s->color = source.color;
  s->ground_truth = truth_at_stride(source, model.config().output_stride());  // where the network predicts
  s->camera = source.camera;
  s->world_from_cam = source.world_from_cam;
  s->predicted = model.predict(source.color);
  return s;
}

}  // namespace scr::training
