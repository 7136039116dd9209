// Image files without OpenCV's imgcodecs (whose Debian package pulls in GDAL: docs/architecture.md): PNG / JPEG
// decoding with stb_image (8- and 16-bit), PNG encoding with libpng, as imgcodecs itself does (8-bit grey / RGB /
// RGBA and 16-bit grey, which stb_image_write cannot do). Images are cv::Mat: colour is CV_8UC3 in RGB order (not
// OpenCV's BGR), depth is CV_16UC1.
#pragma once

#include <opencv2/core.hpp>

#include "core/fs.h"

namespace scr {

// Images wider or taller than kMaxImageSide or of more than kMaxImagePixels pixels (8192 x 8192) are refused
// from their header, before decoding: stb_image allocates what a header claims up to 2^30 bytes of pixels (a
// 242-byte PNG claiming 16000 x 16000 RGBA pixels took 1.9 GB before "not enough pixels"). The scene config's
// image sizes have the same bound a side.
constexpr int kMaxImageSide = 16384;
constexpr int64_t kMaxImagePixels = int64_t{1} << 26;

// Decodes a colour image (PNG or JPEG; grey or RGBA are converted) to CV_8UC3 RGB.
cv::Mat read_color_image(const fs::path& path);
// Decodes a 16-bit single-channel PNG to CV_16UC1; an 8-bit or multi-channel file is an error. Files in other
// formats than these are refused by their signature (the decoder, stb_image, knows more).
cv::Mat read_depth_image(const fs::path& path);
// In-memory variants; `name` is used in error messages.
cv::Mat decode_color_image(const uint8_t* data, size_t size, const std::string& name);
cv::Mat decode_depth_image(const uint8_t* data, size_t size, const std::string& name);

// Encodes CV_8UC1 / CV_8UC3 (RGB) / CV_8UC4 (RGBA) / CV_16UC1 as PNG; 16-bit samples are written exactly.
// compression_level -1 (default, fast): for 8 bits cv::imwrite's default, the Sub row filter with zlib level 1
// and run-length matching; for 16 bits the Paeth filter with zlib level 1. 0..9: libpng's adaptive row filters
// with that zlib level, as cv::imwrite with IMWRITE_PNG_COMPRESSION (smaller and slower as it rises). Sizes and
// times on a 7-Scenes frame: docs/benchmarks.md ("PNG writer"). Throws scr::Error.
std::vector<uint8_t> encode_png(const cv::Mat& image, int compression_level = -1);
void write_png(const fs::path& path, const cv::Mat& image, int compression_level = -1);

}  // namespace scr
