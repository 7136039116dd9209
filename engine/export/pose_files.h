// Camera poses in the files of other tools: TUM RGB-D trajectories (evo, the TUM benchmark scripts) and
// COLMAP's text model (cameras.txt, images.txt, points3D.txt). The third format, the visloc pose file of the
// 7-Scenes pseudo-ground-truth evaluation, is eval/report.h's; eval's write_pose_files writes all three.
// Rotations are taken to the nearest rotation (SVD) before they become quaternions, so a pose file's
// quaternion is a unit one even for a slightly non-orthonormal matrix (7-Scenes' files are off by ~2e-4).
#pragma once

#include <string>
#include <vector>

#include "core/fs.h"
#include "data/scene.h"
#include "geometry/camera.h"
#include "geometry/rigid.h"

namespace scr {

// One posed image, as the pose files need it.
struct PosedImage {
  std::string name;        // e.g. "seq-02/frame-000190.color.png" (COLMAP's NAME, the visloc file's name)
  std::string trajectory;  // the sequence it belongs to, e.g. "seq-02": a TUM file holds one trajectory
  double timestamp = 0;    // TUM's time stamp: the frame number (7-Scenes records no time; see docs/exports.md)
  Rigid3 world_from_cam;   // camera-to-world
  PinholeCamera camera;    // the image's intrinsics (pixel centres at integer coordinates, camera.h)
};

// A scene frame: name "<sequence>/<colour file name>" (the name scr eval's poses.txt gives it), trajectory
// its sequence, time stamp its frame number, camera scene.full_camera(id).
PosedImage posed_scene_frame(const Scene& scene, const FrameId& id, const Rigid3& world_from_cam);
// An image file given by path (scr localize): the name is `image` as given; a file named like a frame of a
// sequence folder (".../seq-03/frame-000005.color.png") gets trajectory "seq-03" and time stamp 5, any
// other file trajectory "images" and time stamp `index` (its place among the images localised).
PosedImage posed_image_file(const fs::path& image, int index, const Rigid3& world_from_cam,
                            const PinholeCamera& camera);

// TUM trajectory: a '#' header, then per pose "timestamp tx ty tz qx qy qz qw" with (t, q) = world_from_cam
// (the camera's centre and orientation in the world), in the given order. 6 decimals for the time stamp,
// 9 for the rest.
std::string format_tum_trajectory(const std::vector<PosedImage>& poses);
// One TUM file per trajectory: <dir>/<trajectory><suffix> (trajectories in order of first appearance, poses
// in the given order; none for no poses). Creates dir; returns the files written.
std::vector<fs::path> write_tum_trajectories(const fs::path& dir, const std::vector<PosedImage>& poses,
                                             const std::string& suffix = ".txt");

// COLMAP's text model (its ReadText / `colmap model_converter` read it; 0 3D points, so it is a set of posed
// cameras, e.g. for point_triangulator):
//  cameras.txt  "CAMERA_ID PINHOLE WIDTH HEIGHT fx fy cx cy", one camera per distinct size and intrinsics, ids
//               from 1 in order of first use; cx, cy + 0.5 (COLMAP puts the first pixel's centre at (0.5, 0.5),
//               scr at (0, 0));
//  images.txt   "IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME" with (q, t) = cam_from_world (world-to-camera,
//               qw >= 0), ids from 1 in the given order, each followed by an empty line (no 2D points);
//  points3D.txt its header only.
// A name with white space cannot be written (COLMAP splits the line at spaces): scr::Error naming it.
struct ColmapTextModel {
  std::string cameras, images, points3d;
};
ColmapTextModel format_colmap_model(const std::vector<PosedImage>& poses);
// Writes <dir>/cameras.txt, images.txt, points3D.txt (creates dir); returns the files written.
std::vector<fs::path> write_colmap_model(const fs::path& dir, const std::vector<PosedImage>& poses);

// Which pose files a command writes (--poses-format): a comma-separated list of visloc, tum, colmap, or all.
struct PoseFormats {
  bool visloc = true;  // poses.txt (eval/report.h), what scr eval / localize --out wrote before
  bool tum = false;
  bool colmap = false;
  // Throws scr::Error("--poses-format: ...") on an empty list or an unknown name.
  static PoseFormats parse(const std::string& list);
};

}  // namespace scr
