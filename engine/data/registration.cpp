#include "data/registration.h"

#include <cmath>
#include <limits>

#include "core/error.h"

namespace scr {

Rigid3 color_world_from_cam(const Rigid3& world_from_file_cam, const SceneConfig& config) {
  if (config.registration == Registration::kNone) return world_from_file_cam;
  return world_from_file_cam * config.color_from_depth.inverse();
}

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
  const Eigen::Matrix3f r = color_from_src.rotation.cast<float>();
  const Eigen::Vector3f t = color_from_src.translation.cast<float>();
  const float unit = static_cast<float>(config.depth_unit_m);
  const float inv_fx = static_cast<float>(1.0 / src.fx), inv_fy = static_cast<float>(1.0 / src.fy);
  const float scx = static_cast<float>(src.cx), scy = static_cast<float>(src.cy);
  const float ofx = static_cast<float>(out_camera.fx), ofy = static_cast<float>(out_camera.fy);
  const float ocx = static_cast<float>(out_camera.cx), ocy = static_cast<float>(out_camera.cy);
  const int ow = out_camera.width, oh = out_camera.height;

  // z-buffer of p_color, then one pass to world.
  cv::Mat zbuf(oh, ow, CV_32FC1, cv::Scalar(std::numeric_limits<float>::infinity()));
  cv::Mat p_color_img(oh, ow, CV_32FC3);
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
      const float pu = ofx * p.x() / p.z() + ocx;
      const float pv = ofy * p.y() / p.z() + ocy;
      const int iu = static_cast<int>(std::lround(pu));
      const int iv = static_cast<int>(std::lround(pv));
      if (iu < 0 || iv < 0 || iu >= ow || iv >= oh) continue;
      float& zb = zbuf.at<float>(iv, iu);
      if (p.z() < zb) {
        zb = p.z();
        p_color_img.at<cv::Vec3f>(iv, iu) = cv::Vec3f(p.x(), p.y(), p.z());
      }
    }
  }

  CoordinateImage out;
  out.coords.create(oh, ow, CV_32FC3);
  out.mask.create(oh, ow, CV_8UC1);
  const Eigen::Matrix3d wr = world_from_color.rotation;
  const Eigen::Vector3d wt = world_from_color.translation;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < oh; ++v) {
    const float* zrow = zbuf.ptr<float>(v);
    const cv::Vec3f* prow = p_color_img.ptr<cv::Vec3f>(v);
    cv::Vec3f* crow = out.coords.ptr<cv::Vec3f>(v);
    uint8_t* mrow = out.mask.ptr<uint8_t>(v);
    for (int u = 0; u < ow; ++u) {
      if (std::isinf(zrow[u])) {
        crow[u] = cv::Vec3f(nan, nan, nan);
        mrow[u] = 0;
        continue;
      }
      Eigen::Vector3d p_world = wr * Eigen::Vector3d(prow[u][0], prow[u][1], prow[u][2]) + wt;
      crow[u] = cv::Vec3f(static_cast<float>(p_world.x()), static_cast<float>(p_world.y()), static_cast<float>(p_world.z()));
      mrow[u] = 255;
    }
  }
  return out;
}

}  // namespace scr
