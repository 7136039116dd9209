// The process's memory as the kernel counts it (Linux): for the peak that `scr train` logs and the default
// budget of the training frames kept in memory (data/frame_store.h).
#pragma once

#include <cstdint>

namespace scr {

// The peak resident set size of this process so far (getrusage's ru_maxrss), bytes; 0 where unknown.
int64_t peak_resident_bytes();
// The machine's physical memory (sysconf), bytes; 0 where unknown.
int64_t physical_memory_bytes();

}  // namespace scr
