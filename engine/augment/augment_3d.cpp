// The 3D augmentation: re-project the frame's valid scene points into a perturbed camera with a z-buffer,
// close pinholes with depth-aware box splats, and fill unreached pixels with noise. Three passes over raw
// rows (projection + nearest-pixel z-buffer, splats, resolve); scratch buffers are thread_local.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "augment/augment.h"
#include "augment/frame_check.h"

namespace scr {
namespace {

// Output pixel owner codes in Scratch::owner: kNone, an exact source index i >= 0, or a splat -(i + 2).
constexpr int32_t kNone = -1;
inline int32_t splat_code(int32_t source) { return -(source + 2); }
inline int32_t splat_source(int32_t code) { return -code - 2; }

// Added to each splat half-extent (pixels) so that touching boxes of neighbouring points overlap despite
// rounding and slightly non-affine local warps.
constexpr double kSplatMargin = 0.02;

struct Scratch {
  // Per source pixel: the projection into the new image (pixels) and the new depth (m); pz = 0: no point.
  std::vector<float> pu, pv, pz;
  std::vector<float> depth;    // per output pixel: z-buffer (new depth of the owner, m)
  std::vector<int32_t> owner;  // per output pixel: kNone, exact source index, or splat_code(source index)
  // Per source column, for the splat pass over one row: |offset| (u, v) to the depth-continuous neighbour
  // (0 where not continuous): right_*[x + 1] between x and x + 1 (right_*[0] = right_*[w] = 0), up_* towards
  // the previous row, down_* towards the next; and the resulting box half-extents hx, hy.
  std::vector<float> right_u, right_v, up_u, up_v, down_u, down_v, hx, hy;
};

// Plain selects (vectorisable, unlike std::min / std::max on references).
inline float min_f(float a, float b) { return a < b ? a : b; }
inline float max_f(float a, float b) { return a > b ? a : b; }

// The splat pass's row loops, written so that GCC vectorises them: restrict pointers, plain selects.
//
// d_*[i] = |offset| (u, v) from point a[i] to point b[i], or 0 unless both exist (z > 0) and their depths
// differ by at most `ratio` of the nearer one. Missing points must have u = v = z = 0.
void neighbour_offsets(const float* __restrict ua, const float* __restrict va, const float* __restrict za,
                       const float* __restrict ub, const float* __restrict vb, const float* __restrict zb,
                       float* __restrict du, float* __restrict dv, int n, float ratio) {
  for (int i = 0; i < n; ++i) {
    const float z0 = za[i], z1 = zb[i];
    // Missing points have u = v = z = 0 (pass 1), so one test covers them: with z0 = 0 < z1 it fails, with
    // both 0 the offsets are 0 anyway. keep is 1 or 0 (a product, which vectorises where two selects do not).
    const float keep = std::abs(z0 - z1) <= ratio * min_f(z0, z1) ? 1.0f : 0.0f;
    du[i] = keep * std::abs(ub[i] - ua[i]);
    dv[i] = keep * std::abs(vb[i] - va[i]);
  }
}

// Half-extent along one image axis of each point's box: 0.5 * (a + b) + margin, capped, with a the larger of
// the offsets to the left / right neighbour (right[x], right[x + 1]) and b the larger to the up / down one.
void splat_extents(const float* __restrict right, const float* __restrict up, const float* __restrict down,
                   float* __restrict half, int n, float max_radius, float margin) {
  for (int x = 0; x < n; ++x) {
    const float a = max_f(right[x], right[x + 1]), b = max_f(up[x], down[x]);
    half[x] = min_f(max_radius, 0.5f * (a + b) + margin);
  }
}

// floor / ceil of a float in the int range without a libm call.
inline int floor_to_int(float a) {
  const int i = static_cast<int>(a);
  return i - (a < static_cast<float>(i));
}
inline int ceil_to_int(float a) {
  const int i = static_cast<int>(a);
  return i + (a > static_cast<float>(i));
}

Scratch& thread_scratch() {
  thread_local Scratch scratch;
  return scratch;
}

// The new camera's projection K * [R | t], row-major; row 2 gives the depth since K's last row is (0 0 1).
struct Projection {
  double p00, p01, p02, p03, p10, p11, p12, p13, p20, p21, p22, p23;
};

// Pass 1: project every valid point; the nearest pixel (floor(u + 0.5), floor(v + 0.5)) keeps the
// nearest point. Points at z <= near are dropped (they would project mirrored). Fills s.pu, s.pv, s.pz (all
// source pixels), s.depth and s.owner (reset here).
void project_points(const Frame& sample, const Projection& pr, double near, Scratch& s, Reproject3dStats& st) {
  const int w = sample.width(), h = sample.height();
  const size_t n = static_cast<size_t>(w) * h;
  const double p00 = pr.p00, p01 = pr.p01, p02 = pr.p02, p03 = pr.p03;
  const double p10 = pr.p10, p11 = pr.p11, p12 = pr.p12, p13 = pr.p13;
  const double p20 = pr.p20, p21 = pr.p21, p22 = pr.p22, p23 = pr.p23;
  s.pu.resize(n);
  s.pv.resize(n);
  s.pz.resize(n);
  s.depth.assign(n, std::numeric_limits<float>::infinity());
  s.owner.assign(n, kNone);
  float* depth = s.depth.data();
  int32_t* owner = s.owner.data();
  const double u_end = w - 0.5, v_end = h - 0.5;
  for (int y = 0; y < h; ++y) {
    const float* c = sample.coords.ptr<float>(y);
    const uint8_t* m = sample.mask.ptr<uint8_t>(y);
    const size_t row0 = static_cast<size_t>(y) * w;
    float* pu = s.pu.data() + row0;
    float* pv = s.pv.data() + row0;
    float* pz = s.pz.data() + row0;
    for (int x = 0; x < w; ++x, c += 3) {
      pu[x] = pv[x] = pz[x] = 0.0f;
      if (!m[x] || !is_valid_point(c)) continue;
      ++st.points;
      const double px = c[0], py = c[1], pzw = c[2];
      const double z = p20 * px + p21 * py + p22 * pzw + p23;
      if (!(z > near)) {
        ++st.behind;
        continue;
      }
      const double inv_z = 1.0 / z;
      const double u = (p00 * px + p01 * py + p02 * pzw + p03) * inv_z;
      const double v = (p10 * px + p11 * py + p12 * pzw + p13) * inv_z;
      pu[x] = static_cast<float>(u);
      pv[x] = static_cast<float>(v);
      pz[x] = static_cast<float>(z);
      if (!(u >= -0.5 && u < u_end && v >= -0.5 && v < v_end)) {
        ++st.outside;
        continue;
      }
      const size_t o = static_cast<size_t>(static_cast<int>(v + 0.5)) * w + static_cast<int>(u + 0.5);
      if (pz[x] < depth[o]) {
        depth[o] = pz[x];
        owner[o] = static_cast<int32_t>(row0 + x);
      }
    }
  }
}

// Pass 2: splats. A point's box has half-extent 0.5 * (|a| + |b|) per axis, a and b the largest projected
// offsets to its depth-continuous left/right and up/down source neighbours: the boxes of a locally affine
// grid cover every pixel centre between the points. A splat takes a pixel that is empty, that holds a
// farther splat, or that holds an exact point farther by more than `ratio` (background seen through a
// pinhole of a magnified foreground); it keeps exact points of its own surface. Over s.depth and s.owner.
void splat_points(int w, int h, double ratio, double max_radius, Scratch& s) {
  if (!(max_radius >= 0.5)) return;  // no box would reach beyond its own point's pixel
  float* depth = s.depth.data();
  int32_t* owner = s.owner.data();
  const double u_end = w - 0.5, v_end = h - 0.5;
  const float ratio_f = static_cast<float>(ratio);
  const float max_radius_f = static_cast<float>(max_radius);
  const float margin = static_cast<float>(kSplatMargin);
  const float u_lo = -0.5f - max_radius_f, u_hi = static_cast<float>(u_end) + max_radius_f;
  const float v_lo = -0.5f - max_radius_f, v_hi = static_cast<float>(v_end) + max_radius_f;
  const size_t wn = static_cast<size_t>(w);
  for (auto* b : {&s.up_u, &s.up_v, &s.down_u, &s.down_v, &s.hx, &s.hy}) b->assign(wn, 0.0f);
  s.right_u.assign(wn + 1, 0.0f);
  s.right_v.assign(wn + 1, 0.0f);
  float* const rows_u[2] = {s.up_u.data(), s.down_u.data()};  // the "down" of row y is the "up" of row y + 1
  float* const rows_v[2] = {s.up_v.data(), s.down_v.data()};
  float* const right_u = s.right_u.data();
  float* const right_v = s.right_v.data();
  float* const hx = s.hx.data();
  float* const hy = s.hy.data();
  for (int y = 0; y < h; ++y) {
    const size_t row0 = static_cast<size_t>(y) * w;
    const float* pu = s.pu.data() + row0;
    const float* pv = s.pv.data() + row0;
    const float* pz = s.pz.data() + row0;
    const float* const up_u = rows_u[y & 1];
    const float* const up_v = rows_v[y & 1];
    float* const down_u = rows_u[(y + 1) & 1];
    float* const down_v = rows_v[(y + 1) & 1];
    if (y + 1 < h) {
      neighbour_offsets(pu, pv, pz, pu + w, pv + w, pz + w, down_u, down_v, w, ratio_f);
    } else {
      std::fill(down_u, down_u + wn, 0.0f);
      std::fill(down_v, down_v + wn, 0.0f);
    }
    neighbour_offsets(pu, pv, pz, pu + 1, pv + 1, pz + 1, right_u + 1, right_v + 1, w - 1, ratio_f);
    splat_extents(right_u, up_u, down_u, hx, w, max_radius_f, margin);
    splat_extents(right_v, up_v, down_v, hy, w, max_radius_f, margin);
    for (int x = 0; x < w; ++x) {
      // A box with both half-extents < 0.5 holds at most the point's own nearest pixel: nothing to add.
      if (hx[x] < 0.5f && hy[x] < 0.5f) continue;
      const float z = pz[x], u = pu[x], v = pv[x];
      if (z <= 0.0f) continue;
      // No box of a point this far outside reaches the image.
      if (!(u > u_lo && u < u_hi && v > v_lo && v < v_hi)) continue;
      const int x0 = std::max(0, ceil_to_int(u - hx[x])), x1 = std::min(w - 1, floor_to_int(u + hx[x]));
      const int y0 = std::max(0, ceil_to_int(v - hy[x])), y1 = std::min(h - 1, floor_to_int(v + hy[x]));
      if (x0 > x1 || y0 > y1) continue;
      // A box of only the point's own nearest pixel adds nothing to pass 1.
      if (x0 == x1 && y0 == y1 && std::abs(x0 - u) <= 0.5f && std::abs(y0 - v) <= 0.5f) continue;
      const float z_keep_exact = z * (1.0f + ratio_f);
      const int32_t code = splat_code(static_cast<int32_t>(row0 + x));
      for (int yy = y0; yy <= y1; ++yy) {
        float* d = depth + static_cast<size_t>(yy) * w;
        int32_t* ow = owner + static_cast<size_t>(yy) * w;
        for (int xx = x0; xx <= x1; ++xx) {
          const int32_t cur = ow[xx];
          const bool take_it = cur == kNone || (cur >= 0 ? d[xx] > z_keep_exact : d[xx] > z);
          if (take_it) {
            d[xx] = z;
            ow[xx] = code;
          }
        }
      }
    }
  }
}

// Pass 3: resolve owners into colour, coordinates and mask. A splat pixel's coordinate is the point on its
// own ray at the owner's new depth: p_world = world_from_new * (z * ((x - cx) / fx, (y - cy) / fy, 1)).
Frame resolve_owners(const Frame& sample, const Rigid3& world_from_new, uint64_t noise_seed, const Scratch& s,
                     Reproject3dStats& st) {
  const int w = sample.width(), h = sample.height();
  const PinholeCamera& cam = sample.camera;
  const float* depth = s.depth.data();
  const int32_t* owner = s.owner.data();
  Frame out;
  out.id = sample.id;
  out.camera = cam;
  out.world_from_cam = world_from_new;
  out.color.create(h, w, CV_8UC3);
  out.coords.create(h, w, CV_32FC3);
  out.mask.create(h, w, CV_8UC1);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const Eigen::Matrix3d& rw = world_from_new.rotation;
  const Eigen::Vector3d& tw = world_from_new.translation;
  const Eigen::Vector3d ray_dx = rw.col(0) / cam.fx;  // d(ray)/dx of the unnormalised ray (z = 1)
  Rng noise(noise_seed);
  // Source index i = y * w + x addresses continuous images directly.
  const cv::Mat color_c = sample.color.isContinuous() ? sample.color : sample.color.clone();
  const cv::Mat coords_c = sample.coords.isContinuous() ? sample.coords : sample.coords.clone();
  const uint8_t* src_color = color_c.data;
  const float* src_coords = coords_c.ptr<float>();
  for (int y = 0; y < h; ++y) {
    uint8_t* oc = out.color.ptr<uint8_t>(y);
    float* op = out.coords.ptr<float>(y);
    uint8_t* om = out.mask.ptr<uint8_t>(y);
    const int32_t* ow = owner + static_cast<size_t>(y) * w;
    const float* d = depth + static_cast<size_t>(y) * w;
    const Eigen::Vector3d ray0 = rw * Eigen::Vector3d(-cam.cx / cam.fx, (y - cam.cy) / cam.fy, 1.0);
    for (int x = 0; x < w; ++x, oc += 3, op += 3) {
      const int32_t code = ow[x];
      if (code == kNone) {
        const uint64_t r = noise.next_u64();
        oc[0] = static_cast<uint8_t>(r >> 40);
        oc[1] = static_cast<uint8_t>(r >> 48);
        oc[2] = static_cast<uint8_t>(r >> 56);
        op[0] = op[1] = op[2] = nan;
        om[x] = 0;
        ++st.unreached_pixels;
        continue;
      }
      const size_t i = static_cast<size_t>(code >= 0 ? code : splat_source(code));
      const uint8_t* sc = src_color + 3 * i;
      oc[0] = sc[0];
      oc[1] = sc[1];
      oc[2] = sc[2];
      if (code >= 0) {
        const float* p = src_coords + 3 * i;
        op[0] = p[0];
        op[1] = p[1];
        op[2] = p[2];
        ++st.exact_pixels;
      } else {
        const double z = d[x];
        op[0] = static_cast<float>(z * (ray0.x() + x * ray_dx.x()) + tw.x());
        op[1] = static_cast<float>(z * (ray0.y() + x * ray_dx.y()) + tw.y());
        op[2] = static_cast<float>(z * (ray0.z() + x * ray_dx.z()) + tw.z());
        ++st.splat_pixels;
      }
      om[x] = 255;
    }
  }
  return out;
}

}  // namespace

Frame augment_3d(const Frame& sample, const Perturb3dParams& params, uint64_t noise_seed, const AugmentOptions& options,
                 Reproject3dStats* stats_out) {
  check_augment_input(sample, "augment 3d");
  const PinholeCamera& cam = sample.camera;
  const Rigid3 world_from_new = sample.world_from_cam * params.delta();
  const Rigid3 new_from_world = world_from_new.inverse();
  const Eigen::Matrix3d kr = cam.K() * new_from_world.rotation;
  const Eigen::Vector3d kt = cam.K() * new_from_world.translation;
  const Projection projection{kr(0, 0), kr(0, 1), kr(0, 2), kt(0),   // u
                              kr(1, 0), kr(1, 1), kr(1, 2), kt(1),   // v
                              kr(2, 0), kr(2, 1), kr(2, 2), kt(2)};  // depth
  Scratch& s = thread_scratch();
  Reproject3dStats st;
  project_points(sample, projection, options.near_m, s, st);
  splat_points(sample.width(), sample.height(), options.splat_depth_ratio, options.splat_max_radius_px, s);
  Frame out = resolve_owners(sample, world_from_new, noise_seed, s, st);
  if (stats_out) *stats_out = st;
  return out;
}

}  // namespace scr
