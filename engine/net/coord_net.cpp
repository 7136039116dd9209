#include "net/coord_net.h"

#include <ATen/autocast_mode.h>
#include <c10/core/impl/LocalDispatchKeySet.h>

#include "net/torch_compat.h"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <utility>

namespace scr::net {
namespace {

int scaled(int channels, double width) { return std::max(4, static_cast<int>(std::lround(channels * width))); }

torch::nn::Conv2d conv(int in, int out, int kernel, int stride) {
  return torch::nn::Conv2d(torch::nn::Conv2dOptions(in, out, kernel).stride(stride).padding(kernel / 2));
}

}  // namespace

std::vector<int> CoordNetImpl::encoder_channels(double width) {
  std::vector<int> c;
  for (int x : {32, 64, 128, 256, 512, 512, 512}) c.push_back(scaled(x, width));
  return c;
}

std::vector<int> CoordNetImpl::decoder_channels(double width) {
  std::vector<int> c;
  for (int x : {512, 512, 256, 128, 64, 32, 16}) c.push_back(scaled(x, width));
  return c;  // upconv6 .. upconv0
}

CoordNetImpl::CoordNetImpl(double width, bool batch_norm, int levels) { build_table1(width, batch_norm, levels); }

void CoordNetImpl::build_table1(double width, bool batch_norm, int levels) {
  TORCH_CHECK(levels >= 1 && levels <= 7, "CoordNet: levels must be in [1, 7]");
  const std::vector<int> enc = encoder_channels(width), dec = decoder_channels(width);
  const int kernels[7] = {7, 5, 3, 3, 3, 3, 3};
  int in = 3;
  for (int i = 0; i < levels; ++i) {
    conv_a_.push_back(register_module("conv" + std::to_string(i + 1) + "a", conv(in, enc[i], kernels[i], 2)));
    conv_b_.push_back(register_module("conv" + std::to_string(i + 1) + "b", conv(enc[i], enc[i], kernels[i], 1)));
    if (batch_norm) {
      bn_a_.push_back(register_module("bn" + std::to_string(i + 1) + "a", torch::nn::BatchNorm2d(enc[i])));
      bn_b_.push_back(register_module("bn" + std::to_string(i + 1) + "b", torch::nn::BatchNorm2d(enc[i])));
    }
    in = enc[i];
  }
  // Decoder level k = levels-1..0 (index j = levels-1 - k): upconv{k} doubles the resolution to that of
  // conv{k}b; its channels are Table 1's for that level (dec[6 - k]).
  for (int k = levels - 1; k >= 0; --k) {
    const int c = dec[6 - k];
    upconv_.push_back(
        register_module("upconv" + std::to_string(k),
                        torch::nn::ConvTranspose2d(
                            torch::nn::ConvTranspose2dOptions(in, c, 3).stride(2).padding(1).output_padding(1))));
    int skip = k >= 1 ? enc[k - 1] : 0;
    iconv_.push_back(register_module("iconv" + std::to_string(k), conv(c + skip, c, 3, 1)));
    if (batch_norm) {
      bn_up_.push_back(register_module("bn_up" + std::to_string(k), torch::nn::BatchNorm2d(c)));
      bn_i_.push_back(register_module("bn_i" + std::to_string(k), torch::nn::BatchNorm2d(c)));
    }
    in = c;
  }
  coord_pred_ = register_module("coord_pred", conv(in, 3, 3, 1));
}

CoordNetImpl::CoordNetImpl(const ModelConfig& config) {
  if (config.architecture != kLocal) {
    build_table1(config.width, config.batch_norm, config.levels);
    return;
  }
  local_ = true;
  const double w = config.width;
  const int c1 = scaled(64, w), c2 = scaled(128, w), h = scaled(256, w);
  // name, in, out, stride: conv1 and conv2 at 1/4 of the input, conv3 to 1/8, the residual block there.
  const std::tuple<const char*, int, int, int> layers[] = {
      {"conv1", 48, c1, 1}, {"conv2", c1, c1, 1}, {"conv3", c1, c2, 2}, {"res1a", c2, c2, 1}, {"res1b", c2, c2, 1}};
  for (const auto& [name, in, out, stride] : layers) {
    local_conv_.push_back(register_module(name, conv(in, out, 3, stride)));
    if (config.batch_norm) local_bn_.push_back(register_module(std::string("bn_") + name, torch::nn::BatchNorm2d(out)));
  }
  local_head_.push_back(register_module("head1", conv(c2, h, 1, 1)));
  local_head_.push_back(register_module("head2", conv(h, h, 1, 1)));
  coord_pred_ = register_module("coord_pred", conv(h, 3, 1, 1));
}

torch::Tensor CoordNetImpl::encode(const torch::Tensor& x) {
  TORCH_CHECK(local_, "CoordNet::encode: the local network only");
  TORCH_CHECK(x.size(2) % 8 == 0 && x.size(3) % 8 == 0, "CoordNet (local): the input's sides must be multiples of 8");
  const bool bn = !local_bn_.empty();
  auto layer = [&](size_t i, const torch::Tensor& in) {
    torch::Tensor y = local_conv_[i]->forward(in);
    return bn ? local_bn_[i]->forward(y) : y;
  };
  torch::Tensor y = torch::pixel_unshuffle(x, 4);  // B x 48 x H/4 x W/4: each 4 x 4 block's pixels as channels
  for (size_t i = 0; i < 3; ++i) y = torch::relu(layer(i, y));
  return torch::relu(y + layer(4, torch::relu(layer(3, y))));  // the residual block
}

torch::Tensor CoordNetImpl::forward_local(const torch::Tensor& x) {
  torch::Tensor y = encode(x);
  for (auto& h : local_head_) y = torch::relu(h->forward(y));
  c10::impl::ExcludeDispatchKeyGuard no_autocast(c10::autocast_dispatch_keyset);
  return coord_pred_->forward(y.to(torch::kFloat32));
}

torch::Tensor CoordNetImpl::head(const torch::Tensor& features) {
  TORCH_CHECK(local_, "CoordNet::head: the local network only");
  // A 1x1 convolution on pixels is a linear layer with the convolution's weights.
  auto linear = [](const torch::nn::Conv2d& c, const torch::Tensor& f) {
    return torch::linear(f, c->weight.flatten(1), c->bias);
  };
  torch::Tensor y = features;
  for (auto& h : local_head_) y = torch::relu(linear(h, y));
  c10::impl::ExcludeDispatchKeyGuard no_autocast(c10::autocast_dispatch_keyset);
  return linear(coord_pred_, y.to(torch::kFloat32));
}

int CoordNetImpl::feature_channels() const {
  TORCH_CHECK(local_, "CoordNet::feature_channels: the local network only");
  return static_cast<int>(local_head_[0]->weight.size(1));
}

std::vector<torch::Tensor> CoordNetImpl::head_parameters() const {
  std::vector<torch::Tensor> p;
  for (const auto& h : local_head_) p.insert(p.end(), {h->weight, h->bias});
  p.insert(p.end(), {coord_pred_->weight, coord_pred_->bias});
  return p;
}

int CoordNetImpl::receptive_field_px() const {
  // A layer of kernel k on a grid j input pixels apart adds (k - 1) j; a stride doubles j.
  int rf = 1, j = 1;
  if (local_) {
    rf = j = 4;  // a 4 x 4 block
    for (const auto& c : local_conv_) {
      rf += (c->options.kernel_size()->at(0) - 1) * j;
      j *= c->options.stride()->at(0);
    }
    return rf;  // the head is 1x1
  }
  for (size_t i = 0; i < conv_a_.size(); ++i) {
    rf += (conv_a_[i]->options.kernel_size()->at(0) - 1) * j;
    j *= 2;
    rf += (conv_b_[i]->options.kernel_size()->at(0) - 1) * j;
  }
  // Back up the decoder: a 3x3 transposed convolution of stride 2 reads at most 2 neighbouring inputs, then
  // its iconv (3x3) at the finer grid; coord_pred (3x3) at the input's.
  for (size_t k = 0; k < upconv_.size(); ++k) {
    rf += j;
    j /= 2;
    rf += 2 * j;
  }
  return rf + 2;
}

torch::Tensor CoordNetImpl::forward(const torch::Tensor& x) {
  if (local_) return forward_local(x);
  // Stride-2 convolutions round sizes up; each upconv output is cropped to its shortcut's size (and the last
  // to the input's), so any input size works without padding (480 rows: 240, 120, 60, 30, 15, 8, 4).
  auto crop_to = [](const torch::Tensor& t, int64_t h, int64_t w) {
    return (t.size(2) == h && t.size(3) == w) ? t : t.narrow(2, 0, h).narrow(3, 0, w);
  };
  const bool bn = !bn_a_.empty();
  std::vector<torch::Tensor> skips;
  torch::Tensor y = x;
  for (size_t i = 0; i < conv_a_.size(); ++i) {
    if (y.size(2) > 1 && y.size(3) > 1) {
      y = conv_a_[i]->forward(y);
    } else {
      // oneDNN 2.6 (Debian's LibTorch 1.13) computes the bf16 weight gradient of a stride-2 convolution
      // whose input is one pixel wide wrongly (up to 1e35 or NaN, AMX and AVX-512 kernels alike; measured,
      // docs/training.md item 33; one pixel high measured right, kept out too): such a layer (conv7a at
      // 64x48) runs in float32. Without autocast the guard and the cast change nothing.
      c10::impl::ExcludeDispatchKeyGuard no_autocast(c10::autocast_dispatch_keyset);
      y = conv_a_[i]->forward(y.to(torch::kFloat32));
    }
    y = torch::elu(bn ? bn_a_[i]->forward(y) : y);
    y = conv_b_[i]->forward(y);
    y = torch::elu(bn ? bn_b_[i]->forward(y) : y);
    skips.push_back(y);
  }
  const int n = static_cast<int>(upconv_.size());
  for (int j = 0; j < n; ++j) {
    int k = n - 1 - j;
    y = upconv_[j]->forward(y);
    y = k >= 1 ? crop_to(y, skips[k - 1].size(2), skips[k - 1].size(3)) : crop_to(y, x.size(2), x.size(3));
    y = torch::elu(bn ? bn_up_[j]->forward(y) : y);
    if (k >= 1) y = torch::cat({y, skips[k - 1]}, 1);
    y = iconv_[j]->forward(y);
    y = torch::elu(bn ? bn_i_[j]->forward(y) : y);
  }
  // The output layer in float32 whatever the autocast state (see the class comment).
  c10::impl::ExcludeDispatchKeyGuard no_autocast(c10::autocast_dispatch_keyset);
  return coord_pred_->forward(y.to(torch::kFloat32));
}

int64_t CoordNetImpl::forward_macs(int64_t height, int64_t width) const {
  if (local_) {
    const int64_t quarter = (height / 4) * (width / 4), eighth = (height / 8) * (width / 8);
    int64_t macs = (local_conv_[0]->weight.numel() + local_conv_[1]->weight.numel()) * quarter;
    for (size_t i = 2; i < local_conv_.size(); ++i) macs += local_conv_[i]->weight.numel() * eighth;
    for (const auto& h : local_head_) macs += h->weight.numel() * eighth;
    return macs + coord_pred_->weight.numel() * eighth;
  }
  // A stride-2 convolution with an odd kernel k and padding k / 2 gives ceil(n / 2) (as forward's comment says).
  auto half = [](int64_t n) { return (n + 1) / 2; };
  std::vector<std::pair<int64_t, int64_t>> level_size;  // conv{i}b's output, i = 1..levels
  int64_t macs = 0, h = height, w = width;
  for (size_t i = 0; i < conv_a_.size(); ++i) {
    h = half(h), w = half(w);
    macs += (conv_a_[i]->weight.numel() + conv_b_[i]->weight.numel()) * h * w;
    level_size.emplace_back(h, w);
  }
  const int n = static_cast<int>(upconv_.size());
  for (int j = 0; j < n; ++j) {
    const int k = n - 1 - j;
    macs += upconv_[j]->weight.numel() * h * w;  // its input: the level below
    std::tie(h, w) = k >= 1 ? level_size[k - 1] : std::make_pair(height, width);
    macs += iconv_[j]->weight.numel() * h * w;
  }
  return macs + coord_pred_->weight.numel() * height * width;
}

AutocastScope::AutocastScope(const torch::Device& device, bool enabled) : enabled_(enabled), cuda_(device.is_cuda()) {
  if (!enabled_) return;
  was_enabled_ = compat::autocast_enabled(cuda_);
  was_dtype_ = compat::autocast_dtype(cuda_);
  compat::set_autocast_dtype(cuda_, at::kBFloat16);
  compat::set_autocast_enabled(cuda_, true);
  at::autocast::increment_nesting();
}

AutocastScope::~AutocastScope() {
  if (!enabled_) return;
  // The cast weights are cached while autocast is on; the outermost scope frees them (the next step's
  // weights differ).
  if (at::autocast::decrement_nesting() == 0) at::autocast::clear_cache();
  compat::set_autocast_enabled(cuda_, was_enabled_);
  compat::set_autocast_dtype(cuda_, was_dtype_);
}

void set_channels_last(torch::nn::Module& module, bool channels_last) {
  torch::NoGradGuard no_grad;
  const auto format = channels_last ? torch::MemoryFormat::ChannelsLast : torch::MemoryFormat::Contiguous;
  for (auto& p : module.parameters())
    if (p.dim() == 4) p.set_data(p.contiguous(format));
}

PatchNetImpl::PatchNetImpl() {
  torch::nn::Sequential f;
  int in = 3;
  const int blocks[4][3] = {{64, 64, 0}, {128, 128, 0}, {256, 256, 256}, {512, 512, 512}};
  for (int b = 0; b < 4; ++b) {
    for (int c : blocks[b]) {
      if (!c) continue;
      f->push_back(torch::nn::Conv2d(torch::nn::Conv2dOptions(in, c, 3).padding(1)));
      f->push_back(torch::nn::ELU());
      in = c;
    }
    if (b < 3) f->push_back(torch::nn::MaxPool2d(torch::nn::MaxPool2dOptions(2)));  // 42 -> 21 -> 10 -> 5
  }
  features_ = register_module("features", f);
  head_ = register_module(
      "head", torch::nn::Sequential(torch::nn::Flatten(), torch::nn::Linear(512 * 5 * 5, 4096), torch::nn::ELU(),
                                    torch::nn::Linear(4096, 4096), torch::nn::ELU(), torch::nn::Linear(4096, 3)));
}

torch::Tensor PatchNetImpl::forward(const torch::Tensor& patches) {
  return head_->forward(features_->forward(patches));
}

torch::Tensor pixel_distances(const torch::Tensor& pred, const torch::Tensor& target) {
  // sqrt with a small epsilon: the gradient of ||.|| at 0 is undefined.
  return torch::sqrt((pred - target).pow(2).sum(1, /*keepdim=*/true) + 1e-8);
}

torch::Tensor soft_clamp(const torch::Tensor& dist, double clamp_m) {
  if (clamp_m <= 0) return dist;
  // sqrt(c d) >= d exactly where d <= c: the minimum is d below the clamp and sqrt(c d) above it.
  return torch::minimum(dist, torch::sqrt(dist * clamp_m));
}

torch::Tensor masked_mean(const torch::Tensor& per_pixel, const torch::Tensor& mask) {
  return (per_pixel * mask).sum() / mask.sum().clamp_min(1.0);
}

torch::Tensor masked_euclidean_loss(const torch::Tensor& pred, const torch::Tensor& target, const torch::Tensor& mask) {
  return masked_mean(pixel_distances(pred, target), mask);
}

torch::Tensor masked_soft_clamped_loss(const torch::Tensor& pred, const torch::Tensor& target,
                                       const torch::Tensor& mask, double clamp_m) {
  return masked_mean(soft_clamp(pixel_distances(pred, target), clamp_m), mask);
}

torch::Tensor masked_ray_angle_loss(const torch::Tensor& pred, const torch::Tensor& target, const torch::Tensor& mask,
                                    const torch::Tensor& cam_centres, const torch::Tensor& focal_px) {
  const torch::Tensor c = cam_centres.view({-1, 3, 1, 1});
  // Unit rays; the epsilon keeps a prediction on the camera centre finite (its ray is then arbitrary).
  auto unit = [](const torch::Tensor& v) { return v / torch::sqrt(v.pow(2).sum(1, /*keepdim=*/true) + 1e-12); };
  const torch::Tensor chord = torch::sqrt((unit(pred - c) - unit(target - c)).pow(2).sum(1, /*keepdim=*/true) + 1e-12);
  return masked_mean(chord * focal_px.view({-1, 1, 1, 1}), mask);
}

int64_t parameter_count(const torch::nn::Module& module) {
  int64_t n = 0;
  for (const auto& p : module.parameters()) n += p.numel();
  return n;
}

}  // namespace scr::net
