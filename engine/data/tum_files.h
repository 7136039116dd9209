// The text files of a TUM RGB-D sequence (Sturm et al., IROS 2012): rgb.txt and depth.txt ("timestamp filename"
// lines), groundtruth.txt ("timestamp tx ty tz qx qy qz qw": the colour camera's optical centre and orientation
// in the motion-capture world, i.e. world_from_cam), '#' comments; the association of two timestamp lists by
// the rule of the dataset's associate.py; and the published colour intrinsics of its three Kinects.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "geometry/camera.h"
#include "geometry/rigid.h"

namespace scr {

struct TumStampedFile {
  double time = 0;   // seconds since the Unix epoch
  std::string file;  // relative to the sequence folder, e.g. "rgb/1305031102.175304.png"
  int line = 0;
};
struct TumPose {
  double time = 0;
  Rigid3 world_from_cam;  // the colour camera; the quaternion normalised
  int line = 0;
};

// Throw scr::Error("<name>:<line>: ...") for a malformed line.
std::vector<TumStampedFile> parse_tum_file_list(const std::string& text, const std::string& name);
std::vector<TumPose> parse_tum_trajectory(const std::string& text, const std::string& name);

// associate.py's rule: every pair (i, j) with |a[i] - b[j]| < max_difference_s is a candidate; candidates are
// taken in order of increasing difference (then a[i], then b[j]), each index at most once. Returns the pairs
// (index into a, index into b) sorted by a's time. Neither list needs to be sorted.
std::vector<std::pair<int, int>> associate_timestamps(const std::vector<double>& a, const std::vector<double>& b,
                                                      double max_difference_s = 0.02);

// The colour camera of the sequence named `folder_name` ("rgbd_dataset_freiburg1_xyz": the "freiburgN" or "fr"N
// in it): the calibrated intrinsics TUM publishes, 640x480: freiburg1 fx 517.3 fy 516.5 cx 318.6 cy 255.3,
// freiburg2 520.9 521.0 325.1 249.7, freiburg3 535.4 539.2 320.1 247.6 (distortion not modelled; freiburg3's
// images are undistorted already). nullopt when the name tells none.
std::optional<PinholeCamera> tum_camera_for(const std::string& folder_name);
// The dataset's default for the rest (ROS / OpenNI): fx = fy = 525, cx 319.5, cy 239.5, 640x480.
PinholeCamera tum_default_camera();
// TUM depth PNGs: 5000 units per metre.
constexpr double kTumDepthUnitM = 1.0 / 5000;

}  // namespace scr
