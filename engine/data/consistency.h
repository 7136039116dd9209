// Cross-frame checks of ground-truth scene coordinates: does frame A's geometry (and colour) agree with
// frame B's when A's scene points are projected into B with B's pose? The data tests and `scr bench data`
// use it to tell a correct depth registration from a wrong one (geometry alone cannot; colour can).
#pragma once

#include "data/frame.h"

namespace scr {

struct CrossFrameStats {
  int pixels = 0;            // valid pixels of A that project inside B onto a valid pixel of B
  double median_3d_m = 0;    // median |p_world(A) - p_world(B at the projection)|, metres
  double mean_abs_grey = 0;  // mean |grey(A) - grey(B at the projection, bilinear)|, grey levels 0..255
};

// Projects every valid pixel of `a` into `b` (b.camera, b.world_from_cam); pixels behind B or outside it are
// left out. Occluded pixels are not removed: the medians are robust to them, the colour mean is not.
CrossFrameStats cross_frame_consistency(const Frame& a, const Frame& b);

}  // namespace scr
