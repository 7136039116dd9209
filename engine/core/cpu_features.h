// What the CPU reports it can do, for choices such as bf16 training (TrainOptions::precision). Read from the
// kernel's /proc/cpuinfo "flags" line (Linux); parse_cpu_flags takes the text so tests can inject any CPU.
#pragma once

#include <string>

namespace scr {

struct CpuFeatures {
  bool avx512_bf16 = false;  // AVX-512 bf16 dot products (vdpbf16ps): oneDNN's avx512_core_bf16 kernels
  bool amx_bf16 = false;     // AMX bf16 tiles: oneDNN's avx512_core_amx kernels
  bool known = false;        // false: nothing could be read (no /proc/cpuinfo), every feature is reported absent
  bool bf16() const { return avx512_bf16 || amx_bf16; }
  // "avx512_bf16 amx_bf16", the flags present, or "none".
  std::string describe() const;
};

// The features named on the first "flags" line of a /proc/cpuinfo text.
CpuFeatures parse_cpu_flags(const std::string& cpuinfo);
// This machine's (read once, then cached).
const CpuFeatures& cpu_features();

}  // namespace scr
