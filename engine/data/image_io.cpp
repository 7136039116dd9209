#include "data/image_io.h"

#include <png.h>
#include <stb_image.h>
#include <zlib.h>

#include <cctype>
#include <csetjmp>
#include <cstdio>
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

bool is_png(const uint8_t* data, size_t size) {
  static const uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  return size >= 8 && std::memcmp(data, kSignature, 8) == 0;
}

bool is_jpeg(const uint8_t* data, size_t size) { return size >= 2 && data[0] == 0xFF && data[1] == 0xD8; }

// stb_image decodes GIF, BMP, PSD, TGA, HDR, PIC and PNM too; a colour image here is PNG or JPEG, told by
// the signature before stb sees the bytes (so none of its other decoders is reachable).
void check_signature(const uint8_t* data, size_t size, bool jpeg_too, const std::string& name) {
  if (is_png(data, size) || (jpeg_too && is_jpeg(data, size))) return;
  fail(name, jpeg_too ? "not a PNG or JPEG file (no PNG signature, no JPEG start marker)"
                      : "not a PNG file (no PNG signature)");
}

// stb_image allocates a PNG chunk's length as its header says before it reads the chunk (a 294-byte file
// whose IDAT claims 1.2 GB took 1.2 GB and 3 s; fuzzing found it): every chunk up to IEND must lie inside the
// file, checked here first.
void check_png_chunks(const uint8_t* d, size_t n, const std::string& name) {
  size_t p = 8;  // after the signature
  while (p < n) {
    if (n - p < 12) fail(name, "truncated PNG: a chunk header is cut at byte " + std::to_string(p));
    const uint32_t length = uint32_t{d[p]} << 24 | uint32_t{d[p + 1]} << 16 | uint32_t{d[p + 2]} << 8 | d[p + 3];
    const std::string type(reinterpret_cast<const char*>(d + p + 4), 4);
    if (length > n - p - 12) {
      std::string shown;
      for (char c : type) shown += std::isalpha(static_cast<unsigned char>(c)) ? c : '?';
      fail(name, "truncated PNG: chunk '" + shown + "' of " + std::to_string(length) +
                     " bytes runs past the end of "
                     "the file (" +
                     std::to_string(n) + " bytes)");
    }
    if (type == "IEND") return;
    p += 12 + length;
  }
}

// Two faults of stb_image 2.27 (Debian bookworm's) in a JPEG's Huffman tables, both found by fuzzing and both
// checked by stb 2.28: a DHT table of more than 256 codes makes it write past the table, and a scan that
// uses a table no DHT defined makes it decode with uninitialised memory (an index of -16706771). The marker
// segments are walked here as stb reads them, so that either is refused before stb builds or uses the table.
void check_jpeg_huffman_tables(const uint8_t* d, size_t n, const std::string& name) {
  auto byte = [&](size_t i) -> unsigned { return i < n ? d[i] : 0u; };  // stb reads 0 past the end
  bool progressive = false;
  bool defined[2][4] = {};  // [DC, AC][table 0-3]: defined by a DHT segment so far
  size_t p = 2;             // after the start marker FF D8
  while (p + 1 < n) {
    if (d[p] != 0xFF || d[p + 1] == 0xFF || d[p + 1] == 0x00 || d[p + 1] == 0x01 ||
        (d[p + 1] >= 0xD0 && d[p + 1] <= 0xD8)) {
      ++p;  // entropy-coded data, fill bytes, stuffing, restart markers: no segment
      continue;
    }
    const unsigned marker = d[p + 1];
    if (marker == 0xD9) return;  // end of image
    const size_t length = byte(p + 2) << 8 | byte(p + 3);
    if (marker == 0xC2) progressive = true;
    if (marker == 0xC4) {
      // As stbi__process_marker: tables one after another while the segment's length lasts.
      long left = static_cast<long>(length) - 2;
      size_t q = p + 4;
      while (left > 0) {
        const unsigned kind = byte(q) >> 4, slot = byte(q) & 15;
        if (kind > 1 || slot > 3) return;  // stb refuses the segment
        unsigned codes = 0;
        for (size_t i = 1; i <= 16; ++i) codes += byte(q + i);
        if (codes > 256)
          fail(name, "corrupt JPEG: a Huffman table (DHT) of " + std::to_string(codes) + " codes (at most 256)");
        defined[kind][slot] = true;
        q += 17 + codes;
        left -= 17 + static_cast<long>(codes);
      }
      if (left != 0) return;  // stb refuses the segment here
    }
    if (marker == 0xDA) {
      // Start of scan: Ns components, each (id, DC table << 4 | AC table), then Ss, Se, Ah << 4 | Al. A
      // baseline scan decodes with both tables; a progressive one with the DC table in a first DC scan
      // (Ss = 0, Ah = 0) and the AC table in an AC scan (Ss > 0) only (stbi__parse_entropy_coded_data).
      const size_t components = byte(p + 4);
      const unsigned first = byte(p + 5 + 2 * components), refine = byte(p + 7 + 2 * components) >> 4;
      const bool dc = !progressive || (first == 0 && refine == 0), ac = !progressive || first > 0;
      for (size_t c = 0; c < components; ++c) {
        const unsigned tables = byte(p + 6 + 2 * c), dc_table = tables >> 4, ac_table = tables & 15;
        if (dc_table > 3 || ac_table > 3) return;  // stb refuses the scan
        if ((dc && !defined[0][dc_table]) || (ac && !defined[1][ac_table]))
          fail(name,
               "corrupt JPEG: a scan uses Huffman table " +
                   (dc && !defined[0][dc_table] ? "DC " + std::to_string(dc_table) : "AC " + std::to_string(ac_table)) +
                   ", which no DHT segment before it defines");
      }
    }
    p += 2 + length;
  }
}

// The header's size within kMaxImageSide (stb_image parses the header only).
void check_dimensions(const uint8_t* data, size_t size, const std::string& name) {
  int w = 0, h = 0, n = 0;
  if (!stbi_info_from_memory(data, static_cast<int>(size), &w, &h, &n))
    fail(name, "cannot decode image (" + stb_reason() + "); truncated or corrupt?");
  if (w > kMaxImageSide || h > kMaxImageSide || int64_t{w} * h > kMaxImagePixels)
    fail(name, "image of " + std::to_string(w) + " x " + std::to_string(h) + " pixels: larger than " +
                   std::to_string(kMaxImageSide) + " pixels a side or " + std::to_string(kMaxImagePixels) +
                   " pixels (corrupt?)");
}

// libpng reports errors through a callback that must not return: it keeps the message and longjmps back into
// png_encode_rows. Nothing with a destructor lives in that function's frame, so the jump skips no cleanup.
struct PngWriteState {
  std::vector<uint8_t>* out = nullptr;
  char error[256] = "";
  char warning[256] = "";  // the last one: libpng warns first with the reason for some errors
};

void png_on_error(png_structp png, png_const_charp message) {
  auto* state = static_cast<PngWriteState*>(png_get_error_ptr(png));
  std::snprintf(state->error, sizeof state->error, "%s", message ? message : "unknown libpng error");
  png_longjmp(png, 1);
}

void png_on_warning(png_structp png, png_const_charp message) {
  auto* state = static_cast<PngWriteState*>(png_get_error_ptr(png));
  std::snprintf(state->warning, sizeof state->warning, "%s", message ? message : "");
}

void png_on_write(png_structp png, png_bytep data, png_size_t size) {
  auto* state = static_cast<PngWriteState*>(png_get_io_ptr(png));
  bool ok = true;
  try {
    state->out->insert(state->out->end(), data, data + size);
  } catch (...) {  // no C++ exception may cross libpng's C frames
    ok = false;
  }
  if (!ok) png_error(png, "out of memory");
}

void png_on_flush(png_structp) {}

// Returns false (with state.error set) when libpng fails.
bool png_encode_rows(png_structp png, png_infop info, const cv::Mat& image, int compression_level,
                     PngWriteState& state) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_write_fn(png, &state, png_on_write, png_on_flush);
  const int channels = image.channels();
  const int bit_depth = image.depth() == CV_16U ? 16 : 8;
  const int color_type = channels == 1 ? PNG_COLOR_TYPE_GRAY : channels == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_RGBA;
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.cols), static_cast<png_uint_32>(image.rows), bit_depth,
               color_type, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  if (compression_level < 0 && bit_depth == 8) {
    // cv::imwrite's default: the Sub filter on every row, zlib's fastest level with run-length matching.
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
    png_set_compression_level(png, Z_BEST_SPEED);
    png_set_compression_strategy(png, Z_RLE);
  } else if (compression_level < 0) {
    // 16-bit: a filtered sample is two bytes, whose repeats run-length matching cannot find (cv::imwrite's
    // default writes a 7-Scenes depth frame 19 % larger than this); the Paeth filter, which predicts a smooth
    // surface from three neighbours, with zlib's fastest level and its default matching.
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_PAETH);
    png_set_compression_level(png, Z_BEST_SPEED);
  } else {
    png_set_compression_level(png, compression_level);  // libpng's adaptive filter choice per row
  }
  png_write_info(png, info);
  const uint16_t one = 1;
  if (bit_depth == 16 && *reinterpret_cast<const uint8_t*>(&one) == 1) png_set_swap(png);  // PNG is big-endian
  for (int y = 0; y < image.rows; ++y) png_write_row(png, image.ptr<uint8_t>(y));
  png_write_end(png, info);
  return true;
}

}  // namespace

cv::Mat decode_color_image(const uint8_t* data, size_t size, const std::string& name) {
  check_size(size, name);
  check_signature(data, size, /*jpeg_too=*/true, name);
  if (is_png(data, size)) check_png_chunks(data, size, name);
  if (is_jpeg(data, size)) check_jpeg_huffman_tables(data, size, name);
  check_dimensions(data, size, name);
  int w = 0, h = 0, n = 0;
  std::unique_ptr<uint8_t, StbFree> pixels(stbi_load_from_memory(data, static_cast<int>(size), &w, &h, &n, 3));
  if (!pixels) fail(name, "cannot decode image (" + stb_reason() + "); truncated or not a PNG/JPEG?");
  cv::Mat image(h, w, CV_8UC3);
  std::memcpy(image.data, pixels.get(), static_cast<size_t>(w) * h * 3);
  return image;
}

cv::Mat decode_depth_image(const uint8_t* data, size_t size, const std::string& name) {
  check_size(size, name);
  check_signature(data, size, /*jpeg_too=*/false, name);
  check_png_chunks(data, size, name);
  check_dimensions(data, size, name);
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
  const int channels = image.channels();
  const int depth = image.depth();
  if (!((depth == CV_8U && (channels == 1 || channels == 3 || channels == 4)) || (depth == CV_16U && channels == 1)))
    throw Error("encode_png: unsupported image type (need 8-bit grey/RGB/RGBA or 16-bit grey)");
  if (compression_level < -1 || compression_level > 9)
    throw Error("encode_png: compression level " + std::to_string(compression_level) +
                " is not -1 (the fast default) or 0..9");
  if (image.empty()) throw Error("encode_png: the image is empty (a PNG has at least one pixel)");
  std::vector<uint8_t> out;
  out.reserve(image.total() * image.elemSize() / 2);
  PngWriteState state;
  state.out = &out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &state, png_on_error, png_on_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    throw Error("encode_png: cannot create libpng's write structures");
  }
  const bool ok = png_encode_rows(png, info, image, compression_level, state);
  png_destroy_write_struct(&png, &info);
  if (!ok)
    throw Error(std::string("encode_png: libpng: ") + state.error +
                (state.warning[0] ? std::string(" (") + state.warning + ")" : std::string()));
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
