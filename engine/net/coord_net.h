// The networks, in LibTorch (include only from engine/net and engine/train .cpp files):
//  - CoordNet: the full-frame Coordinate CNN of Li et al. (RSS 2018), Table 1: a DispNet-like
//    fully convolutional encoder-decoder (the SfMLearner "DispNetS" layout) mapping a whole RGB image to a
//    scene coordinate image at the input's resolution;
//  - PatchNet: a DSAC-style patch-based Coordinate CNN (42x42 patch -> one coordinate), only for the
//    runtime comparison of the paper's Table 3;
//  - masked_euclidean_loss: the paper's eq. 1; masked_ray_angle_loss: an optional term in pixels.
#pragma once

#include <torch/torch.h>

#include <vector>

namespace scr::net {

// Encoder: conv{i}a (stride 2) and conv{i}b for i = 1..7, kernels 7,7 | 5,5 | 3,3 ..., channels
// 32, 64, 128, 256, 512, 512, 512 (times `width`). Decoder: upconv6 .. upconv0 (3x3 transposed, stride 2),
// channels 512, 512, 256, 128, 64, 32, 16; iconv{k} (3x3) on [upconv{k}, conv{k}b] for k = 6..1 and on
// upconv0 alone for k = 0; coord_pred (3x3, 16 -> 3). ELU after every layer but coord_pred. Sizes that are
// not multiples of 128 (7 halvings; 480 is not) are handled by cropping each upconv output to its shortcut,
// so any input size works and the output has the input's size.
class CoordNetImpl : public torch::nn::Module {
 public:
  // batch_norm: a BatchNorm after every convolution but coord_pred (not in the paper; an option for fast
  // training on small budgets, see docs/training.md).
  explicit CoordNetImpl(double width = 1.0, bool batch_norm = false);
  // x: B x 3 x H x W (normalised colour). Returns B x 3 x H x W: scene coordinates in metres relative to
  // the model's scene centre (the caller adds the centre).
  torch::Tensor forward(const torch::Tensor& x);

  static std::vector<int> encoder_channels(double width);
  static std::vector<int> decoder_channels(double width);

 private:
  std::vector<torch::nn::Conv2d> conv_a_, conv_b_;
  std::vector<torch::nn::ConvTranspose2d> upconv_;
  std::vector<torch::nn::Conv2d> iconv_;
  torch::nn::Conv2d coord_pred_{nullptr};
  // Empty without batch_norm; else one per layer, in the order conv_a, conv_b (per level), upconv, iconv.
  std::vector<torch::nn::BatchNorm2d> bn_a_, bn_b_, bn_up_, bn_i_;
};
TORCH_MODULE(CoordNet);

// VGG-style patch network after DSAC's Coordinate CNN: 42x42 RGB patch -> 3 coordinates.
// conv 64,64 | pool | 128,128 | pool | 256,256,256 | pool | 512,512,512, then FC 512*5*5 -> 4096 -> 4096 -> 3.
class PatchNetImpl : public torch::nn::Module {
 public:
  PatchNetImpl();
  torch::Tensor forward(const torch::Tensor& patches);  // N x 3 x 42 x 42 -> N x 3

 private:
  torch::nn::Sequential features_{nullptr}, head_{nullptr};
};
TORCH_MODULE(PatchNet);

// Mean over valid pixels of ||pred - target||_2 (eq. 1). pred, target: B x 3 x H x W; mask: B x 1 x H x W
// (1 valid, 0 invalid). Invalid pixels contribute no gradient (target NaNs must be zeroed by the caller).
torch::Tensor masked_euclidean_loss(const torch::Tensor& pred, const torch::Tensor& target, const torch::Tensor& mask);

// Mean over valid pixels of focal_px * || u(pred - cam_centre) - u(target - cam_centre) ||_2, u(v) = v / ||v||:
// the chord between the rays from the sample's camera centre to the predicted and to the true coordinate,
// in pixels of a camera of that focal length (for small errors the reprojection error under the true pose
// at the image centre, up to 1 / cos^2 of the angle off the axis more towards the corners; errors along the
// ray cost nothing; a point behind the camera costs at most 2 focal_px). Not in the paper (DSAC++ trains on
// the reprojection error). cam_centres: B x 3 in the coordinates' frame; focal_px: B.
torch::Tensor masked_ray_angle_loss(const torch::Tensor& pred, const torch::Tensor& target, const torch::Tensor& mask,
                                    const torch::Tensor& cam_centres, const torch::Tensor& focal_px);

// Number of trainable parameters.
int64_t parameter_count(const torch::nn::Module& module);

}  // namespace scr::net
