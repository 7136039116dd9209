#include "data/registration.h"

#include <cmath>
#include <limits>

#include "core/error.h"

namespace scr {

Rigid3 color_world_from_cam(const Rigid3& world_from_file_cam, const SceneConfig& config) {
  if (config.registration == Registration::kNone) return world_from_file_cam;
  return world_from_file_cam * config.color_from_depth.inverse();
}

Rigid3 file_world_from_cam(const Rigid3& world_from_color, const SceneConfig& config) {
  if (config.registration == Registration::kNone) return world_from_color;
  return world_from_color * config.color_from_depth;
}

namespace {

// The depth points projected into `camera`, rounded to the nearest pixel; where several land on one pixel
// the nearest (smallest z) wins. zbuf: CV_32FC1 (+inf where nothing landed); points (if not null): CV_32FC3
// p_cam of the winners.
void splat_depth(const cv::Mat& depth, const PinholeCamera& src, const Rigid3& cam_from_src, float unit,
                 const PinholeCamera& camera, cv::Mat& zbuf, cv::Mat* points) {
  const Eigen::Matrix3f r = cam_from_src.rotation.cast<float>();
  const Eigen::Vector3f t = cam_from_src.translation.cast<float>();
  const float inv_fx = static_cast<float>(1.0 / src.fx), inv_fy = static_cast<float>(1.0 / src.fy);
  const float scx = static_cast<float>(src.cx), scy = static_cast<float>(src.cy);
  const float ofx = static_cast<float>(camera.fx), ofy = static_cast<float>(camera.fy);
  const float ocx = static_cast<float>(camera.cx), ocy = static_cast<float>(camera.cy);
  const int ow = camera.width, oh = camera.height;
  zbuf.create(oh, ow, CV_32FC1);
  zbuf.setTo(cv::Scalar(std::numeric_limits<float>::infinity()));
  if (points) points->create(oh, ow, CV_32FC3);
  for (int v = 0; v < depth.rows; ++v) {
    const uint16_t* drow = depth.ptr<uint16_t>(v);
    const float y_n = (v - scy) * inv_fy;
    for (int u = 0; u < depth.cols; ++u) {
      const uint16_t d = drow[u];
      if (!depth_is_valid(d)) continue;
      const float z = d * unit;
      Eigen::Vector3f p_src((u - scx) * inv_fx * z, y_n * z, z);
      Eigen::Vector3f p = r * p_src + t;
      if (p.z() <= 1e-6f) continue;
      const int iu = static_cast<int>(std::lround(ofx * p.x() / p.z() + ocx));
      const int iv = static_cast<int>(std::lround(ofy * p.y() / p.z() + ocy));
      if (iu < 0 || iv < 0 || iu >= ow || iv >= oh) continue;
      float& zb = zbuf.at<float>(iv, iu);
      if (p.z() < zb) {
        zb = p.z();
        if (points) points->at<cv::Vec3f>(iv, iu) = cv::Vec3f(p.x(), p.y(), p.z());
      }
    }
  }
}

}  // namespace

CoordinateImage compute_scene_coordinates(const cv::Mat& depth, const Rigid3& world_from_file_cam,
                                          const SceneConfig& config, const PinholeCamera& frame_camera,
                                          const PinholeCamera& out_camera) {
  const bool calibrated = config.registration == Registration::kCalibrated;
  const PinholeCamera& src = calibrated ? config.depth : frame_camera;
  if (depth.type() != CV_16UC1) throw Error("depth image must be CV_16UC1");
  if (depth.cols != src.width || depth.rows != src.height)
    throw Error("depth image is " + std::to_string(depth.cols) + "x" + std::to_string(depth.rows) + ", expected " +
                std::to_string(src.width) + "x" + std::to_string(src.height));

  const Rigid3 color_from_src = calibrated ? config.color_from_depth : Rigid3();
  const Rigid3 world_from_color = color_world_from_cam(world_from_file_cam, config);
  const float unit = static_cast<float>(config.depth_unit_m);
  const int ow = out_camera.width, oh = out_camera.height;
  const bool same_camera = ow == frame_camera.width && oh == frame_camera.height && out_camera.fx == frame_camera.fx &&
                           out_camera.fy == frame_camera.fy && out_camera.cx == frame_camera.cx &&
                           out_camera.cy == frame_camera.cy;

  // The depth points' z-buffer in the frame camera at full resolution (with the points where they are the
  // result; at another resolution only their depths are used).
  cv::Mat zbuf, points;
  splat_depth(depth, src, color_from_src, unit, frame_camera, zbuf, same_camera ? &points : nullptr);

  CoordinateImage out;
  out.coords.create(oh, ow, CV_32FC3);
  out.mask.create(oh, ow, CV_8UC1);
  const Eigen::Matrix3d wr = world_from_color.rotation;
  const Eigen::Vector3d wt = world_from_color.translation;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  auto write = [&](int u, int v, const Eigen::Vector3d& p_cam) {
    const Eigen::Vector3d p_world = wr * p_cam + wt;
    out.coords.at<cv::Vec3f>(v, u) =
        cv::Vec3f(static_cast<float>(p_world.x()), static_cast<float>(p_world.y()), static_cast<float>(p_world.z()));
    out.mask.at<uint8_t>(v, u) = 255;
  };
  auto invalid = [&](int u, int v) {
    out.coords.at<cv::Vec3f>(v, u) = cv::Vec3f(nan, nan, nan);
    out.mask.at<uint8_t>(v, u) = 0;
  };
  if (same_camera) {
    for (int v = 0; v < oh; ++v)
      for (int u = 0; u < ow; ++u) {
        if (std::isinf(zbuf.at<float>(v, u))) {
          invalid(u, v);
          continue;
        }
        const cv::Vec3f& p = points.at<cv::Vec3f>(v, u);
        write(u, v, Eigen::Vector3d(p[0], p[1], p[2]));
      }
    return out;
  }
  // Another resolution: the point on each output pixel's centre ray. Its position in the full-resolution
  // image, (x, y), lies between four pixels; where they are all valid and on one surface (depths within
  // kEdgeRatio of each other), the inverse depth is interpolated bilinearly (exact on a plane, where 1/z is
  // affine in the image) and the point is z times the ray. Elsewhere (a depth edge, a hole) the pixel is
  // invalid: its colour mixes two surfaces, and any one point would be off its ray by up to half an output
  // pixel. (Taking the nearest of the footprint's points instead biases every slanted surface towards the
  // camera: perfect ground truth at 64x48 then localised only 55 % of the room's test frames.)
  constexpr float kEdgeRatio = 1.05f;
  const int fw = frame_camera.width, fh = frame_camera.height;
  for (int v = 0; v < oh; ++v) {
    const double ry = (v - out_camera.cy) / out_camera.fy;
    const double y = ry * frame_camera.fy + frame_camera.cy;
    for (int u = 0; u < ow; ++u) {
      const double rx = (u - out_camera.cx) / out_camera.fx;
      const double x = rx * frame_camera.fx + frame_camera.cx;
      const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
      if (x0 < 0 || y0 < 0 || x0 + 1 >= fw || y0 + 1 >= fh) {
        invalid(u, v);
        continue;
      }
      const float z00 = zbuf.at<float>(y0, x0), z01 = zbuf.at<float>(y0, x0 + 1);
      const float z10 = zbuf.at<float>(y0 + 1, x0), z11 = zbuf.at<float>(y0 + 1, x0 + 1);
      const float zmin = std::min(std::min(z00, z01), std::min(z10, z11));
      const float zmax = std::max(std::max(z00, z01), std::max(z10, z11));
      if (std::isinf(zmax) || zmax > zmin * kEdgeRatio) {
        invalid(u, v);
        continue;
      }
      const double ax = x - x0, ay = y - y0;
      const double inv_z = (1 - ay) * ((1 - ax) / z00 + ax / z01) + ay * ((1 - ax) / z10 + ax / z11);
      const double z = 1.0 / inv_z;
      write(u, v, Eigen::Vector3d(rx * z, ry * z, z));
    }
  }
  return out;
}

}  // namespace scr
