// NumPy .npy files (format 1.0, little-endian): float32 H x W x C images with NaN where invalid, the format
// of `scr coords` and `scr augment` (np.load(path) gives an array of shape (H, W, 3)).
#pragma once

#include <opencv2/core.hpp>

#include "core/fs.h"

namespace scr {

// Writes a CV_32FC1 / CV_32FC3 image as float32 with shape (H, W) or (H, W, C).
void write_npy(const fs::path& path, const cv::Mat& image);
// Reads what write_npy writes (float32, C order, 2 or 3 dimensions, at most 4 channels).
cv::Mat read_npy(const fs::path& path);

}  // namespace scr
