#include "net/bench.h"

#include <algorithm>
#include <chrono>
#include <thread>

#include "net/coord_net.h"
#include "net/model.h"
#include "net/model_impl.h"
#include "net/torch_compat.h"

namespace scr {
namespace {

torch::Device to_device(const std::string& name) {
  net::configure_cpu_runtime();  // as in training and inference (model_impl.h)
  if (resolve_device(name) != "cuda") return torch::Device(torch::kCPU);
  net::compat::enable_cudnn_autotuner();  // as Model::create does for cuda models
  return torch::Device(torch::kCUDA);
}

template <typename F>
TimingStats time_runs(const torch::Device& device, int runs, F&& f) {
  f();  // warm-up
  if (device.is_cuda()) torch::cuda::synchronize();
  std::vector<double> ms;
  for (int i = 0; i < runs; ++i) {
    auto t0 = std::chrono::steady_clock::now();
    f();
    if (device.is_cuda()) torch::cuda::synchronize();
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  TimingStats s;
  s.runs = runs;
  s.median_ms = ms[ms.size() / 2];
  s.p90_ms = ms[std::min(ms.size() - 1, static_cast<size_t>(0.9 * ms.size()))];
  return s;
}

torch::Tensor in_format(const torch::Tensor& x, bool channels_last) {
  return channels_last ? x.contiguous(torch::MemoryFormat::ChannelsLast) : x;
}

}  // namespace

std::string NetVariant::label() const {
  std::string s = precision;
  if (channels_last) s += " + channels-last";
  if (architecture == kLocal) return s + ", local";
  if (levels != 7) s += ", " + std::to_string(levels) + " levels";
  return s;
}

namespace {

// The network a variant times.
net::CoordNet make_net(double width, bool batch_norm, const NetVariant& v) {
  ModelConfig c;
  c.architecture = v.architecture;
  c.width = width;
  c.batch_norm = batch_norm;
  c.levels = v.architecture == kLocal ? 7 : v.levels;
  return net::CoordNet(c);
}

}  // namespace

TimingStats time_full_frame_forward(double width, int width_px, int height_px, const std::string& device, int runs,
                                    const NetVariant& v) {
  torch::Device d = to_device(device);
  const bool bf16 = resolve_precision(v.precision, d.is_cuda() ? "cuda" : "cpu") == "bf16";
  net::CoordNet model = make_net(width, false, v);
  model->to(d);
  net::set_channels_last(*model, v.channels_last);
  model->eval();
  torch::NoGradGuard no_grad;
  torch::Tensor x = in_format(torch::randn({1, 3, height_px, width_px}).to(d), v.channels_last);
  return time_runs(d, runs, [&] {
    net::AutocastScope autocast(d, bf16);
    model->forward(x);
  });
}

TimingStats time_patch_forward(int patches, int chunk, const std::string& device, int runs) {
  torch::Device d = to_device(device);
  net::PatchNet model;
  model->to(d);
  model->eval();
  torch::NoGradGuard no_grad;
  torch::Tensor x = torch::randn({chunk, 3, 42, 42}).to(d);
  return time_runs(d, runs, [&] {
    for (int done = 0; done < patches; done += chunk) {
      int n = std::min(chunk, patches - done);
      model->forward(n == chunk ? x : x.narrow(0, 0, n));
    }
  });
}

TimingStats time_train_step(double width, bool batch_norm, int width_px, int height_px, int batch,
                            const std::string& device, int runs, const NetVariant& v) {
  torch::Device d = to_device(device);
  const bool bf16 = resolve_precision(v.precision, d.is_cuda() ? "cuda" : "cpu") == "bf16";
  net::CoordNet model = make_net(width, batch_norm, v);
  model->to(d);
  net::set_channels_last(*model, v.channels_last);
  model->train();
  torch::optim::Adam adam(model->parameters(), torch::optim::AdamOptions(1e-4));
  torch::Tensor x = in_format(torch::randn({batch, 3, height_px, width_px}).to(d), v.channels_last);
  const int s = model->output_stride();  // the target at the output's size
  torch::Tensor target = torch::randn({batch, 3, (height_px + s - 1) / s, (width_px + s - 1) / s}).to(d);
  torch::Tensor mask = torch::ones({batch, 1, target.size(2), target.size(3)}).to(d);
  return time_runs(d, runs, [&] {
    adam.zero_grad();
    torch::Tensor pred;
    {
      net::AutocastScope autocast(d, bf16);
      pred = model->forward(x);
    }
    torch::Tensor loss = net::masked_euclidean_loss(pred, target, mask);
    loss.backward();
    adam.step();
  });
}

int64_t coord_net_forward_macs(double width, int width_px, int height_px, int levels, const std::string& architecture) {
  NetVariant v;
  v.levels = levels;
  v.architecture = architecture;
  return make_net(width, false, v)->forward_macs(height_px, width_px);
}

TimingStats time_matmul(int n, const std::string& precision, const std::string& device, int runs) {
  torch::Device d = to_device(device);
  const auto dtype = precision == "bf16" ? torch::kBFloat16 : torch::kFloat32;
  torch::NoGradGuard no_grad;
  torch::Tensor a = torch::randn({n, n}).to(d, dtype), b = torch::randn({n, n}).to(d, dtype);
  return time_runs(d, runs, [&] { torch::mm(a, b); });
}

int64_t coord_net_parameters(double width) { return net::parameter_count(*net::CoordNet(width)); }
int64_t patch_net_parameters() { return net::parameter_count(*net::PatchNet()); }

int torch_threads(int set_threads) {
  // 0: all hardware threads (LibTorch's own default can be 1 on small machines).
  torch::set_num_threads(set_threads > 0 ? set_threads
                                         : static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  net::configure_cpu_runtime();  // denormal flushing on the new pool's threads too
  return torch::get_num_threads();
}

std::string torch_build_info() {
  std::string s = "LibTorch " + net::compat::torch_version();
  if (!cuda_available()) return s + ", no CUDA";
  return s + ", CUDA usable, cuDNN TF32 for float32 convolutions " + (net::compat::cudnn_tf32_allowed() ? "on" : "off");
}

}  // namespace scr
