#include "data/synth.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <thread>

#include "core/error.h"
#include "core/options.h"
#include "core/rng.h"
#include "data/image_io.h"
#include "data/scene_config.h"
#include "data/seven_scenes_files.h"

namespace scr {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// ---- procedural texture -------------------------------------------------------------------------------

inline uint32_t hash3(int32_t x, int32_t y, uint32_t seed) {
  uint32_t h = seed * 0x9e3779b9u ^ static_cast<uint32_t>(x) * 0x85ebca6bu ^ static_cast<uint32_t>(y) * 0xc2b2ae35u;
  h ^= h >> 16;
  h *= 0x7feb352du;
  h ^= h >> 15;
  h *= 0x846ca68bu;
  h ^= h >> 16;
  return h;
}
inline float hash_unit(int32_t x, int32_t y, uint32_t seed) { return (hash3(x, y, seed) >> 8) * (1.0f / 16777216.0f); }

inline float value_noise(float x, float y, uint32_t seed) {
  float fx = std::floor(x), fy = std::floor(y);
  int32_t ix = static_cast<int32_t>(fx), iy = static_cast<int32_t>(fy);
  float tx = x - fx, ty = y - fy;
  tx = tx * tx * (3 - 2 * tx);
  ty = ty * ty * (3 - 2 * ty);
  float a = hash_unit(ix, iy, seed), b = hash_unit(ix + 1, iy, seed);
  float c = hash_unit(ix, iy + 1, seed), d = hash_unit(ix + 1, iy + 1, seed);
  return (a + (b - a) * tx) + ((c + (d - c) * tx) - (a + (b - a) * tx)) * ty;
}

// A colour from a hash: hue anywhere, moderate saturation and value (HSV -> RGB).
inline cv::Vec3f palette(uint32_t h) {
  float hue = (h & 0xffff) / 65536.0f * 6.0f;
  float sat = 0.35f + 0.5f * ((h >> 16) & 0xff) / 255.0f;
  float val = 0.45f + 0.5f * ((h >> 24) & 0xff) / 255.0f;
  int i = static_cast<int>(hue) % 6;
  float f = hue - std::floor(hue);
  float p = val * (1 - sat), q = val * (1 - sat * f), t = val * (1 - sat * (1 - f));
  switch (i) {
    case 0:
      return {val, t, p};
    case 1:
      return {q, val, p};
    case 2:
      return {p, val, t};
    case 3:
      return {p, q, val};
    case 4:
      return {t, p, val};
    default:
      return {val, p, q};
  }
}

struct Material {
  uint32_t seed = 1;
  float cell_m = 0.35f;  // size of the coloured tiles
  float detail = 0.25f;  // strength of the fine noise
  float vivid = 1.0f;    // 1: tile colours from the palette; 0: plain base colour with noise only
  cv::Vec3f base{0.7f, 0.7f, 0.7f};
};

// Albedo at surface coordinates (s, t) in metres.
cv::Vec3f albedo(const Material& m, float s, float t) {
  // Two staggered tile grids of different sizes: every place gets its own colour combination.
  float inv = 1.0f / m.cell_m;
  int32_t row = static_cast<int32_t>(std::floor(t * inv));
  float shift = hash_unit(row, 7, m.seed);
  int32_t col = static_cast<int32_t>(std::floor(s * inv + shift));
  cv::Vec3f tile = palette(hash3(col, row, m.seed));
  float inv2 = inv * 2.7f;
  int32_t row2 = static_cast<int32_t>(std::floor(t * inv2 + 0.5f));
  int32_t col2 = static_cast<int32_t>(std::floor(s * inv2 + hash_unit(row2, 3, m.seed + 11)));
  cv::Vec3f tile2 = palette(hash3(col2, row2, m.seed + 101));
  cv::Vec3f c = (tile * 0.65f + tile2 * 0.35f) * m.vivid + m.base * (1.0f - m.vivid);
  // Grout lines of the large tiles.
  float gs = s * inv + shift - std::floor(s * inv + shift), gt = t * inv - std::floor(t * inv);
  if (gs < 0.04f || gt < 0.04f) c *= 0.45f;
  // Fine noise, two octaves.
  float n = value_noise(s * 9.0f, t * 9.0f, m.seed + 5) * 0.6f + value_noise(s * 23.0f, t * 23.0f, m.seed + 9) * 0.4f;
  c *= (1.0f - m.detail) + 2.0f * m.detail * n;
  return c;
}

// ---- geometry -----------------------------------------------------------------------------------------

struct Box {
  Eigen::Vector3f lo, hi;
  int material = 0;
  bool local_texture = false;  // texture in box-local coordinates: identical boxes look identical
};

struct Hit {
  float t = kInf;
  int axis = 0;    // axis of the face's normal
  float sign = 1;  // normal = sign * e_axis
  const Box* box = nullptr;
};

// Ray-box slab test. For the enclosing box (camera inside) the exit face is the hit.
inline void intersect(const Box& b, const Eigen::Vector3f& o, const Eigen::Vector3f& inv_d, bool inside, Hit& best) {
  float tn = -kInf, tf = kInf;
  int an = 0, af = 0;
  for (int k = 0; k < 3; ++k) {
    float t0 = (b.lo[k] - o[k]) * inv_d[k];
    float t1 = (b.hi[k] - o[k]) * inv_d[k];
    if (t0 > t1) std::swap(t0, t1);
    if (t0 > tn) tn = t0, an = k;
    if (t1 < tf) tf = t1, af = k;
  }
  if (tn > tf) return;
  if (inside) {
    if (tf > 0 && tf < best.t) {
      best.t = tf;
      best.axis = af;
      best.sign = inv_d[af] > 0 ? -1.0f : 1.0f;  // inward normal
      best.box = &b;
    }
  } else if (tn > 1e-4f && tn < best.t) {
    best.t = tn;
    best.axis = an;
    best.sign = inv_d[an] > 0 ? -1.0f : 1.0f;
    best.box = &b;
  }
}

Eigen::Matrix3d look_rotation(double yaw, double pitch, double roll) {
  Eigen::Vector3d f(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch));
  Eigen::Vector3d up(0, 0, 1);
  Eigen::Vector3d right = f.cross(up).normalized();
  Eigen::Vector3d down = f.cross(right);
  Eigen::Vector3d r2 = std::cos(roll) * right + std::sin(roll) * down;
  Eigen::Vector3d d2 = -std::sin(roll) * right + std::cos(roll) * down;
  Eigen::Matrix3d r;
  r.col(0) = r2;
  r.col(1) = d2;
  r.col(2) = f;
  return r;
}

// A sum of sines with random phases: smooth, bounded by sum of amplitudes.
struct Wiggle {
  double amp[3], freq[3], phase[3];
  Wiggle(Rng& rng, double amplitude, double base_freq) {
    for (int i = 0; i < 3; ++i) {
      amp[i] = amplitude * (i == 0 ? 0.6 : i == 1 ? 0.3 : 0.1);
      freq[i] = base_freq * (1 + i * 1.7) * rng.uniform(0.8, 1.25);
      phase[i] = rng.uniform(0, 2 * M_PI);
    }
  }
  double operator()(double t) const {
    double v = 0;
    for (int i = 0; i < 3; ++i) v += amp[i] * std::sin(2 * M_PI * freq[i] * t + phase[i]);
    return v;
  }
};

}  // namespace

struct SynthWorld::Impl {
  std::string preset;
  uint64_t seed = 1;
  Box room;                // the enclosing box, seen from inside
  std::vector<Box> boxes;  // solid objects
  std::vector<Material> materials;
  // Openings in the enclosing box's walls (rays leave the scene there: no return).
  struct Window {
    int axis;
    float at;
    Eigen::Vector2f lo, hi;  // in the other two axes, in order
  };
  std::vector<Window> windows;
  Eigen::Vector3f light{0, 0, 2.4f};
  bool directional_light = false;  // stairs: light from one direction, so identical steps shade identically
  // Camera region and framing for the paths.
  Eigen::Vector3d cam_centre, cam_extent;
  double pitch_centre = -0.15, pitch_amp = 0.2;
  bool stairs_path = false;

  int add_material(Rng& rng, float cell, float detail, float vivid) {
    Material m;
    m.seed = static_cast<uint32_t>(rng.next_u64());
    m.cell_m = cell;
    m.detail = detail;
    m.vivid = vivid;
    m.base = palette(static_cast<uint32_t>(rng.next_u64())) * 0.6f + cv::Vec3f(0.3f, 0.3f, 0.3f);
    materials.push_back(m);
    return static_cast<int>(materials.size()) - 1;
  }

  bool in_window(const Eigen::Vector3f& p, int axis) const {
    for (const Window& w : windows) {
      if (w.axis != axis || std::abs(p[axis] - w.at) > 1e-3f) continue;
      int a = (axis + 1) % 3, b = (axis + 2) % 3;
      if (a > b) std::swap(a, b);
      if (p[a] >= w.lo[0] && p[a] <= w.hi[0] && p[b] >= w.lo[1] && p[b] <= w.hi[1]) return true;
    }
    return false;
  }
};

SynthWorld::SynthWorld(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
SynthWorld::~SynthWorld() = default;
SynthWorld::SynthWorld(SynthWorld&&) noexcept = default;
SynthWorld& SynthWorld::operator=(SynthWorld&&) noexcept = default;
const std::string& SynthWorld::preset() const { return impl_->preset; }

SynthWorld SynthWorld::make(const std::string& preset, uint64_t seed) {
  auto w = std::make_unique<Impl>();
  w->preset = preset;
  w->seed = seed;
  Rng rng(Rng::derive(seed, 0x5ce7e));
  auto jitter = [&](float v, float amount) { return v + static_cast<float>(rng.uniform(-amount, amount)); };
  if (preset == "room") {
    // World frame: z up, metres. A 6 x 4.5 x 2.6 m room with a window (an opening to nowhere) in the +x wall.
    int walls = w->add_material(rng, 0.42f, 0.25f, 1.0f);
    w->room = {Eigen::Vector3f(-3.0f, -2.25f, 0.0f), Eigen::Vector3f(3.0f, 2.25f, 2.6f), walls, false};
    w->windows.push_back(
        {0, 3.0f, Eigen::Vector2f(jitter(-0.8f, 0.2f), 0.9f), Eigen::Vector2f(jitter(0.8f, 0.2f), 2.0f)});
    auto object = [&](Eigen::Vector3f lo, Eigen::Vector3f hi, float cell) {
      w->boxes.push_back({lo, hi, w->add_material(rng, cell, 0.3f, 1.0f), false});
    };
    object({-2.9f, jitter(-1.0f, 0.2f), 0.0f}, {-1.8f, jitter(1.0f, 0.2f), jitter(0.75f, 0.05f)}, 0.2f);  // table
    object({jitter(1.0f, 0.2f), 1.8f, 0.0f}, {2.3f, 2.25f, jitter(1.9f, 0.1f)}, 0.25f);                   // cabinet
    object({-0.6f, -2.25f, 0.0f}, {jitter(0.3f, 0.1f), -1.75f, jitter(0.6f, 0.1f)}, 0.15f);               // crate
    object({2.2f, -2.2f, 0.0f}, {2.95f, jitter(-1.4f, 0.1f), jitter(1.0f, 0.1f)}, 0.18f);                 // shelf
    object({-2.95f, 1.3f, 0.9f}, {-2.7f, 2.1f, 1.6f}, 0.12f);                                             // picture
    w->light = Eigen::Vector3f(jitter(0.0f, 0.5f), jitter(0.0f, 0.5f), 2.45f);
    w->cam_centre = Eigen::Vector3d(0.1, 0.0, 1.45);
    w->cam_extent = Eigen::Vector3d(1.2, 0.9, 0.3);
  } else if (preset == "stairs") {
    // A 2.4 m wide stairwell; 9 identical steps (rise 0.18 m, run 0.3 m) rising along +x, then a landing.
    int walls = w->add_material(rng, 0.6f, 0.15f, 0.35f);
    w->room = {Eigen::Vector3f(-3.0f, -1.2f, 0.0f), Eigen::Vector3f(5.2f, 1.2f, 4.2f), walls, false};
    int step = w->add_material(rng, 0.3f, 0.2f, 1.0f);
    const float run = 0.3f, rise = 0.18f;
    const int n = 9;
    for (int i = 0; i < n; ++i)
      w->boxes.push_back(
          {Eigen::Vector3f(i * run, -1.2f, 0.0f), Eigen::Vector3f((i + 1) * run, 1.2f, (i + 1) * rise), step, true});
    int landing = w->add_material(rng, 0.4f, 0.25f, 1.0f);
    w->boxes.push_back({Eigen::Vector3f(n * run, -1.2f, 0.0f), Eigen::Vector3f(5.2f, 1.2f, n * rise), landing, false});
    w->boxes.push_back({Eigen::Vector3f(-3.0f, -1.2f, 0.0f), Eigen::Vector3f(-2.6f, -0.3f, 1.0f),
                        w->add_material(rng, 0.2f, 0.3f, 1.0f), false});
    w->light = Eigen::Vector3f(-0.3f, 0.2f, 1.0f).normalized();
    w->directional_light = true;
    w->cam_centre = Eigen::Vector3d(1.0, 0.0, 0.0);  // height follows the steps, see camera_path
    w->cam_extent = Eigen::Vector3d(1.6, 0.5, 0.15);
    w->stairs_path = true;
  } else {
    throw Error("synthetic preset '" + preset + "': expected 'room' or 'stairs'");
  }
  return SynthWorld(std::move(w));
}

SynthView SynthWorld::render(const PinholeCamera& camera, const Rigid3& world_from_cam, double max_range_m) const {
  const Impl& w = *impl_;
  SynthView view;
  view.color.create(camera.height, camera.width, CV_8UC3);
  view.depth_mm.create(camera.height, camera.width, CV_16UC1);
  view.depth_m.create(camera.height, camera.width, CV_32FC1);
  const Eigen::Matrix3f r = world_from_cam.rotation.cast<float>();
  const Eigen::Vector3f o = world_from_cam.translation.cast<float>();
  const bool origin_inside = (o.array() > w.room.lo.array()).all() && (o.array() < w.room.hi.array()).all();
  for (int v = 0; v < camera.height; ++v) {
    cv::Vec3b* crow = view.color.ptr<cv::Vec3b>(v);
    uint16_t* drow = view.depth_mm.ptr<uint16_t>(v);
    float* zrow = view.depth_m.ptr<float>(v);
    for (int u = 0; u < camera.width; ++u) {
      // Unnormalised ray with z = 1 in the camera: the hit parameter t is the depth along the optical axis.
      Eigen::Vector3f d_cam(static_cast<float>((u - camera.cx) / camera.fx),
                            static_cast<float>((v - camera.cy) / camera.fy), 1.0f);
      Eigen::Vector3f d = r * d_cam;
      Eigen::Vector3f inv_d(1.0f / d.x(), 1.0f / d.y(), 1.0f / d.z());
      Hit hit;
      intersect(w.room, o, inv_d, origin_inside, hit);
      for (const Box& b : w.boxes) intersect(b, o, inv_d, false, hit);
      Eigen::Vector3f p = o + hit.t * d;
      bool void_hit = hit.box == nullptr || (hit.box == &w.room && w.in_window(p, hit.axis));
      if (void_hit) {
        // Sky-like gradient seen through the window; no depth return.
        float g = 0.55f + 0.35f * std::clamp(-d_cam.y() / 1.2f + 0.5f, 0.0f, 1.0f);
        crow[u] = cv::Vec3b(static_cast<uint8_t>(200 * g), static_cast<uint8_t>(225 * g), 255);
        drow[u] = 65535;
        zrow[u] = kInf;
        continue;
      }
      const Box& b = *hit.box;
      int a1 = (hit.axis + 1) % 3, a2 = (hit.axis + 2) % 3;
      if (a1 > a2) std::swap(a1, a2);
      Eigen::Vector3f q = b.local_texture ? Eigen::Vector3f(p - b.lo) : p;
      // Faces of different orientation get different texture coordinates offsets.
      float off = hit.axis * 17.0f + (hit.sign > 0 ? 5.0f : 0.0f);
      cv::Vec3f alb = albedo(w.materials[b.material], q[a1] + off, q[a2]);
      Eigen::Vector3f n = Eigen::Vector3f::Zero();
      n[hit.axis] = hit.sign;
      float shade;
      if (w.directional_light) {
        shade = 0.4f + 0.6f * std::max(0.0f, n.dot(w.light));
      } else {
        Eigen::Vector3f l = w.light - p;
        float dist2 = l.squaredNorm();
        float lambert = std::max(0.0f, n.dot(l) / std::sqrt(dist2));
        shade = 0.35f + 0.75f * lambert / (1.0f + 0.05f * dist2);
      }
      cv::Vec3f c = alb * shade * 255.0f;
      crow[u] = cv::Vec3b(cv::saturate_cast<uint8_t>(c[0]), cv::saturate_cast<uint8_t>(c[1]),
                          cv::saturate_cast<uint8_t>(c[2]));
      float z = hit.t;
      zrow[u] = z;
      drow[u] = z > max_range_m ? 65535 : static_cast<uint16_t>(std::min(65534.0f, std::round(z * 1000.0f)));
    }
  }
  return view;
}

std::vector<Rigid3> SynthWorld::camera_path(int path_index, int n) const {
  const Impl& w = *impl_;
  Rng rng(Rng::derive(w.seed, 1000 + static_cast<uint64_t>(path_index)));
  Wiggle wx(rng, w.cam_extent.x(), 0.5), wy(rng, w.cam_extent.y(), 0.6), wz(rng, w.cam_extent.z(), 0.7);
  Wiggle wpitch(rng, w.pitch_amp, 0.8), wroll(rng, 0.06, 0.9), wyaw(rng, 0.5, 0.7);
  Wiggle jitter_a(rng, 0.004, 9.0), jitter_b(rng, 0.004, 11.0), jitter_r(rng, 0.005, 10.0);
  double yaw0 = rng.uniform(0, 2 * M_PI);
  double turns = rng.uniform(0.6, 0.9) * (rng.uniform() < 0.5 ? -1 : 1);
  std::vector<Rigid3> path;
  path.reserve(n);
  for (int i = 0; i < n; ++i) {
    double t = n > 1 ? static_cast<double>(i) / (n - 1) : 0.0;  // 0..1 over the sequence
    Eigen::Vector3d p = w.cam_centre + Eigen::Vector3d(wx(t), wy(t), wz(t)) +
                        Eigen::Vector3d(jitter_a(t), jitter_b(t), jitter_a(t + 0.3));
    double yaw, pitch;
    if (w.stairs_path) {
      // Walk up and down the stairs, eyes 1.5 m above the tread, looking along the flight and down at it.
      double x = std::clamp(p.x(), -1.0, 3.6);
      p.x() = x;
      double tread = std::clamp(std::ceil(x / 0.3), 0.0, 9.0) * 0.18;
      p.z() = tread + 1.5 + wz(t);
      bool up = std::sin(2 * M_PI * (0.35 * t) + yaw0) > 0;
      yaw = (up ? 0.0 : M_PI) + 0.6 * wyaw(t);
      pitch = -0.55 + wpitch(t);
    } else {
      yaw = yaw0 + 2 * M_PI * turns * t + wyaw(t);
      pitch = w.pitch_centre + wpitch(t);
    }
    Eigen::Matrix3d r = look_rotation(yaw, pitch, wroll(t) + jitter_r(t));
    path.emplace_back(r, p);
  }
  return path;
}

void SynthOptions::check() const {
  check_that(preset == "room" || preset == "stairs", "preset", "must be 'room' or 'stairs'");
  check_range("width", width, 16, 4096);
  check_range("height", height, 16, 4096);
  check_range("train_sequences", train_sequences, 1, 50);
  check_range("test_sequences", test_sequences, 1, 49);
  check_range("train_frames", train_frames, 1, 100000);
  check_range("test_frames", test_frames, 1, 100000);
  check_range("max_range_m", max_range_m, 0.5, 60.0);
  check_range("threads", threads, 0, 1024);
  check_range("png_level", png_level, -1, 9);
  check_that(train_sequences + test_sequences <= 99, "train_sequences + test_sequences", "at most 99");
}

SynthReport render_synthetic_scene(const SynthOptions& options, const fs::path& out_dir,
                                   const std::function<void(int, int)>& progress) {
  options.check();
  auto start = std::chrono::steady_clock::now();
  SynthWorld world = SynthWorld::make(options.preset, options.seed);
  PinholeCamera camera = PinholeCamera::seven_scenes_color().scaled_to(options.width, options.height);

  struct Job {
    int sequence;  // 1-based
    int frame;
    Rigid3 world_from_cam;
  };
  std::vector<Job> jobs;
  std::string train_split, test_split;
  int total_seqs = options.train_sequences + options.test_sequences;
  for (int s = 1; s <= total_seqs; ++s) {
    bool train = s <= options.train_sequences;
    int n = train ? options.train_frames : options.test_frames;
    std::vector<Rigid3> path = world.camera_path(s, n);
    for (int i = 0; i < n; ++i) jobs.push_back({s, i, path[i]});
    (train ? train_split : test_split) += "sequence" + std::to_string(s) + "\n";
    std::error_code ec;
    fs::create_directories(out_dir / sequence_folder_name(s), ec);
    if (ec) fail((out_dir / sequence_folder_name(s)).string(), "cannot create folder (" + ec.message() + ")");
  }

  SceneConfig config;
  config.registration = Registration::kNone;
  config.color = camera;
  config.depth = camera;
  config.color_extension = ".color.png";
  config.description = "scr synth --preset " + options.preset + " --seed " + std::to_string(options.seed) + " (" +
                       std::to_string(options.width) + "x" + std::to_string(options.height) + ")";
  config.save(out_dir / "scr_scene.json");
  write_file_atomic(out_dir / "TrainSplit.txt", train_split);
  write_file_atomic(out_dir / "TestSplit.txt", test_split);

  int threads = options.threads > 0 ? options.threads : std::max(1u, std::thread::hardware_concurrency());
  std::atomic<size_t> next{0};
  std::atomic<int> done{0};
  std::mutex error_mutex;
  std::string error;
  auto worker = [&] {
    for (size_t j; (j = next++) < jobs.size();) {
      try {
        const Job& job = jobs[j];
        SynthView view = world.render(camera, job.world_from_cam, options.max_range_m);
        char stem[64];
        std::snprintf(stem, sizeof stem, "frame-%06d", job.frame);
        fs::path base = out_dir / sequence_folder_name(job.sequence) / stem;
        write_png(base.string() + ".color.png", view.color, options.png_level);
        write_png(base.string() + ".depth.png", view.depth_mm, options.png_level);
        write_pose_file(base.string() + ".pose.txt", job.world_from_cam);
        int d = ++done;
        if (progress) progress(d, static_cast<int>(jobs.size()));
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (error.empty()) error = e.what();
        next = jobs.size();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int i = 0; i < threads; ++i) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (!error.empty()) throw Error(error);
  SynthReport report;
  report.frames = static_cast<int>(jobs.size());
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace scr
