// One libFuzzer target per reader of fuzz_readers.h: tests/fuzz/CMakeLists.txt builds this file once per
// reader, SCR_FUZZ_READER naming its function (read_pose, ...). The input is a file's bytes. scr::Error is the
// expected outcome of bad input; any other exception escapes, ends in std::terminate and libFuzzer reports
// the abort, as it reports crashes, sanitizer reports, inputs slower than -timeout and memory beyond
// -rss_limit_mb (scripts/fuzz.sh).
#include <cstddef>
#include <cstdint>

#include "core/error.h"
#include "fuzz/fuzz_readers.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    scr::fuzz::SCR_FUZZ_READER(data, size);
  } catch (const scr::Error&) {
    // a named, clean refusal: what bad input must give
  }
  return 0;
}
