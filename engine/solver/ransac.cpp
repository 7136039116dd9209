#include "solver/ransac.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "core/options.h"
#include "solver/p3p.h"

namespace scr {
namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

PnpProblem::PnpProblem(const std::vector<Correspondence>& correspondences, const PinholeCamera& camera)
    : camera_(camera) {
  const size_t n = correspondences.size();
  source_index_.reserve(n);
  pixel_.reserve(n);
  p_world_.reserve(n);
  bearing_.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const Correspondence& c = correspondences[i];
    if (!is_usable(c)) continue;
    source_index_.push_back(static_cast<int>(i));
    pixel_.push_back(c.pixel);
    p_world_.push_back(c.p_world);
    bearing_.push_back(
        Eigen::Vector3d((c.pixel.x() - camera.cx) / camera.fx, (c.pixel.y() - camera.cy) / camera.fy, 1.0)
            .normalized());
  }
  const size_t m = source_index_.size();
  x_.resize(m);
  y_.resize(m);
  z_.resize(m);
  u_.resize(m);
  v_.resize(m);
  for (size_t i = 0; i < m; ++i) {
    x_[i] = static_cast<float>(p_world_[i].x());
    y_[i] = static_cast<float>(p_world_[i].y());
    z_[i] = static_cast<float>(p_world_[i].z());
    u_[i] = static_cast<float>(pixel_[i].x() - camera.cx);
    v_[i] = static_cast<float>(pixel_[i].y() - camera.cy);
  }
}

ScoringPose PnpProblem::scoring_pose(const Rigid3& cam_from_world) const {
  ScoringPose s;
  const Eigen::Matrix3d& r = cam_from_world.rotation;
  const Eigen::Vector3d& t = cam_from_world.translation;
  const double f[3] = {camera_.fx, camera_.fy, 1.0};
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) s.m[4 * row + col] = static_cast<float>(f[row] * r(row, col));
    s.m[4 * row + 3] = static_cast<float>(f[row] * t[row]);
  }
  return s;
}

// The one inlier test; the loops below inline the same expression so that all three agree bit for bit.
#define SCR_INLIER_TEST(M, X, Y, Z, U, V, T2)                     \
  const float pa = M[0] * (X) + M[1] * (Y) + M[2] * (Z) + M[3];   \
  const float pb = M[4] * (X) + M[5] * (Y) + M[6] * (Z) + M[7];   \
  const float pc = M[8] * (X) + M[9] * (Y) + M[10] * (Z) + M[11]; \
  const float eu = pa - (U)*pc;                                   \
  const float ev = pb - (V)*pc;                                   \
  const int inlier = (pc > 0.0f) & (eu * eu + ev * ev < (T2) * (pc * pc));

bool PnpProblem::is_inlier(const ScoringPose& pose, int i, float tau_px) const {
  const float t2 = tau_px * tau_px;
  const float* m = pose.m;
  SCR_INLIER_TEST(m, x_[i], y_[i], z_[i], u_[i], v_[i], t2)
  return inlier != 0;
}

namespace {

// The scoring loop: no branch, no early exit; compiled for AVX2 as well where the CPU has it (the same IEEE
// operations in the same order either way, so the count does not depend on the CPU). Not under ThreadSanitizer:
// the clones' ifunc resolver runs while the dynamic loader relocates the program, before TSan's runtime is up,
// and its instrumented entry crashes every test binary that links the solver (scripts/tsan.sh).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(__SANITIZE_THREAD__)
__attribute__((target_clones("avx2", "default")))
#endif
int count_kernel(const float* m_in, const float* __restrict x, const float* __restrict y, const float* __restrict z,
                 const float* __restrict u, const float* __restrict v, int n, float t2) {
  float m[12];
  for (int k = 0; k < 12; ++k) m[k] = m_in[k];
  int count = 0;
  for (int i = 0; i < n; ++i) {
    SCR_INLIER_TEST(m, x[i], y[i], z[i], u[i], v[i], t2)
    count += inlier;
  }
  return count;
}

}  // namespace

int PnpProblem::count_inliers(const Rigid3& cam_from_world, double tau_px) const {
  const ScoringPose pose = scoring_pose(cam_from_world);
  const float tau = static_cast<float>(tau_px);
  return count_kernel(pose.m, x_.data(), y_.data(), z_.data(), u_.data(), v_.data(), size(), tau * tau);
}

int PnpProblem::collect_inliers(const Rigid3& cam_from_world, double tau_px, int* out) const {
  const ScoringPose pose = scoring_pose(cam_from_world);
  const float tau = static_cast<float>(tau_px);
  const float t2 = tau * tau;
  const float* m = pose.m;
  const int n = size();
  int count = 0;
  for (int i = 0; i < n; ++i) {
    SCR_INLIER_TEST(m, x_[i], y_[i], z_[i], u_[i], v_[i], t2)
    out[count] = i;
    count += inlier;
  }
  return count;
}

#undef SCR_INLIER_TEST

Hypothesis draw_hypothesis(const PnpProblem& problem, Rng& rng, double tau_px, int max_draws) {
  Hypothesis h;
  const int n = problem.size();
  if (n < 4) return h;
  const float tau = static_cast<float>(tau_px);
  const PinholeCamera& cam = problem.camera();
  const Eigen::Vector2d* pixels = problem.pixels();
  const Eigen::Vector3d* points = problem.points();
  PoseSolutions solutions;
  for (int d = 0; d < max_draws; ++d) {
    h.draws = d + 1;
    int s[4];
    for (int k = 0; k < 4; ++k) {
      int candidate;
      bool repeated;
      do {
        candidate = static_cast<int>(rng.below(static_cast<uint64_t>(n)));
        repeated = false;
        for (int j = 0; j < k; ++j) repeated = repeated || s[j] == candidate;
      } while (repeated);
      s[k] = candidate;
    }
    h.sample = {s[0], s[1], s[2], s[3]};
    const std::array<Eigen::Vector3d, 3> bearings{problem.bearing(s[0]), problem.bearing(s[1]), problem.bearing(s[2])};
    const std::array<Eigen::Vector3d, 3> p_world{points[s[0]], points[s[1]], points[s[2]]};
    if (p3p(bearings, p_world, &solutions) == 0) continue;
    // The fourth correspondence picks the solution.
    int best = -1;
    double best_err = 0;
    for (int k = 0; k < solutions.count; ++k) {
      const Rigid3& pose = solutions.cam_from_world[k];
      Eigen::Vector3d p = pose.rotation * points[s[3]] + pose.translation;
      if (!(p.z() > 0)) continue;
      double err = (Eigen::Vector2d(cam.fx * p.x() / p.z() + cam.cx, cam.fy * p.y() / p.z() + cam.cy) - pixels[s[3]])
                       .squaredNorm();
      if (best < 0 || err < best_err) best = k, best_err = err;
    }
    if (best < 0) continue;
    const ScoringPose sp = problem.scoring_pose(solutions.cam_from_world[best]);
    bool all_in = true;
    for (int k = 0; k < 4; ++k) all_in = all_in && problem.is_inlier(sp, s[k], tau);
    if (!all_in) continue;
    h.cam_from_world = solutions.cam_from_world[best];
    h.valid = true;
    return h;
  }
  return h;
}

const std::vector<OptionField<RansacOptions>>& ransac_option_fields() {
  using R = RansacOptions;
  static const std::vector<OptionField<R>> fields = {
      with_symbol(int_field<R>("hypotheses", "hypotheses", "", 1, 1e6, &R::hypotheses, "pose hypotheses per frame"),
                  "K"),
      with_symbol(number_field<R>("inlier_threshold_px", "tau", "px", 1e-6, 1e6, &R::inlier_threshold_px,
                                  "inlier threshold, original image pixels"),
                  "tau"),
      int_field<R>("max_draws_per_hypothesis", "max-draws", "", 1, 1e6, &R::max_draws_per_hypothesis,
                   "draws of 4 correspondences before a hypothesis is given up"),
      int_field<R>("threads", "threads", "", 0, 1024, &R::threads,
                   "solver threads per frame (0 = all cores); the pose does not depend on it"),
  };
  return fields;
}

void RansacOptions::check() const { fields_check(ransac_option_fields(), *this); }

int resolve_threads(int threads) {
  if (threads > 0) return threads;
  unsigned hw = std::thread::hardware_concurrency();
  return hw ? static_cast<int>(hw) : 1;
}

void parallel_chunks(int threads, int n, const std::function<void(int, int)>& fn) {
  threads = std::min(threads, n);
  if (threads <= 1) {
    if (n > 0) fn(0, n);
    return;
  }
  std::vector<std::thread> pool;
  pool.reserve(threads - 1);
  auto chunk = [&](int t) { return static_cast<int>(static_cast<long long>(n) * t / threads); };
  for (int t = 1; t < threads; ++t) pool.emplace_back([&, t] { fn(chunk(t), chunk(t + 1)); });
  fn(0, chunk(1));
  for (std::thread& th : pool) th.join();
}

void run_ransac(const PnpProblem& problem, const RansacOptions& options, uint64_t seed, RansacOutput* out) {
  options.check();
  const int k_total = options.hypotheses;
  out->hypotheses.resize(k_total);
  out->winner = -1;
  out->valid = 0;
  out->draws = 0;
  out->sampling_ms = out->scoring_ms = 0;
  const int threads = resolve_threads(options.threads);
  Hypothesis* hyps = out->hypotheses.data();
  if (problem.size() < 4) {
    for (int k = 0; k < k_total; ++k) hyps[k] = Hypothesis();
    return;
  }

  auto t0 = std::chrono::steady_clock::now();
  parallel_chunks(threads, k_total, [&](int begin, int end) {
    for (int k = begin; k < end; ++k) {
      Rng rng(Rng::derive(seed, static_cast<uint64_t>(k)));
      hyps[k] = draw_hypothesis(problem, rng, options.inlier_threshold_px, options.max_draws_per_hypothesis);
    }
  });
  out->sampling_ms = ms_since(t0);

  auto t1 = std::chrono::steady_clock::now();
  parallel_chunks(threads, k_total, [&](int begin, int end) {
    for (int k = begin; k < end; ++k)
      hyps[k].score = hyps[k].valid ? problem.count_inliers(hyps[k].cam_from_world, options.inlier_threshold_px) : 0;
  });
  out->scoring_ms = ms_since(t1);

  for (int k = 0; k < k_total; ++k) {
    out->draws += hyps[k].draws;
    if (!hyps[k].valid) continue;
    ++out->valid;
    if (out->winner < 0 || hyps[k].score > hyps[out->winner].score) out->winner = k;
  }
}

}  // namespace scr
