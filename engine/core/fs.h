// Files: whole-file reads with errors that name the file, atomic writes (temporary file, then rename, so a
// crash never leaves half a file), a one-writer lock on a folder, and the user's cache directory.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace scr {

namespace fs = std::filesystem;

// The whole file. Errors name the file: missing or unreadable, a folder where a file belongs, or larger than
// `max_bytes` (1 GiB: nothing scr reads is near it). Pipes and other non-regular files (/dev/fd/N, a process
// substitution) are read to their end, and are an error naming the file when nothing arrives for
// kPipeIdleSeconds (a named pipe that no process writes would otherwise block the reader forever).
constexpr size_t kMaxReadBytes = size_t{1} << 30;
constexpr int kPipeIdleSeconds = 10;
std::vector<uint8_t> read_file_bytes(const fs::path& path, size_t max_bytes = kMaxReadBytes);
std::string read_file_text(const fs::path& path, size_t max_bytes = kMaxReadBytes);

// Writes to "<path>.tmp-<pid>-<n>" (unique per call, so threads may race) then renames over `path`; creates
// parent directories.
void write_file_atomic(const fs::path& path, const void* data, size_t size);
void write_file_atomic(const fs::path& path, const std::string& text);
// If `filename` is a temporary of write_file_atomic ("<base>.tmp-<pid>-<n>"), its base name; else "".
std::string temporary_base(const std::string& filename);
// Puts `from`'s content at `to` atomically: a hard link under a temporary name renamed over `to` (no copy of
// the bytes), or where the file system cannot link, a copy written with write_file_atomic.
void link_file_atomic(const fs::path& from, const fs::path& to);
// fsync(2) of a folder, so that the renames into it survive a power loss (best effort: some file systems
// refuse it, which is not an error here).
void sync_folder(const fs::path& dir);

// One writer per folder: an exclusive flock(2) on "<dir>/.lock", which holds the holder's PID as text. The
// kernel releases the lock when the holder's process ends however it ends (a SIGKILL leaves no stale lock; the
// file stays, unlocked). Two FolderLocks on one folder exclude each other within one process too. Throws
// scr::Error naming the folder and the holder's PID when it is held, or the lock file when it cannot be opened.
class FolderLock {
 public:
  explicit FolderLock(const fs::path& dir);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  const fs::path& path() const { return path_; }  // <dir>/.lock

 private:
  fs::path path_;
  int fd_ = -1;
};

// $SCR_CACHE_DIR, else $XDG_CACHE_HOME/scr, else $HOME/.cache/scr, else <tmp>/scr-cache. Not created.
fs::path default_cache_dir();

// A stable 64-bit FNV-1a hash, for cache keys.
uint64_t fnv1a64(const std::string& text, uint64_t seed = 0xcbf29ce484222325ull);
std::string hex64(uint64_t value);

}  // namespace scr
