#include "data/npy.h"

#include <cstring>
#include <regex>
#include <sstream>

#include "core/error.h"

namespace scr {

void write_npy(const fs::path& path, const cv::Mat& image) {
  if (image.depth() != CV_32F) fail(path.string(), "write_npy needs a float32 image");
  std::ostringstream header;
  header << "{'descr': '<f4', 'fortran_order': False, 'shape': (" << image.rows << ", " << image.cols;
  if (image.channels() > 1) header << ", " << image.channels();
  header << "), }";
  std::string h = header.str();
  // magic(6) + version(2) + header_len(2) + header, padded with spaces to a multiple of 64, ending in '\n'.
  size_t total = 10 + h.size() + 1;
  h += std::string((64 - total % 64) % 64, ' ');
  h += '\n';
  std::vector<uint8_t> out = {0x93, 'N', 'U', 'M', 'P', 'Y', 1, 0};
  out.push_back(static_cast<uint8_t>(h.size() & 0xff));
  out.push_back(static_cast<uint8_t>(h.size() >> 8));
  out.insert(out.end(), h.begin(), h.end());
  size_t row_bytes = static_cast<size_t>(image.cols) * image.channels() * sizeof(float);
  size_t offset = out.size();
  out.resize(offset + row_bytes * image.rows);
  for (int y = 0; y < image.rows; ++y) std::memcpy(out.data() + offset + y * row_bytes, image.ptr(y), row_bytes);
  write_file_atomic(path, out.data(), out.size());
}

cv::Mat read_npy(const fs::path& path) {
  std::vector<uint8_t> bytes = read_file_bytes(path);
  if (bytes.size() < 10 || std::memcmp(bytes.data(), "\x93NUMPY", 6) != 0) fail(path.string(), "not a .npy file");
  size_t header_len = bytes[8] | (bytes[9] << 8);
  if (bytes[6] != 1 || 10 + header_len > bytes.size()) fail(path.string(), "unsupported or truncated .npy header");
  std::string header(bytes.begin() + 10, bytes.begin() + 10 + header_len);
  if (header.find("'<f4'") == std::string::npos) fail(path.string(), "only float32 (<f4) .npy files are supported");
  if (header.find("'fortran_order': False") == std::string::npos)
    fail(path.string(), "Fortran-order .npy not supported");
  std::smatch m;
  if (!std::regex_search(header, m, std::regex(R"(\((\d+),\s*(\d+)(?:,\s*(\d+))?,?\s*\))")))
    fail(path.string(), "cannot parse .npy shape");
  int rows = std::stoi(m[1]);
  int cols = std::stoi(m[2]);
  int channels = m[3].matched ? std::stoi(m[3]) : 1;
  if (channels < 1 || channels > 4) fail(path.string(), "unsupported channel count " + std::to_string(channels));
  size_t data_bytes = static_cast<size_t>(rows) * cols * channels * sizeof(float);
  if (10 + header_len + data_bytes != bytes.size())
    fail(path.string(), "size does not match the .npy shape (truncated?)");
  cv::Mat image(rows, cols, CV_32FC(channels));
  std::memcpy(image.data, bytes.data() + 10 + header_len, data_bytes);
  return image;
}

}  // namespace scr
