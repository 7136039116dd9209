// Files: whole-file reads with errors that name the file, atomic writes (temporary file, then rename, so a
// crash never leaves half a file), and the user's cache directory.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace scr {

namespace fs = std::filesystem;

// The whole file. Errors name the file: missing or unreadable, a folder where a file belongs, or larger than
// `max_bytes` (1 GiB: nothing scr reads is near it). Pipes and other non-regular files (/dev/fd/N, a process
// substitution) are read to their end.
constexpr size_t kMaxReadBytes = size_t{1} << 30;
std::vector<uint8_t> read_file_bytes(const fs::path& path, size_t max_bytes = kMaxReadBytes);
std::string read_file_text(const fs::path& path, size_t max_bytes = kMaxReadBytes);

// Writes to "<path>.tmp-<pid>-<n>" (unique per call, so threads may race) then renames over `path`; creates
// parent directories.
void write_file_atomic(const fs::path& path, const void* data, size_t size);
void write_file_atomic(const fs::path& path, const std::string& text);

// $SCR_CACHE_DIR, else $XDG_CACHE_HOME/scr, else $HOME/.cache/scr, else <tmp>/scr-cache. Not created.
fs::path default_cache_dir();

// A stable 64-bit FNV-1a hash, for cache keys.
uint64_t fnv1a64(const std::string& text, uint64_t seed = 0xcbf29ce484222325ull);
std::string hex64(uint64_t value);

}  // namespace scr
