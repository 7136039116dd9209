// Timing of the networks for `scr bench net` (torch-free interface): the full-frame network on one image vs
// the patch-based network on the solver's N patches (the paper's Table 3), and training throughput.
#pragma once

#include <string>
#include <vector>

namespace scr {

struct TimingStats {
  double median_ms = 0;
  double p90_ms = 0;
  int runs = 0;
};

// How a timed network runs: its precision ("fp32" | "bf16": autocast, net/model.h), memory format and
// levels (7 = Table 1).
struct NetVariant {
  std::string precision = "fp32";
  bool channels_last = false;
  int levels = 7;
  std::string architecture = "table1";  // or "local" (net/model_config.h; its levels are not used)
  std::string label() const;  // "fp32", "bf16 + channels-last", "bf16 + channels-last, 5 levels", "bf16, local", ...
};

// Forward of the full-frame CoordNet (width, width_px x height_px, batch 1) on `device`, after one warm-up.
TimingStats time_full_frame_forward(double width, int width_px, int height_px, const std::string& device, int runs,
                                    const NetVariant& variant = {});
// Forward of the patch network on `patches` 42x42 patches, processed in chunks of `chunk` (memory).
TimingStats time_patch_forward(int patches, int chunk, const std::string& device, int runs);
// One training step (forward, masked loss, backward, Adam) of one CoordNet at batch x width_px x height_px.
TimingStats time_train_step(double width, bool batch_norm, int width_px, int height_px, int batch,
                            const std::string& device, int runs, const NetVariant& variant = {});
// Multiply-adds of one forward of CoordNet (width, levels; or the local network) at width_px x height_px,
// batch 1 (CoordNetImpl::forward_macs): the work the forward rows' rates are computed from.
int64_t coord_net_forward_macs(double width, int width_px, int height_px, int levels = 7,
                               const std::string& architecture = "table1");
// One n x n by n x n matrix product (2 n^3 floating-point operations) in `precision` ("fp32" | "bf16") on
// `device`, after one warm-up: the densest work these cores run, the yardstick for the convolutions' rate.
TimingStats time_matmul(int n, const std::string& precision, const std::string& device, int runs);
// Parameters of CoordNet at a width, and of the patch network.
int64_t coord_net_parameters(double width);
int64_t patch_net_parameters();
// Sets LibTorch's intra-op threads to set_threads (0: all hardware threads), configures the CPU runtime for
// the new pool (net::configure_cpu_runtime) and returns the count in effect. The trainer uses it too.
int torch_threads(int set_threads = 0);
// One line on the LibTorch in use: "LibTorch 2.11.0, CUDA usable, cuDNN TF32 for float32 convolutions on"
// (TF32: PyTorch's default on Ampere and later, so "fp32" rows on such a GPU are TF32 convolutions).
std::string torch_build_info();

}  // namespace scr
