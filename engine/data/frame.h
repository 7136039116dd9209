// The plain data every later module works on: one frame of a scene at one resolution, with its scene
// coordinate image (the network's target, "ground truth" from depth + pose).
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "geometry/camera.h"
#include "geometry/rigid.h"

namespace scr {

// "seq-01/frame-000150": the sequence folder and the frame number as in the file names (7-Scenes; 12-Scenes'
// frames are "data/frame-000012"; TUM RGB-D's are numbered in time order as "rgb/frame-000012").
struct FrameId {
  std::string sequence;
  int number = 0;

  std::string name() const;  // "seq-01/frame-000150"
  std::string stem() const;  // "frame-000150"
  // Parses "SEQUENCE/frame-000150" (also "seq-01/frame-000150.color.png" and a bare sequence number "1/150",
  // meaning seq-01/frame-000150).
  static FrameId parse(const std::string& text);
  bool operator==(const FrameId& o) const { return sequence == o.sequence && number == o.number; }
  bool operator<(const FrameId& o) const { return sequence != o.sequence ? sequence < o.sequence : number < o.number; }
};

struct Frame {
  FrameId id;
  cv::Mat color;          // CV_8UC3, RGB
  cv::Mat coords;         // CV_32FC3, p_world in metres per colour pixel; NaN where invalid
  cv::Mat mask;           // CV_8UC1, 255 where coords is valid, 0 elsewhere
  PinholeCamera camera;   // the colour camera at this image's resolution
  Rigid3 world_from_cam;  // the colour camera's pose

  int width() const { return color.cols; }
  int height() const { return color.rows; }
  int valid_count() const { return cv::countNonZero(mask); }
};

}  // namespace scr
