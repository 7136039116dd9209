// Internal to engine/augment: the checks every warp makes on its input frame.
#pragma once

#include <cmath>
#include <string>

#include "core/error.h"
#include "data/frame.h"

namespace scr {

// Throws scr::Error("<where>: ...") unless colour is CV_8UC3, coords CV_32FC3 and mask CV_8UC1, all of one
// non-empty size that the camera's width and height match.
inline void check_augment_input(const Frame& f, const std::string& where) {
  if (f.color.empty() || f.color.type() != CV_8UC3) fail(where, "colour image must be a non-empty CV_8UC3 (RGB)");
  if (f.coords.type() != CV_32FC3 || f.coords.size() != f.color.size())
    fail(where, "scene coordinates must be CV_32FC3 of the colour image's size");
  if (f.mask.type() != CV_8UC1 || f.mask.size() != f.color.size())
    fail(where, "mask must be CV_8UC1 of the colour image's size");
  if (f.camera.width != f.color.cols || f.camera.height != f.color.rows)
    fail(where, "camera is " + std::to_string(f.camera.width) + "x" + std::to_string(f.camera.height) +
                    " but the images are " + std::to_string(f.color.cols) + "x" + std::to_string(f.color.rows));
}

// A source pixel counts as valid when its mask is set and all three coordinates are finite.
inline bool is_valid_point(const float* p) { return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]); }

}  // namespace scr
