// The text files of a 12-Scenes scene (Valentin et al., "Learning to Navigate the Energy Landscape", 3DV 2016):
// info.txt, "key = value" lines, of which the reader uses m_colorWidth, m_colorHeight, m_depthWidth,
// m_depthHeight, m_depthShift (depth PNG units per metre) and m_calibrationColorIntrinsic /
// m_calibrationDepthIntrinsic (4x4 matrices, 16 numbers row by row: fx 0 cx 0  0 fy cy 0  0 0 1 0  0 0 0 1);
// and split.txt, lines "sequenceK [frames=N]": consecutive ranges of the scene's frames in order, of which the
// first is the test split (as DSAC* and the pseudo ground truth of Brachmann et al. read it).
#pragma once

#include <string>
#include <vector>

#include "geometry/camera.h"

namespace scr {

struct TwelveScenesInfo {
  PinholeCamera color, depth;  // at the images' resolutions
  double depth_shift = 1000;   // m_depthShift: depth PNG units per metre (default 1000: millimetres)
  // m_calibrationColorExtrinsic / m_calibrationDepthExtrinsic are the identity in 12-Scenes; a file where one is
  // not holds its key here (the reader warns: it takes the two cameras to share one pose).
  std::vector<std::string> non_identity_extrinsics;
};

// Throws scr::Error("<name>:<line>: ...") for a malformed line and "<name>: ..." for a missing key.
TwelveScenesInfo parse_twelve_scenes_info(const std::string& text, const std::string& name);
// The frame counts N of split.txt's lines, in order (at least one line). Throws scr::Error("<name>:<line>: ...").
std::vector<int> parse_twelve_scenes_split(const std::string& text, const std::string& name);

}  // namespace scr
