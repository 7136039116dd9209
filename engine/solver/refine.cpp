#include "solver/refine.h"

#include <Eigen/Cholesky>
#include <cmath>

#include "core/options.h"

namespace scr {

const std::vector<OptionField<RefineOptions>>& refine_option_fields() {
  using R = RefineOptions;
  static const std::vector<OptionField<R>> fields = {
      int_field<R>("refine_max_iterations", "refine-iterations", "", 1, 1000, &R::max_iterations,
                   "Levenberg-Marquardt iterations per refinement step at most"),
      number_field<R>("refine_initial_damping", "refine-damping", "", 1e-300, 1e6, &R::initial_damping,
                      "Levenberg-Marquardt's first damping, relative to diag(J^T J)"),
      number_field<R>("refine_min_step", "refine-min-step", "", 0, 1, &R::min_step,
                      "a refinement step stops when its update (radians and metres) is below this"),
      number_field<R>("refine_min_relative_decrease", "refine-min-decrease", "", 0, 1, &R::min_relative_decrease,
                      "a refinement step stops when an update lowers the cost by less than this share"),
  };
  return fields;
}

void RefineOptions::check() const { fields_check(refine_option_fields(), *this); }

namespace {

using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

// Sum of squared residuals; false if a point lies behind the camera (z <= 1e-9 m).
bool cost_of(const PinholeCamera& cam, const Eigen::Vector2d* pixels, const Eigen::Vector3d* p_world, const int* idx,
             int n, const Rigid3& pose, double* cost) {
  double c = 0;
  for (int k = 0; k < n; ++k) {
    const int i = idx ? idx[k] : k;
    Eigen::Vector3d p = pose.rotation * p_world[i] + pose.translation;
    if (!(p.z() > 1e-9)) return false;
    double iz = 1.0 / p.z();
    double ru = cam.fx * p.x() * iz + cam.cx - pixels[i].x();
    double rv = cam.fy * p.y() * iz + cam.cy - pixels[i].y();
    c += ru * ru + rv * rv;
  }
  *cost = c;
  return std::isfinite(c);
}

}  // namespace

RefineReport refine_pose_lm(const PinholeCamera& cam, const Eigen::Vector2d* pixels, const Eigen::Vector3d* p_world,
                            const int* indices, int count, Rigid3* cam_from_world, const RefineOptions& options) {
  RefineReport report;
  // Points in front of the camera at the start (at most `count`; small sets live on the stack).
  constexpr int kStack = 256;
  int stack_idx[kStack];
  std::vector<int> heap_idx;
  int* idx = stack_idx;
  if (count > kStack) {
    heap_idx.resize(count);
    idx = heap_idx.data();
  }
  int n = 0;
  for (int k = 0; k < count; ++k) {
    const int i = indices ? indices[k] : k;
    Eigen::Vector3d p = cam_from_world->rotation * p_world[i] + cam_from_world->translation;
    if (p.z() > 1e-9 && p.allFinite() && pixels[i].allFinite()) idx[n++] = i;
  }
  report.points = n;
  if (n < 3) return report;

  Rigid3 pose = *cam_from_world;
  double cost = 0;
  if (!cost_of(cam, pixels, p_world, idx, n, pose, &cost)) return report;
  report.initial_rms_px = report.final_rms_px = std::sqrt(cost / n);
  double damping = options.initial_damping;
  bool need_system = true;
  Matrix6 jtj;
  Vector6 jtr;
  for (int it = 0; it < options.max_iterations; ++it) {
    report.iterations = it + 1;
    if (need_system) {
      jtj.setZero();
      jtr.setZero();
      for (int k = 0; k < n; ++k) {
        const int i = idx[k];
        const Eigen::Vector3d p = pose.rotation * p_world[i] + pose.translation;
        const double iz = 1.0 / p.z();
        const double xz = p.x() * iz, yz = p.y() * iz;
        const double ru = cam.fx * xz + cam.cx - pixels[i].x();
        const double rv = cam.fy * yz + cam.cy - pixels[i].y();
        // d(residual)/d(p): [fx/z 0 -fx x/z^2; 0 fy/z -fy y/z^2]; d(p)/d(omega) = -[p]x, d(p)/d(v) = I.
        const double du0 = cam.fx * iz, du2 = -cam.fx * xz * iz;
        const double dv1 = cam.fy * iz, dv2 = -cam.fy * yz * iz;
        Vector6 ju, jv;
        // -[p]x = [0 z -y; -z 0 x; y -x 0]
        ju << du2 * p.y(), du0 * p.z() - du2 * p.x(), -du0 * p.y(), du0, 0, du2;
        jv << -dv1 * p.z() + dv2 * p.y(), -dv2 * p.x(), dv1 * p.x(), 0, dv1, dv2;
        jtj.noalias() += ju * ju.transpose();
        jtj.noalias() += jv * jv.transpose();
        jtr += ju * ru + jv * rv;
      }
      need_system = false;
    }
    Matrix6 a = jtj;
    for (int d = 0; d < 6; ++d) a(d, d) += damping * std::max(jtj(d, d), 1e-12);
    Eigen::LDLT<Matrix6> ldlt(a);
    if (ldlt.info() != Eigen::Success) break;
    Vector6 delta = -ldlt.solve(jtr);
    if (!delta.allFinite()) break;
    Eigen::Matrix3d dr = rotation_from_axis_angle(delta.head<3>());
    Rigid3 candidate(dr * pose.rotation, dr * pose.translation + delta.tail<3>());
    double new_cost = 0;
    if (cost_of(cam, pixels, p_world, idx, n, candidate, &new_cost) && new_cost < cost) {
      const bool small_gain = cost - new_cost < options.min_relative_decrease * cost;
      pose = candidate;
      cost = new_cost;
      report.improved = true;
      damping = std::max(damping * 0.1, 1e-12);
      need_system = true;
      if (small_gain || delta.norm() < options.min_step) break;
    } else {
      damping *= 10;
      if (damping > 1e12 || delta.norm() < options.min_step) break;
    }
  }
  // Keep the rotation exactly orthonormal after many small updates.
  pose.rotation = nearest_rotation(pose.rotation);
  *cam_from_world = pose;
  double final_cost = cost;
  cost_of(cam, pixels, p_world, idx, n, pose, &final_cost);
  report.final_rms_px = std::sqrt(final_cost / n);
  return report;
}

}  // namespace scr
