#include "data/coordinate_cache.h"

#include <cstring>

#include "core/error.h"
#include "core/log.h"

namespace scr {
namespace {
constexpr char kMagic[4] = {'S', 'C', 'R', 'C'};
constexpr uint32_t kVersion = 2;  // 1: float32 XYZ (coords-v2)
}  // namespace

std::optional<CompactCoords> CoordinateCache::parse(const std::vector<uint8_t>& bytes, const std::string& key) {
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
  if (!read_u32(version) || version != kVersion || !read_u32(key_len) || key_len > bytes.size() - off)
    return std::nullopt;
  if (std::string(bytes.begin() + off, bytes.begin() + off + key_len) != key) return std::nullopt;
  off += key_len;
  // No pixels is no entry (found by fuzz_coord_cache: memcpy from a null pointer); 32768 a side is the most.
  if (!read_u32(w) || !read_u32(h) || w < 1 || h < 1 || w > 1u << 15 || h > 1u << 15) return std::nullopt;
  const size_t pixels = static_cast<size_t>(w) * h;
  if (bytes.size() - off != pixels * 3) return std::nullopt;  // truncated entry: treat as a miss
  CompactCoords c;
  c.width = static_cast<int>(w);
  c.height = static_cast<int>(h);
  c.depth.resize(pixels);
  std::memcpy(c.depth.data(), bytes.data() + off, pixels * 2);
  c.offset.assign(bytes.begin() + static_cast<std::ptrdiff_t>(off + pixels * 2), bytes.end());
  return c;
}

std::optional<CompactCoords> CoordinateCache::get(const fs::path& relative, const std::string& key) const {
  if (!enabled()) return std::nullopt;
  fs::path path = root_ / relative;
  std::error_code ec;
  if (!fs::exists(path, ec)) return std::nullopt;
  try {
    return parse(read_file_bytes(path), key);
  } catch (const Error&) {
    return std::nullopt;
  }
}

void CoordinateCache::put(const fs::path& relative, const std::string& key, const CompactCoords& coords) const {
  if (!enabled()) return;
  const size_t pixels = static_cast<size_t>(coords.width) * coords.height;
  CV_Assert(coords.depth.size() == pixels && coords.offset.size() == pixels);
  std::vector<uint8_t> out(kMagic, kMagic + 4);
  auto put_u32 = [&](uint32_t v) {
    uint8_t b[4];
    std::memcpy(b, &v, 4);
    out.insert(out.end(), b, b + 4);
  };
  put_u32(kVersion);
  put_u32(static_cast<uint32_t>(key.size()));
  out.insert(out.end(), key.begin(), key.end());
  put_u32(static_cast<uint32_t>(coords.width));
  put_u32(static_cast<uint32_t>(coords.height));
  const auto* depth = reinterpret_cast<const uint8_t*>(coords.depth.data());
  out.insert(out.end(), depth, depth + pixels * 2);
  out.insert(out.end(), coords.offset.begin(), coords.offset.end());
  try {
    write_file_atomic(root_ / relative, out.data(), out.size());
  } catch (const Error& e) {
    if (!disabled_->exchange(true)) log_warn("coordinate cache disabled: ", e.what());
  }
}

}  // namespace scr
