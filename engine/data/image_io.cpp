#include "data/image_io.h"

#include <stb_image.h>
#include <zlib.h>

#include <cstring>
#include <memory>

#include "core/error.h"

namespace scr {
namespace {

struct StbFree {
  void operator()(void* p) const { stbi_image_free(p); }
};

std::string stb_reason() {
  const char* r = stbi_failure_reason();
  return r ? r : "unknown error";
}

void check_size(size_t size, const std::string& name) {
  if (size == 0) fail(name, "file is empty");
  if (size > static_cast<size_t>(INT32_MAX)) fail(name, "file is too large");
}

void put_u32(std::vector<uint8_t>& out, uint32_t v) {
  out.push_back(static_cast<uint8_t>(v >> 24));
  out.push_back(static_cast<uint8_t>(v >> 16));
  out.push_back(static_cast<uint8_t>(v >> 8));
  out.push_back(static_cast<uint8_t>(v));
}

void put_chunk(std::vector<uint8_t>& out, const char type[4], const uint8_t* data, size_t size) {
  put_u32(out, static_cast<uint32_t>(size));
  size_t start = out.size();
  out.insert(out.end(), type, type + 4);
  if (size) out.insert(out.end(), data, data + size);
  uLong crc = crc32(0L, out.data() + start, static_cast<uInt>(size + 4));
  put_u32(out, static_cast<uint32_t>(crc));
}

}  // namespace

cv::Mat decode_color_image(const uint8_t* data, size_t size, const std::string& name) {
  check_size(size, name);
  int w = 0, h = 0, n = 0;
  std::unique_ptr<uint8_t, StbFree> pixels(stbi_load_from_memory(data, static_cast<int>(size), &w, &h, &n, 3));
  if (!pixels) fail(name, "cannot decode image (" + stb_reason() + "); truncated or not a PNG/JPEG?");
  cv::Mat image(h, w, CV_8UC3);
  std::memcpy(image.data, pixels.get(), static_cast<size_t>(w) * h * 3);
  return image;
}

cv::Mat decode_depth_image(const uint8_t* data, size_t size, const std::string& name) {
  check_size(size, name);
  int sz = static_cast<int>(size);
  if (!stbi_is_16_bit_from_memory(data, sz)) {
    int w = 0, h = 0, n = 0;
    if (!stbi_info_from_memory(data, sz, &w, &h, &n))
      fail(name, "cannot decode image (" + stb_reason() + "); truncated or not a PNG?");
    fail(name, "depth must be a 16-bit single-channel PNG (millimetres); this file is 8-bit");
  }
  int w = 0, h = 0, n = 0;
  std::unique_ptr<uint16_t, StbFree> pixels(stbi_load_16_from_memory(data, sz, &w, &h, &n, 1));
  if (!pixels) fail(name, "cannot decode depth image (" + stb_reason() + "); truncated or corrupt?");
  if (n != 1) fail(name, "depth must be single-channel, found " + std::to_string(n) + " channels");
  cv::Mat image(h, w, CV_16UC1);
  std::memcpy(image.data, pixels.get(), static_cast<size_t>(w) * h * 2);
  return image;
}

cv::Mat read_color_image(const fs::path& path) {
  std::vector<uint8_t> bytes = read_file_bytes(path);
  return decode_color_image(bytes.data(), bytes.size(), path.string());
}

cv::Mat read_depth_image(const fs::path& path) {
  std::vector<uint8_t> bytes = read_file_bytes(path);
  return decode_depth_image(bytes.data(), bytes.size(), path.string());
}

std::vector<uint8_t> encode_png(const cv::Mat& image, int compression_level) {
  int channels = image.channels();
  int depth = image.depth();
  if (!((depth == CV_8U && (channels == 1 || channels == 3 || channels == 4)) || (depth == CV_16U && channels == 1)))
    throw Error("encode_png: unsupported image type (need 8-bit grey/RGB/RGBA or 16-bit grey)");
  const int bytes_per_sample = depth == CV_16U ? 2 : 1;
  const size_t row_bytes = static_cast<size_t>(image.cols) * channels * bytes_per_sample;
  // Filter type 0 (none) per row; 16-bit samples are big-endian in PNG.
  std::vector<uint8_t> raw((row_bytes + 1) * image.rows);
  for (int y = 0; y < image.rows; ++y) {
    uint8_t* dst = raw.data() + y * (row_bytes + 1);
    dst[0] = 0;
    if (depth == CV_16U) {
      const uint16_t* src = image.ptr<uint16_t>(y);
      for (int x = 0; x < image.cols; ++x) {
        dst[1 + 2 * x] = static_cast<uint8_t>(src[x] >> 8);
        dst[2 + 2 * x] = static_cast<uint8_t>(src[x] & 0xff);
      }
    } else {
      std::memcpy(dst + 1, image.ptr<uint8_t>(y), row_bytes);
    }
  }
  uLongf compressed_size = compressBound(static_cast<uLong>(raw.size()));
  std::vector<uint8_t> compressed(compressed_size);
  if (compress2(compressed.data(), &compressed_size, raw.data(), static_cast<uLong>(raw.size()), compression_level) !=
      Z_OK)
    throw Error("encode_png: zlib compression failed");

  std::vector<uint8_t> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  std::vector<uint8_t> ihdr;
  put_u32(ihdr, static_cast<uint32_t>(image.cols));
  put_u32(ihdr, static_cast<uint32_t>(image.rows));
  ihdr.push_back(static_cast<uint8_t>(8 * bytes_per_sample));
  ihdr.push_back(channels == 1 ? 0 : channels == 3 ? 2 : 6);  // grey, RGB, RGBA
  ihdr.push_back(0);                                          // deflate
  ihdr.push_back(0);                                          // adaptive filtering
  ihdr.push_back(0);                                          // no interlace
  put_chunk(out, "IHDR", ihdr.data(), ihdr.size());
  put_chunk(out, "IDAT", compressed.data(), compressed_size);
  put_chunk(out, "IEND", nullptr, 0);
  return out;
}

void write_png(const fs::path& path, const cv::Mat& image, int compression_level) {
  std::vector<uint8_t> png;
  try {
    png = encode_png(image, compression_level);
  } catch (const Error& e) {
    fail(path.string(), e.what());
  }
  write_file_atomic(path, png.data(), png.size());
}

}  // namespace scr
