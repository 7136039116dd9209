// The small text files of a 7-Scenes scene: pose files (4x4 camera-to-world, metres) and split files
// (lines "sequenceN" meaning folder seq-0N). Spaces, tabs, CRLF, blank lines, '#' comments and a leading UTF-8
// byte order mark are accepted.
#pragma once

#include <string>
#include <vector>

#include "core/fs.h"
#include "geometry/camera.h"
#include "geometry/rigid.h"

namespace scr {

struct PoseFileOptions {
  // Rotations whose singular values are off 1 by at most this are accepted and replaced by the nearest
  // rotation (7-Scenes' own are off by ~2e-4); beyond it the file is rejected.
  double max_orthonormality_error = 2e-3;
};

// A pose's translation beyond this (metres, each coordinate) is not a camera pose: rejected (1e300 would give
// infinite scene coordinates). 7-Scenes' rooms span a few metres.
constexpr double kMaxPoseTranslationM = 1e6;

// Parses "16 numbers, row-major, last row 0 0 0 1" into world_from_cam: every entry finite, the rotation within
// options' tolerance, |t| <= kMaxPoseTranslationM. The rotation r is replaced by the nearest rotation R and the
// translation t by R r^-1 t, so that cam_from_world's translation is the raw matrix inverse's (-r^-1 t), as the
// field's DSLAM pseudo ground truth has it (docs/data.md); the camera centre moves by |t| times r's distance from
// a rotation (7-Scenes: up to ~1e-4 m). `name` is used in errors ("<name>:<line>: ..." where the
// problem has a line).
Rigid3 parse_pose_text(const std::string& text, const std::string& name, const PoseFileOptions& options = {});
Rigid3 read_pose_file(const fs::path& path, const PoseFileOptions& options = {});
// Writes the 4x4 matrix in 7-Scenes' layout (tab-separated rows, 17 significant digits, LF).
std::string format_pose_text(const Rigid3& world_from_cam);
void write_pose_file(const fs::path& path, const Rigid3& world_from_cam);

// Parses a split file into sequence folder names ("sequence1" -> "seq-01"). Throws if a line is not of the
// form sequenceN, or if the file names no sequence.
std::vector<std::string> parse_split_text(const std::string& text, const std::string& name);
std::vector<std::string> read_split_file(const fs::path& path);
std::string sequence_folder_name(int sequence_number);  // 1 -> "seq-01"

// A frame's intrinsics file (frame-NNNNNN.intrinsics.txt, scene_config.h): "fx fy cx cy", pixels at the colour
// image's size; text after the four numbers is ignored. Returns `base` with the four replaced. Focal lengths
// must lie in [1, 1e6] px and the principal point in [-1e5, 1e5] px (a scene config camera's bounds). Errors
// begin with `name`.
PinholeCamera parse_intrinsics_text(const std::string& text, const std::string& name, PinholeCamera base);

}  // namespace scr
