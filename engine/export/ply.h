// Point clouds as PLY files (format binary_little_endian 1.0): one element "vertex" with float x, y, z (world
// frame, metres) and uchar red, green, blue - the layout MeshLab, Open3D, CloudCompare and PCL read as a
// coloured cloud.
#pragma once

#include <string>
#include <vector>

#include "core/fs.h"
#include "export/point_cloud.h"

namespace scr {

// The whole file: header (a "comment" line per entry of `comments`; line breaks in them become spaces) and
// 15 bytes per point.
std::string format_ply(const PointCloud& cloud, const std::vector<std::string>& comments = {});
// The comment lines scr's cloud files carry (`scr export cloud` and the Studio write the same): "scr: <what>",
// "scene: <scene name>", "world frame, metres".
std::vector<std::string> cloud_comments(const std::string& scene_name, const std::string& what);

// format_ply written atomically (temporary file, then rename; parent folders created).
void write_ply(const fs::path& path, const PointCloud& cloud, const std::vector<std::string>& comments = {});

}  // namespace scr
