#include "core/fs.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>

#include "core/error.h"

namespace scr {

std::vector<uint8_t> read_file_bytes(const fs::path& path, size_t max_bytes) {
  // Opened without blocking: open(2) of a FIFO that no process writes would otherwise wait forever.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    if (err == EISDIR) fail(path.string(), "is a folder, not a file");
    fail(path.string(), std::string("cannot open for reading (") + std::strerror(err) + ")");
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) fail(path.string(), std::string("cannot stat (") + std::strerror(errno) + ")");
  if (S_ISDIR(st.st_mode)) fail(path.string(), "is a folder, not a file");
  auto too_large = [&] {
    fail(path.string(), "larger than " + std::to_string(max_bytes >> 20) + " MiB: not a file this program reads");
  };
  const bool regular = S_ISREG(st.st_mode);
  if (regular && static_cast<uintmax_t>(st.st_size) > max_bytes) too_large();
  std::vector<uint8_t> bytes;
  if (regular) bytes.reserve(static_cast<size_t>(st.st_size));
  // A pipe, a device, /proc: read to the end in chunks with the same bound, and give up when nothing
  // arrives for kPipeIdleSeconds (a FIFO whose writer never comes).
  char chunk[1 << 16];
  for (;;) {
    if (!regular) {
      pollfd p{fd, POLLIN, 0};
      const int ready = ::poll(&p, 1, kPipeIdleSeconds * 1000);
      if (ready < 0 && errno == EINTR) continue;
      if (ready < 0) fail(path.string(), std::string("cannot wait for data (") + std::strerror(errno) + ")");
      if (ready == 0)
        fail(path.string(), "not a regular file, and nothing arrived for " + std::to_string(kPipeIdleSeconds) +
                                " s (a named pipe that no process writes?)");
    }
    const ssize_t n = ::read(fd, chunk, sizeof chunk);
    if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
    if (n < 0) fail(path.string(), std::string("read failed (") + std::strerror(errno) + ")");
    if (n == 0) break;
    if (bytes.size() + static_cast<size_t>(n) > max_bytes) too_large();
    bytes.insert(bytes.end(), chunk, chunk + n);
  }
  return bytes;
}

std::string read_file_text(const fs::path& path, size_t max_bytes) {
  std::vector<uint8_t> bytes = read_file_bytes(path, max_bytes);
  return std::string(bytes.begin(), bytes.end());
}

namespace {

// "<path>.tmp-<pid>-<n>": unique per process and per call, so that two threads may write the same file at
// once (the last rename wins). temporary_base() parses it back.
fs::path temporary_name(const fs::path& path) {
  static std::atomic<unsigned> counter{0};
  fs::path tmp = path;
  tmp += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  return tmp;
}

void create_parent(const fs::path& path) {
  if (!path.has_parent_path()) return;
  std::error_code ec;
  fs::create_directories(path.parent_path(), ec);
  if (ec) fail(path.parent_path().string(), "cannot create directory (" + ec.message() + ")");
}

}  // namespace

std::string temporary_base(const std::string& filename) {
  const size_t at = filename.rfind(".tmp-");
  if (at == std::string::npos || at == 0) return "";
  const std::string rest = filename.substr(at + 5);  // "<pid>-<n>"
  const size_t dash = rest.find('-');
  auto digits = [](const std::string& t) {
    return !t.empty() && t.find_first_not_of("0123456789") == std::string::npos;
  };
  if (dash == std::string::npos || !digits(rest.substr(0, dash)) || !digits(rest.substr(dash + 1))) return "";
  return filename.substr(0, at);
}

void write_file_atomic(const fs::path& path, const void* data, size_t size) {
  create_parent(path);
  const fs::path tmp = temporary_name(path);
  {
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) fail(tmp.string(), std::string("cannot open for writing (") + std::strerror(errno) + ")");
    size_t written = size ? std::fwrite(data, 1, size, f) : 0;
    bool ok = written == size && std::fflush(f) == 0 && ::fsync(fileno(f)) == 0;
    ok = (std::fclose(f) == 0) && ok;
    if (!ok) {
      std::remove(tmp.c_str());
      fail(path.string(), "write failed (disk full?)");
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    fail(path.string(), "cannot rename temporary file into place (" + ec.message() + ")");
  }
}

void write_file_atomic(const fs::path& path, const std::string& text) {
  write_file_atomic(path, text.data(), text.size());
}

void link_file_atomic(const fs::path& from, const fs::path& to) {
  create_parent(to);
  const fs::path tmp = temporary_name(to);
  if (::link(from.c_str(), tmp.c_str()) != 0) {  // no hard links here (FAT, some FUSE mounts): a copy
    const std::vector<uint8_t> bytes = read_file_bytes(from);
    write_file_atomic(to, bytes.data(), bytes.size());
    return;
  }
  std::error_code ec;
  fs::rename(tmp, to, ec);
  if (ec) {
    std::remove(tmp.c_str());
    fail(to.string(), "cannot rename temporary link into place (" + ec.message() + ")");
  }
}

void sync_folder(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  (void)::fsync(fd);
  ::close(fd);
}

FolderLock::FolderLock(const fs::path& dir) : path_(dir / ".lock") {
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) fail(path_.string(), std::string("cannot open the folder's lock file (") + std::strerror(errno) + ")");
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    char text[32] = {};
    const ssize_t n = ::pread(fd_, text, sizeof text - 1, 0);
    std::string holder = n > 0 ? std::string(text, static_cast<size_t>(n)) : "";
    holder.erase(holder.find_last_not_of(" \n") + 1);
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK)
      fail(dir.string(), "another writer holds this folder (PID " + (holder.empty() ? "unknown" : holder) + ", lock " +
                             path_.filename().string() + "): wait for it to end, stop it, or use another folder");
    fail(path_.string(), std::string("cannot lock (") + std::strerror(err) + ")");
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    // The lock holds without the PID text; a second writer's message then says "PID unknown".
  }
}

FolderLock::~FolderLock() {
  if (fd_ < 0) return;
  (void)::ftruncate(fd_, 0);  // an unlocked file names no holder
  ::close(fd_);               // releases the lock
}

fs::path default_cache_dir() {
  if (const char* env = std::getenv("SCR_CACHE_DIR"); env && *env) return fs::path(env);
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) return fs::path(xdg) / "scr";
  if (const char* home = std::getenv("HOME"); home && *home) return fs::path(home) / ".cache" / "scr";
  return fs::temp_directory_path() / "scr-cache";
}

uint64_t fnv1a64(const std::string& text, uint64_t seed) {
  uint64_t h = seed;
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

std::string hex64(uint64_t value) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(value));
  return buf;
}

}  // namespace scr
