#include "net/coord_net.h"

#include <algorithm>
#include <cmath>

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

CoordNetImpl::CoordNetImpl(double width, bool batch_norm) {
  const std::vector<int> enc = encoder_channels(width), dec = decoder_channels(width);
  const int kernels[7] = {7, 5, 3, 3, 3, 3, 3};
  int in = 3;
  for (int i = 0; i < 7; ++i) {
    conv_a_.push_back(register_module("conv" + std::to_string(i + 1) + "a", conv(in, enc[i], kernels[i], 2)));
    conv_b_.push_back(register_module("conv" + std::to_string(i + 1) + "b", conv(enc[i], enc[i], kernels[i], 1)));
    if (batch_norm) {
      bn_a_.push_back(register_module("bn" + std::to_string(i + 1) + "a", torch::nn::BatchNorm2d(enc[i])));
      bn_b_.push_back(register_module("bn" + std::to_string(i + 1) + "b", torch::nn::BatchNorm2d(enc[i])));
    }
    in = enc[i];
  }
  // Decoder level k = 6..0 (index j = 6 - k): upconv{k} doubles the resolution to that of conv{k}b.
  for (int j = 0; j < 7; ++j) {
    int k = 6 - j;
    upconv_.push_back(register_module(
        "upconv" + std::to_string(k),
        torch::nn::ConvTranspose2d(torch::nn::ConvTranspose2dOptions(in, dec[j], 3).stride(2).padding(1).output_padding(1))));
    int skip = k >= 1 ? enc[k - 1] : 0;
    iconv_.push_back(register_module("iconv" + std::to_string(k), conv(dec[j] + skip, dec[j], 3, 1)));
    if (batch_norm) {
      bn_up_.push_back(register_module("bn_up" + std::to_string(k), torch::nn::BatchNorm2d(dec[j])));
      bn_i_.push_back(register_module("bn_i" + std::to_string(k), torch::nn::BatchNorm2d(dec[j])));
    }
    in = dec[j];
  }
  coord_pred_ = register_module("coord_pred", conv(in, 3, 3, 1));
}

torch::Tensor CoordNetImpl::forward(const torch::Tensor& x) {
  // Stride-2 convolutions round sizes up; each upconv output is cropped to its shortcut's size (and the last
  // to the input's), so any input size works without padding (480 rows: 240, 120, 60, 30, 15, 8, 4).
  auto crop_to = [](const torch::Tensor& t, int64_t h, int64_t w) {
    return (t.size(2) == h && t.size(3) == w) ? t : t.narrow(2, 0, h).narrow(3, 0, w);
  };
  const bool bn = !bn_a_.empty();
  std::vector<torch::Tensor> skips;
  torch::Tensor y = x;
  for (size_t i = 0; i < conv_a_.size(); ++i) {
    y = conv_a_[i]->forward(y);
    y = torch::elu(bn ? bn_a_[i]->forward(y) : y);
    y = conv_b_[i]->forward(y);
    y = torch::elu(bn ? bn_b_[i]->forward(y) : y);
    skips.push_back(y);
  }
  for (int j = 0; j < 7; ++j) {
    int k = 6 - j;
    y = upconv_[j]->forward(y);
    y = k >= 1 ? crop_to(y, skips[k - 1].size(2), skips[k - 1].size(3)) : crop_to(y, x.size(2), x.size(3));
    y = torch::elu(bn ? bn_up_[j]->forward(y) : y);
    if (k >= 1) y = torch::cat({y, skips[k - 1]}, 1);
    y = iconv_[j]->forward(y);
    y = torch::elu(bn ? bn_i_[j]->forward(y) : y);
  }
  return coord_pred_->forward(y);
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
  head_ = register_module("head", torch::nn::Sequential(torch::nn::Flatten(), torch::nn::Linear(512 * 5 * 5, 4096), torch::nn::ELU(),
                                                         torch::nn::Linear(4096, 4096), torch::nn::ELU(), torch::nn::Linear(4096, 3)));
}

torch::Tensor PatchNetImpl::forward(const torch::Tensor& patches) { return head_->forward(features_->forward(patches)); }

torch::Tensor masked_euclidean_loss(const torch::Tensor& pred, const torch::Tensor& target, const torch::Tensor& mask) {
  // sqrt with a small epsilon: the gradient of ||.|| at 0 is undefined.
  torch::Tensor dist = torch::sqrt((pred - target).pow(2).sum(1, /*keepdim=*/true) + 1e-8);
  torch::Tensor valid = mask.sum().clamp_min(1.0);
  return (dist * mask).sum() / valid;
}

torch::Tensor masked_ray_angle_loss(const torch::Tensor& pred, const torch::Tensor& target, const torch::Tensor& mask,
                                    const torch::Tensor& cam_centres, const torch::Tensor& focal_px) {
  const torch::Tensor c = cam_centres.view({-1, 3, 1, 1});
  // Unit rays; the epsilon keeps a prediction on the camera centre finite (its ray is then arbitrary).
  auto unit = [](const torch::Tensor& v) { return v / torch::sqrt(v.pow(2).sum(1, /*keepdim=*/true) + 1e-12); };
  const torch::Tensor chord = torch::sqrt((unit(pred - c) - unit(target - c)).pow(2).sum(1, /*keepdim=*/true) + 1e-12);
  const torch::Tensor valid = mask.sum().clamp_min(1.0);
  return (chord * focal_px.view({-1, 1, 1, 1}) * mask).sum() / valid;
}

int64_t parameter_count(const torch::nn::Module& module) {
  int64_t n = 0;
  for (const auto& p : module.parameters()) n += p.numel();
  return n;
}

}  // namespace scr::net
