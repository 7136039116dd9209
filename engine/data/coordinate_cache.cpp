#include "data/coordinate_cache.h"

#include <cstring>

#include "core/error.h"
#include "core/log.h"

namespace scr {
namespace {
constexpr char kMagic[4] = {'S', 'C', 'R', 'C'};
constexpr uint32_t kVersion = 1;
}  // namespace

std::optional<cv::Mat> CoordinateCache::get(const fs::path& relative, const std::string& key) const {
  if (!enabled()) return std::nullopt;
  fs::path path = root_ / relative;
  std::error_code ec;
  if (!fs::exists(path, ec)) return std::nullopt;
  std::vector<uint8_t> bytes;
  try {
    bytes = read_file_bytes(path);
  } catch (const Error&) {
    return std::nullopt;
  }
  size_t off = 0;
  auto read_u32 = [&](uint32_t& v) {
    if (off + 4 > bytes.size()) return false;
    std::memcpy(&v, bytes.data() + off, 4);
    off += 4;
    return true;
  };
  uint32_t version = 0, key_len = 0, w = 0, h = 0;
  if (bytes.size() < 4 || std::memcmp(bytes.data(), kMagic, 4) != 0) return std::nullopt;
  off = 4;
  if (!read_u32(version) || version != kVersion || !read_u32(key_len) || off + key_len > bytes.size())
    return std::nullopt;
  if (std::string(bytes.begin() + off, bytes.begin() + off + key_len) != key) return std::nullopt;
  off += key_len;
  if (!read_u32(w) || !read_u32(h)) return std::nullopt;
  size_t data_bytes = static_cast<size_t>(w) * h * 3 * sizeof(float);
  if (off + data_bytes != bytes.size()) return std::nullopt;  // truncated entry: treat as a miss
  cv::Mat coords(static_cast<int>(h), static_cast<int>(w), CV_32FC3);
  std::memcpy(coords.data, bytes.data() + off, data_bytes);
  return coords;
}

void CoordinateCache::put(const fs::path& relative, const std::string& key, const cv::Mat& coords) const {
  if (!enabled()) return;
  CV_Assert(coords.type() == CV_32FC3 && coords.isContinuous());
  std::vector<uint8_t> out(kMagic, kMagic + 4);
  auto put_u32 = [&](uint32_t v) {
    uint8_t b[4];
    std::memcpy(b, &v, 4);
    out.insert(out.end(), b, b + 4);
  };
  put_u32(kVersion);
  put_u32(static_cast<uint32_t>(key.size()));
  out.insert(out.end(), key.begin(), key.end());
  put_u32(static_cast<uint32_t>(coords.cols));
  put_u32(static_cast<uint32_t>(coords.rows));
  const uint8_t* data = coords.ptr<uint8_t>();
  out.insert(out.end(), data, data + coords.total() * coords.elemSize());
  try {
    write_file_atomic(root_ / relative, out.data(), out.size());
  } catch (const Error& e) {
    if (!disabled_->exchange(true)) log_warn("coordinate cache disabled: ", e.what());
  }
}

}  // namespace scr
