#include "core/cpu_features.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <utility>

namespace scr {

std::string CpuFeatures::describe() const {
  std::string s;
  if (avx512_bf16) s += "avx512_bf16";
  if (amx_bf16) s += s.empty() ? "amx_bf16" : " amx_bf16";
  if (s.empty()) s = "none";
  return hidden_by.empty() ? s : s + " (" + hidden_by + ")";
}

CpuFeatures parse_cpu_flags(const std::string& cpuinfo) {
  CpuFeatures f;
  std::istringstream in(cpuinfo);
  std::string line;
  while (std::getline(in, line)) {
    // "flags\t\t: fpu vme ..." (x86); the first processor's line stands for all.
    if (line.rfind("flags", 0) != 0) continue;
    const size_t colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::istringstream words(line.substr(colon + 1));
    std::string w;
    while (words >> w) {
      if (w == "avx512_bf16") f.avx512_bf16 = true;
      if (w == "amx_bf16") f.amx_bf16 = true;
    }
    f.known = true;
    break;
  }
  return f;
}

CpuFeatures limit_to_isa(CpuFeatures cpu, const std::string& max_isa, const std::string& variable) {
  std::string isa = max_isa;
  std::transform(isa.begin(), isa.end(), isa.begin(), [](unsigned char c) { return std::toupper(c); });
  // oneDNN's names (2.x, then 3.x's AVX10), lowest first; the rank says which of the two features the cap leaves.
  enum Keeps { kNeither, kBf16Only, kBoth };
  static const std::pair<const char*, Keeps> names[] = {{"SSE41", kNeither},
                                                        {"AVX", kNeither},
                                                        {"AVX2", kNeither},
                                                        {"AVX2_VNNI", kNeither},
                                                        {"AVX2_VNNI_2", kNeither},
                                                        {"AVX512_MIC", kNeither},
                                                        {"AVX512_MIC_4OPS", kNeither},
                                                        {"AVX512_CORE", kNeither},
                                                        {"AVX512_CORE_VNNI", kNeither},
                                                        {"AVX512_CORE_BF16", kBf16Only},
                                                        {"AVX512_CORE_FP16", kBf16Only},
                                                        {"AVX512_CORE_AMX", kBoth},
                                                        {"AVX512_CORE_AMX_FP16", kBoth},
                                                        {"AVX10_1_512", kBf16Only},  // oneDNN 3.x's from here
                                                        {"AVX10_1_512_AMX", kBoth},
                                                        {"AVX10_1_512_AMX_FP16", kBoth},
                                                        {"AVX10_2_512", kBf16Only},
                                                        {"AVX10_2_512_AMX_2", kBoth},
                                                        {"ALL", kBoth}};
  const auto* it = std::find_if(std::begin(names), std::end(names), [&](const auto& n) { return isa == n.first; });
  if (it == std::end(names)) return cpu;
  std::string hidden;
  auto hide = [&](bool& feature, const char* name) {
    if (!feature) return;
    feature = false;
    hidden += hidden.empty() ? name : std::string(" ") + name;
  };
  if (it->second == kNeither) hide(cpu.avx512_bf16, "avx512_bf16");
  if (it->second != kBoth) hide(cpu.amx_bf16, "amx_bf16");
  if (!hidden.empty()) cpu.hidden_by = hidden + " hidden by " + variable + "=" + max_isa;
  return cpu;
}

const CpuFeatures& cpu_features() {
  static const CpuFeatures features = [] {
    std::ifstream in("/proc/cpuinfo");
    std::stringstream text;
    text << in.rdbuf();
    CpuFeatures f = parse_cpu_flags(text.str());
    // oneDNN reads ONEDNN_MAX_CPU_ISA first, then DNNL_MAX_CPU_ISA.
    for (const char* variable : {"ONEDNN_MAX_CPU_ISA", "DNNL_MAX_CPU_ISA"})
      if (const char* v = std::getenv(variable); v && *v) return limit_to_isa(f, v, variable);
    return f;
  }();
  return features;
}

}  // namespace scr
