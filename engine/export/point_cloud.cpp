#include "export/point_cloud.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/options.h"
#include "core/rng.h"

namespace scr {

void SceneCloudOptions::check() const {
  check_range<int64_t>("point_budget", point_budget, 0, int64_t{1} << 31);
  check_range("max_frames", max_frames, 1, 1000000);
  check_that(std::isfinite(voxel_m) && voxel_m >= 0, "voxel_m", "must be 0 (off) or a positive edge in metres");
}

int stride_for_points(const cv::Size& image_size, int64_t max_points) {
  const double total = static_cast<double>(image_size.area());
  if (max_points <= 0 || total <= 0) return 1;
  int stride = std::max(1, static_cast<int>(std::ceil(std::sqrt(total / static_cast<double>(max_points)))));
  // The grid of stride s holds ceil(W / s) * ceil(H / s) pixels; the square root can come out one short.
  auto grid = [&](int s) {
    return static_cast<int64_t>((image_size.width + s - 1) / s) * ((image_size.height + s - 1) / s);
  };
  while (grid(stride) > max_points) ++stride;
  return stride;
}

PointCloud image_points(const cv::Mat& coords, const cv::Mat& color, int stride) {
  PointCloud out;
  if (coords.empty()) return out;
  if (coords.type() != CV_32FC3) throw Error("image_points: coordinates must be CV_32FC3");
  if (stride < 1) throw Error("image_points: stride must be at least 1");
  cv::Mat rgb = color;
  if (!color.empty()) {
    if (color.type() != CV_8UC3) throw Error("image_points: the colour image must be CV_8UC3");
    if (color.size() != coords.size()) cv::resize(color, rgb, coords.size(), 0, 0, cv::INTER_AREA);
  }
  const uint8_t grey[3] = {200, 200, 200};
  for (int v = 0; v < coords.rows; v += stride) {
    const cv::Vec3f* p = coords.ptr<cv::Vec3f>(v);
    const uint8_t* c = rgb.empty() ? nullptr : rgb.ptr<uint8_t>(v);
    for (int u = 0; u < coords.cols; u += stride)
      if (std::isfinite(p[u][0]) && std::isfinite(p[u][1]) && std::isfinite(p[u][2]))
        out.add(&p[u][0], c ? c + 3 * u : grey);
  }
  return out;
}

PointCloud voxel_downsample(const PointCloud& cloud, double voxel_m) {
  if (!(voxel_m > 0) || !std::isfinite(voxel_m)) throw Error("voxel_downsample: the voxel edge must be positive");
  struct Cell {
    double sum[3] = {0, 0, 0};
    double color[3] = {0, 0, 0};
    int64_t n = 0;
  };
  auto key_of = [](int64_t i, int64_t j, int64_t k) {
    // 21 bits per axis (2^20 voxels either side of the origin: 10 km at 1 cm) into one 64-bit key.
    const int64_t m = (int64_t{1} << 21) - 1;
    return static_cast<uint64_t>(((i & m) << 42) | ((j & m) << 21) | (k & m));
  };
  std::unordered_map<uint64_t, size_t> index;
  std::vector<Cell> cells;
  for (size_t p = 0; p < cloud.size(); ++p) {
    const float* x = &cloud.xyz[3 * p];
    int64_t ijk[3];
    for (int c = 0; c < 3; ++c) ijk[c] = static_cast<int64_t>(std::floor(x[c] / voxel_m));
    auto [it, added] = index.emplace(key_of(ijk[0], ijk[1], ijk[2]), cells.size());
    if (added) cells.emplace_back();
    Cell& cell = cells[it->second];
    for (int c = 0; c < 3; ++c) {
      cell.sum[c] += x[c];
      cell.color[c] += cloud.rgb[3 * p + c];
    }
    ++cell.n;
  }
  PointCloud out;
  out.xyz.reserve(3 * cells.size());
  out.rgb.reserve(3 * cells.size());
  for (const Cell& cell : cells) {
    float p[3];
    uint8_t c[3];
    for (int k = 0; k < 3; ++k) {
      p[k] = static_cast<float>(cell.sum[k] / cell.n);
      c[k] = static_cast<uint8_t>(std::lround(cell.color[k] / cell.n));
    }
    out.add(p, c);
  }
  return out;
}

SceneCloud scene_point_cloud(const Scene& scene, const SceneCloudOptions& options,
                             const std::function<void(const SceneCloud&)>& progress,
                             const std::function<bool()>& should_stop) {
  options.check();
  SceneCloud g;
  const auto& all = scene.frames(Split::kTrain);
  std::vector<FrameId> ids;
  const size_t take = std::min<size_t>(all.size(), static_cast<size_t>(options.max_frames));
  for (size_t k = 0; k < take; ++k) ids.push_back(all[take > 1 ? k * (all.size() - 1) / (take - 1) : 0]);
  g.frames_total = static_cast<int>(ids.size());
  const int64_t per_frame =
      ids.empty() ? 0
                  : (options.point_budget + static_cast<int64_t>(ids.size()) - 1) / static_cast<int64_t>(ids.size());
  const size_t budget = static_cast<size_t>(options.point_budget);
  g.points.xyz.reserve(std::min<size_t>(budget, 50000000) * 3);
  g.points.rgb.reserve(std::min<size_t>(budget, 50000000) * 3);
  const size_t report_every = std::max<size_t>(1, ids.size() / 10);
  std::vector<int> valid;
  for (size_t k = 0; k < ids.size(); ++k) {
    if (should_stop && should_stop()) return g;
    std::optional<Frame> f = scene.load_or_skip(ids[k]);
    if (!f) {
      ++g.frames_skipped;
      continue;
    }
    ++g.frames_used;
    valid.clear();
    const int w = f->coords.cols;
    for (int v = 0; v < f->coords.rows; ++v) {
      const uint8_t* m = f->mask.ptr<uint8_t>(v);
      for (int u = 0; u < w; ++u)
        if (m[u]) valid.push_back(v * w + u);
    }
    // A seeded partial Fisher-Yates shuffle picks `per_frame` of the valid pixels.
    Rng rng(Rng::derive(options.seed, k));
    const size_t want = std::min<size_t>(valid.size(), static_cast<size_t>(per_frame));
    for (size_t i = 0; i < want; ++i) std::swap(valid[i], valid[i + rng.below(valid.size() - i)]);
    for (size_t i = 0; i < want && g.points.size() < budget; ++i) {
      const int v = valid[i] / w, u = valid[i] % w;
      g.points.add(&f->coords.at<cv::Vec3f>(v, u)[0], &f->color.at<cv::Vec3b>(v, u)[0]);
    }
    if (progress && (k + 1) % report_every == 0 && k + 1 < ids.size()) progress(g);
  }
  if (options.voxel_m > 0) g.points = voxel_downsample(g.points, options.voxel_m);
  // Random order (seeded), so that any prefix is an even subsample: the Studio draws the cloud in chunks.
  Rng order(Rng::derive(options.seed, 0x5C0DE));
  PointCloud& c = g.points;
  for (size_t i = c.size(); i > 1; --i) {
    const size_t j = order.below(i);
    for (int k = 0; k < 3; ++k) {
      std::swap(c.xyz[3 * (i - 1) + k], c.xyz[3 * j + k]);
      std::swap(c.rgb[3 * (i - 1) + k], c.rgb[3 * j + k]);
    }
  }
  g.complete = true;
  return g;
}

}  // namespace scr
