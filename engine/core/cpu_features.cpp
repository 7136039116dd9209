#include "core/cpu_features.h"

#include <fstream>
#include <sstream>

namespace scr {

std::string CpuFeatures::describe() const {
  std::string s;
  if (avx512_bf16) s += "avx512_bf16";
  if (amx_bf16) s += s.empty() ? "amx_bf16" : " amx_bf16";
  return s.empty() ? "none" : s;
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

const CpuFeatures& cpu_features() {
  static const CpuFeatures features = [] {
    std::ifstream in("/proc/cpuinfo");
    std::stringstream text;
    text << in.rdbuf();
    return parse_cpu_flags(text.str());
  }();
  return features;
}

}  // namespace scr
