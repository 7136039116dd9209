// The one place where the LibTorch versions the project builds against differ: Debian's 1.13 (CPU) and
// PyTorch's 2.x (CUDA; the GPU run uses 2.11). Include only from engine/net and engine/train .cpp files.
// Everything else in the code is written against the API both have.
#pragma once

#include <ATen/Context.h>
#include <ATen/autocast_mode.h>
#include <torch/torch.h>
#include <torch/version.h>

#include <sstream>
#include <string>
#include <type_traits>

namespace scr::net::compat {

#define SCR_TORCH_AT_LEAST(major, minor) \
  (TORCH_VERSION_MAJOR > (major) || (TORCH_VERSION_MAJOR == (major) && TORCH_VERSION_MINOR >= (minor)))

// "1.13.1", "2.11.0": the LibTorch the program was compiled against.
inline std::string torch_version() {
  return std::to_string(TORCH_VERSION_MAJOR) + "." + std::to_string(TORCH_VERSION_MINOR) + "." +
         std::to_string(TORCH_VERSION_PATCH);
}

// Autocast state of the calling thread for the CPU or the CUDA device type. LibTorch 2.4 replaced the
// per-device setters (set_cpu_enabled, set_autocast_gpu_dtype, ...) by ones that take the device type.
#if SCR_TORCH_AT_LEAST(2, 4)
inline bool autocast_enabled(bool cuda) { return at::autocast::is_autocast_enabled(cuda ? at::kCUDA : at::kCPU); }
inline void set_autocast_enabled(bool cuda, bool on) {
  at::autocast::set_autocast_enabled(cuda ? at::kCUDA : at::kCPU, on);
}
inline at::ScalarType autocast_dtype(bool cuda) {
  return at::autocast::get_autocast_dtype(cuda ? at::kCUDA : at::kCPU);
}
inline void set_autocast_dtype(bool cuda, at::ScalarType t) {
  at::autocast::set_autocast_dtype(cuda ? at::kCUDA : at::kCPU, t);
}
#else
inline bool autocast_enabled(bool cuda) { return cuda ? at::autocast::is_enabled() : at::autocast::is_cpu_enabled(); }
inline void set_autocast_enabled(bool cuda, bool on) {
  cuda ? at::autocast::set_enabled(on) : at::autocast::set_cpu_enabled(on);
}
inline at::ScalarType autocast_dtype(bool cuda) {
  return cuda ? at::autocast::get_autocast_gpu_dtype() : at::autocast::get_autocast_cpu_dtype();
}
inline void set_autocast_dtype(bool cuda, at::ScalarType t) {
  cuda ? at::autocast::set_autocast_gpu_dtype(t) : at::autocast::set_autocast_cpu_dtype(t);
}
#endif

// Whether cuDNN may run float32 convolutions in TF32 (PyTorch's default: yes, on Ampere and later). 2.9
// replaced the allow_tf32 flags by per-backend "fp32 precision" settings; the old getter still answers.
inline bool cudnn_tf32_allowed() { return at::globalContext().allowTF32CuDNN(); }

// cuDNN's autotuner: picks the fastest convolution algorithm per input shape on first use (the trainer's
// and the predictor's shapes are fixed, so it pays after one step). Same call in 1.13 and 2.x.
inline void enable_cudnn_autotuner() { at::globalContext().setBenchmarkCuDNN(true); }

// An optimiser's state of parameter `p`, nullptr when it has none yet (Adam makes it at the first step).
// 1.13 keys the state by the parameter's TensorImpl address as text (c10::guts::to_string: an ostringstream),
// 2.x by the address itself.
template <typename StateMap>
torch::optim::OptimizerParamState* find_param_state(StateMap& state, const torch::Tensor& p) {
  using Key = std::decay_t<decltype(state.begin()->first)>;
  if constexpr (std::is_same_v<Key, std::string>) {
    std::ostringstream key;
    key << p.unsafeGetTensorImpl();
    auto it = state.find(key.str());
    return it == state.end() ? nullptr : it->second.get();
  } else {
    auto it = state.find(p.unsafeGetTensorImpl());
    return it == state.end() ? nullptr : it->second.get();
  }
}

}  // namespace scr::net::compat
