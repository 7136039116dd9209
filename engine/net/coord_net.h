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

#include "net/model_config.h"

namespace scr::net {

// Encoder: conv{i}a (stride 2) and conv{i}b for i = 1..7, kernels 7,7 | 5,5 | 3,3 ..., channels
// 32, 64, 128, 256, 512, 512, 512 (times `width`). Decoder: upconv6 .. upconv0 (3x3 transposed, stride 2),
// channels 512, 512, 256, 128, 64, 32, 16; iconv{k} (3x3) on [upconv{k}, conv{k}b] for k = 6..1 and on
// upconv0 alone for k = 0; coord_pred (3x3, 16 -> 3). ELU after every layer but coord_pred. Sizes that are
// not multiples of 128 (7 halvings; 480 is not) are handled by cropping each upconv output to its shortcut,
// so any input size works and the output has the input's size.
//
// `levels` < 7 leaves the deepest levels out (not in the paper): the encoder stops at conv{levels}b and the
// decoder starts at upconv{levels - 1}, so at 64x48 input levels = 5 drops conv6-conv7 and upconv6-upconv5,
// which run at 1x1 pixels there. The layer names of the levels kept are those of Table 1.
//
// Under bf16 autocast (AutocastScope) every layer runs in bf16 but coord_pred, in float32 so that the
// coordinates are not rounded to bf16's 8 significant bits (1.6 cm steps at 2-4 m), and a stride-2 layer on
// an input one pixel wide or high (a oneDNN 2.6 bug, coord_net.cpp).
//
// The local network (architecture "local", not in the paper; docs/training.md says why): the image's 4 x 4
// pixel blocks as 48 channels (pixel unshuffle), two 3x3 convolutions of 64 channels there, a stride-2 3x3
// convolution to 128 channels, one residual block of two 3x3 convolutions, and a per-pixel head of two 1x1
// convolutions of 256 channels and coord_pred (1x1, 256 -> 3); channels times `width`, BatchNorm after every
// 3x3 convolution with batch_norm, ReLU. One output per 8 x 8 input pixels (output stride 8), each seeing
// 60 x 60 input pixels (receptive_field_px): a quarter of a 240-pixel-high image, where Table 1's every output
// sees the whole image.
class CoordNetImpl : public torch::nn::Module {
 public:
  // batch_norm: a BatchNorm after every convolution but coord_pred (not in the paper; an option for fast
  // training on small budgets, see docs/training.md).
  explicit CoordNetImpl(double width = 1.0, bool batch_norm = false, int levels = 7);
  // Either architecture, as a model's config describes it (its input size and centre are not the module's).
  explicit CoordNetImpl(const ModelConfig& config);
  // x: B x 3 x H x W (normalised colour). Returns B x 3 x H' x W' float32, H' = ceil(H / output_stride()) (and W'
  // alike): scene coordinates in metres relative to the model's scene centre (the caller adds the centre).
  torch::Tensor forward(const torch::Tensor& x);
  int levels() const { return static_cast<int>(conv_a_.size()); }
  bool local() const { return local_; }
  int output_stride() const { return local_ ? 8 : 1; }
  // Input pixels along one axis that one output depends on, through the longest path (Table 1: its deepest
  // level and back up the decoder; local: the encoder, the head being 1x1).
  int receptive_field_px() const;

  // The local network in two parts, for training its head on a buffer of features (train/, the head phase):
  // encode(x) is forward() up to the head's input (B x C x H/8 x W/8, in the autocast's precision), head(f)
  // the head on pixels (f: N x C -> N x 3 float32, coord_pred in float32), so that
  // head(encode(x) as pixels) is forward(x). Local only.
  torch::Tensor encode(const torch::Tensor& x);
  torch::Tensor head(const torch::Tensor& features);
  int feature_channels() const;
  std::vector<torch::Tensor> head_parameters() const;  // head1, head2, coord_pred: weights and biases
  // Multiply-adds of one forward at batch 1 and height x width, from the layers' weights and the sizes
  // forward() gives each layer: a convolution's weights times its output pixels, a transposed convolution's
  // times its input pixels (each input pixel meets every weight once, before the crop). Biases,
  // BatchNorm and ELU are not counted (one operation a value each, not multiply-adds over the weights).
  int64_t forward_macs(int64_t height, int64_t width) const;

  static std::vector<int> encoder_channels(double width);
  static std::vector<int> decoder_channels(double width);

 private:
  std::vector<torch::nn::Conv2d> conv_a_, conv_b_;
  std::vector<torch::nn::ConvTranspose2d> upconv_;
  std::vector<torch::nn::Conv2d> iconv_;
  torch::nn::Conv2d coord_pred_{nullptr};
  // Empty without batch_norm; else one per layer, in the order conv_a, conv_b (per level), upconv, iconv.
  std::vector<torch::nn::BatchNorm2d> bn_a_, bn_b_, bn_up_, bn_i_;
  // The local network: its 3x3 convolutions (the residual block's two last), their BatchNorms (empty without
  // batch_norm), the head's 1x1 convolutions; coord_pred_ is its output layer too.
  bool local_ = false;
  std::vector<torch::nn::Conv2d> local_conv_, local_head_;
  std::vector<torch::nn::BatchNorm2d> local_bn_;
  void build_table1(double width, bool batch_norm, int levels);
  torch::Tensor forward_local(const torch::Tensor& x);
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

// bf16 autocast on the calling thread for the scope's lifetime (LibTorch's autocast: convolutions in bf16,
// float32 master weights; the thread's previous autocast state is restored at the end). `enabled` false:
// nothing changes. On a CPU device it sets CPU autocast, on CUDA the CUDA one.
class AutocastScope {
 public:
  AutocastScope(const torch::Device& device, bool enabled);
  ~AutocastScope();
  AutocastScope(const AutocastScope&) = delete;
  AutocastScope& operator=(const AutocastScope&) = delete;

 private:
  bool enabled_ = false, cuda_ = false, was_enabled_ = false;
  at::ScalarType was_dtype_ = at::kBFloat16;
};

// The network's weights (4-D) in channels-last memory format, or back to contiguous (oneDNN's convolutions
// may then skip layout conversions; whether that pays depends on the sizes: `scr bench net`). Values are
// unchanged.
void set_channels_last(torch::nn::Module& module, bool channels_last);

// Per pixel ||pred - target||_2 (B x 1 x H x W, metres; differentiable at 0).
torch::Tensor pixel_distances(const torch::Tensor& pred, const torch::Tensor& target);
// d up to clamp_m, sqrt(clamp_m * d) beyond (clamp_m <= 0: d itself); see masked_soft_clamped_loss.
torch::Tensor soft_clamp(const torch::Tensor& dist, double clamp_m);
// Mean of a B x 1 x H x W value over the mask's valid pixels (0 where there are none).
torch::Tensor masked_mean(const torch::Tensor& per_pixel, const torch::Tensor& mask);

// Mean over valid pixels of ||pred - target||_2 (eq. 1). pred, target: B x 3 x H x W; mask: B x 1 x H x W
// (1 valid, 0 invalid). Invalid pixels contribute no gradient (target NaNs must be zeroed by the caller).
torch::Tensor masked_euclidean_loss(const torch::Tensor& pred, const torch::Tensor& target, const torch::Tensor& mask);

// eq. 1 with a soft clamp: a pixel's distance d counts as d up to clamp_m and as sqrt(clamp_m * d) beyond
// (continuous, with half the slope at clamp_m and a pull that fades as 1 / sqrt(d): gross errors pull less,
// as in DSAC*'s reprojection loss). Not in the paper; clamp_m <= 0 is eq. 1 itself.
torch::Tensor masked_soft_clamped_loss(const torch::Tensor& pred, const torch::Tensor& target,
                                       const torch::Tensor& mask, double clamp_m);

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
