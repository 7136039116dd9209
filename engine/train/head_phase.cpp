// The head phase of a local network's training (TrainOptions::head_phase; train/training_parts.h): a buffer of
// frozen encoder features of many augmented views, and the head trained on random pixels of it.
#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "train/training_parts.h"

namespace scr::training {

FeatureBuffer fill_feature_buffer(Model::Impl& impl, BatchLoader& loader, int views, int batch_size,
                                  const std::function<bool()>& should_stop) {
  FeatureBuffer buffer;
  std::vector<torch::Tensor> features, targets;
  std::lock_guard<std::mutex> lock(impl.mutex);
  torch::NoGradGuard no_grad;
  impl.net->eval();  // BatchNorm's running statistics, as at inference
  for (int done = 0; done < views; done += batch_size) {
    if (should_stop()) break;
    const Batch b = loader.take();
    const int64_t n = std::min<int64_t>(batch_size, views - done);
    torch::Tensor f;
    {
      net::AutocastScope autocast(impl.device, impl.bf16());
      f = impl.net->encode(net::to_model_input(impl, b.colors.narrow(0, 0, n)));
    }
    // B x C x h x w -> pixels x C, and the targets alike; only the valid ones.
    const int64_t c = f.size(1);
    f = f.permute({0, 2, 3, 1}).reshape({-1, c});
    if (impl.bf16()) f = f.to(torch::kBFloat16);  // what the head's bf16 layers read anyway: half the memory
    const torch::Tensor t = b.target.narrow(0, 0, n).to(impl.device).permute({0, 2, 3, 1}).reshape({-1, 3});
    const torch::Tensor valid = b.mask.narrow(0, 0, n).to(impl.device).reshape({-1}) > 0.5;
    features.push_back(f.index({valid}).contiguous());
    targets.push_back(t.index({valid}).contiguous());
  }
  impl.net->train();
  if (features.empty()) return buffer;
  buffer.features = torch::cat(features);
  buffer.targets = torch::cat(targets);
  buffer.views = std::min(views, static_cast<int>(features.size()) * batch_size);
  return buffer;
}

HeadStepRunner::HeadStepRunner(Model::Impl& impl, const TrainOptions& o) : impl_(impl), o_(o) {
  params_ = impl.net->head_parameters();
  adam_ = std::make_unique<torch::optim::Adam>(
      params_, torch::optim::AdamOptions(o.head_learning_rate).betas({o.beta1, o.beta2}).eps(o.eps));
}

double HeadStepRunner::step(const FeatureBuffer& buffer, Rng& rng, double learning_rate) {
  for (auto& group : adam_->param_groups()) static_cast<torch::optim::AdamOptions&>(group.options()).lr(learning_rate);
  const int64_t n = buffer.size();
  if (n == 0) fail("head phase", "the feature buffer is empty (no valid pixel in its views)");
  std::vector<int64_t> picks(static_cast<size_t>(o_.head_batch));
  for (int64_t& i : picks) i = static_cast<int64_t>(rng.below(static_cast<uint64_t>(n)));
  const torch::Tensor index = torch::tensor(picks, torch::kLong).to(impl_.device);
  const torch::Tensor f = buffer.features.index_select(0, index);
  const torch::Tensor t = buffer.targets.index_select(0, index);
  std::lock_guard<std::mutex> lock(impl_.mutex);
  adam_->zero_grad();
  torch::Tensor pred;
  {
    net::AutocastScope autocast(impl_.device, impl_.bf16());
    pred = impl_.net->head(f);
  }
  const torch::Tensor dist = net::pixel_distances(pred, t);  // N x 1 (pixels as the batch)
  net::soft_clamp(dist, o_.loss_clamp_m).mean().backward();
  adam_->step();
  return dist.mean().item<double>();
}

}  // namespace scr::training
