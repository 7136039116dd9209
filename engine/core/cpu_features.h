// What the CPU reports it can do, for choices such as bf16 training (TrainOptions::precision). Read from the
// kernel's /proc/cpuinfo "flags" line (Linux); parse_cpu_flags takes the text so tests can inject any CPU.
// oneDNN's own cap on the instructions it uses (the ONEDNN_MAX_CPU_ISA environment variable, or its older
// name DNNL_MAX_CPU_ISA) is honoured too: below AVX512_CORE_BF16 the project reports no bf16 either, so that
// one variable makes a bf16 CPU behave as an AVX2-only one, LibTorch's kernels and the project's choices
// alike (scripts/test.sh runs the precision-sensitive tests so on a bf16 CPU).
#pragma once

#include <string>

namespace scr {

struct CpuFeatures {
  bool avx512_bf16 = false;  // AVX-512 bf16 dot products (vdpbf16ps): oneDNN's avx512_core_bf16 kernels
  bool amx_bf16 = false;     // AMX bf16 tiles: oneDNN's avx512_core_amx kernels
  bool known = false;        // false: nothing could be read (no /proc/cpuinfo), every feature is reported absent
  std::string hidden_by;     // "ONEDNN_MAX_CPU_ISA=AVX2" where that cap hid a feature the CPU has; else ""
  bool bf16() const { return avx512_bf16 || amx_bf16; }
  // "avx512_bf16 amx_bf16", the flags present, or "none"; "none (avx512_bf16 hidden by ONEDNN_MAX_CPU_ISA=AVX2)".
  std::string describe() const;
};

// The features named on the first "flags" line of a /proc/cpuinfo text.
CpuFeatures parse_cpu_flags(const std::string& cpuinfo);
// `cpu` with what oneDNN's ISA cap `max_isa` (a value of ONEDNN_MAX_CPU_ISA: SSE41, AVX, AVX2, AVX2_VNNI,
// AVX512_CORE, AVX512_CORE_VNNI, AVX512_CORE_BF16, AVX512_CORE_FP16, AVX512_CORE_AMX, ALL; oneDNN 3.x's
// AVX10_1_512, AVX10_1_512_AMX, AVX10_2_512, AVX10_2_512_AMX_2 too; any case) keeps
// oneDNN from using: below AVX512_CORE_BF16 both bf16 features, below AVX512_CORE_AMX the AMX one. `variable`
// names the cap in hidden_by. An empty or unknown value (oneDNN ignores those too) changes nothing.
CpuFeatures limit_to_isa(CpuFeatures cpu, const std::string& max_isa, const std::string& variable);
// This machine's (read once, then cached), limited by ONEDNN_MAX_CPU_ISA (else DNNL_MAX_CPU_ISA) if set.
const CpuFeatures& cpu_features();

}  // namespace scr
