#include "geometry/camera.h"

namespace scr {

PinholeCamera PinholeCamera::scaled_to(int new_width, int new_height) const {
  double sx = static_cast<double>(new_width) / width;
  double sy = static_cast<double>(new_height) / height;
  PinholeCamera c;
  c.width = new_width;
  c.height = new_height;
  c.fx = fx * sx;
  c.fy = fy * sy;
  c.cx = scale_pixel_coordinate(cx, sx);
  c.cy = scale_pixel_coordinate(cy, sy);
  return c;
}

}  // namespace scr
