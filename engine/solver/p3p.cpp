// P3P after Lambda Twist's formulation (our own code). With depths lambda_i along the unit bearings y_i and
// a_ij = |x_i - x_j|^2, b_ij = y_i . y_j, the three distance equations are
//   Lambda^T M_ij Lambda = a_ij,  M_12 = [1 -b12 0; -b12 1 0; 0 0 0] (likewise M_13, M_23).
// Eliminating the scale gives two homogeneous conics D1 = a23 M12 - a12 M23 and D2 = a23 M13 - a13 M23. A
// degenerate member D0 = D1 + gamma D2 of their pencil (det = 0: a cubic in gamma) is a pair of lines through
// every common point; each line is intersected with D2 (a quadratic), and the scale follows from the sum of
// the three distance equations, whose matrix M12 + M13 + M23 is positive definite.
#include "solver/p3p.h"

#include <algorithm>
#include <cmath>

namespace scr {
namespace {

double poly3(double c3, double c2, double c1, double c0, double x) { return ((c3 * x + c2) * x + c1) * x + c0; }

void polish_root(double c3, double c2, double c1, double c0, double& x) {
  for (int it = 0; it < 3; ++it) {
    double f = poly3(c3, c2, c1, c0, x);
    double df = (3 * c3 * x + 2 * c2) * x + c1;
    if (df == 0) return;
    double nx = x - f / df;
    if (!std::isfinite(nx) || std::abs(poly3(c3, c2, c1, c0, nx)) >= std::abs(f)) return;
    x = nx;
  }
}

// Quadratic c2 x^2 + c1 x + c0 (degree falling further when c2 vanishes).
int solve_quadratic_real(double c2, double c1, double c0, double roots[2]) {
  double scale = std::max({std::abs(c2), std::abs(c1), std::abs(c0)});
  if (scale == 0 || !std::isfinite(scale)) return 0;
  if (std::abs(c2) <= 1e-14 * scale) {
    if (std::abs(c1) <= 1e-14 * scale) return 0;
    roots[0] = -c0 / c1;
    return 1;
  }
  double disc = c1 * c1 - 4 * c2 * c0;
  if (disc < 0) return 0;
  double q = -0.5 * (c1 + std::copysign(std::sqrt(disc), c1));
  roots[0] = q / c2;
  if (q == 0) return 1;
  roots[1] = c0 / q;
  if (roots[0] > roots[1]) std::swap(roots[0], roots[1]);
  return 2;
}

struct Frame3 {
  Eigen::Matrix3d axes;  // columns: orthonormal frame of a triangle (edge 1-2, in-plane normal, plane normal)
  bool ok = false;
};

Frame3 triangle_frame(const Eigen::Vector3d& p1, const Eigen::Vector3d& p2, const Eigen::Vector3d& p3) {
  Frame3 f;
  Eigen::Vector3d e1 = p2 - p1;
  Eigen::Vector3d e3 = e1.cross(p3 - p1);
  double n1 = e1.norm(), n3 = e3.norm();
  if (!(n1 > 0) || !(n3 > 0)) return f;
  e1 /= n1;
  e3 /= n3;
  f.axes.col(0) = e1;
  f.axes.col(1) = e3.cross(e1);
  f.axes.col(2) = e3;
  f.ok = true;
  return f;
}

}  // namespace

int solve_cubic_real(double c3, double c2, double c1, double c0, double roots[3]) {
  double scale = std::max({std::abs(c3), std::abs(c2), std::abs(c1), std::abs(c0)});
  if (scale == 0 || !std::isfinite(scale)) return 0;
  if (std::abs(c3) <= 1e-12 * scale) {
    int n = solve_quadratic_real(c2, c1, c0, roots);
    for (int i = 0; i < n; ++i) polish_root(0, c2, c1, c0, roots[i]);
    return n;
  }
  const double a = c2 / c3, b = c1 / c3, c = c0 / c3;
  // x = t - a/3: t^3 + p t + q = 0.
  const double p = b - a * a / 3.0;
  const double q = 2.0 * a * a * a / 27.0 - a * b / 3.0 + c;
  const double disc = 0.25 * q * q + p * p * p / 27.0;
  int n = 0;
  if (disc > 0) {
    double big = -std::copysign(std::cbrt(0.5 * std::abs(q) + std::sqrt(disc)), q);
    double small = big != 0 ? -p / (3.0 * big) : 0.0;
    roots[n++] = big + small - a / 3.0;
  } else {
    double r = std::sqrt(std::max(0.0, -p / 3.0));
    if (r == 0) {
      roots[n++] = -a / 3.0;
    } else {
      double cos_arg = std::clamp(-q / (2.0 * r * r * r), -1.0, 1.0);
      double phi = std::acos(cos_arg);
      for (int k = 0; k < 3; ++k) roots[n++] = 2.0 * r * std::cos((phi - 2.0 * M_PI * k) / 3.0) - a / 3.0;
    }
  }
  for (int i = 0; i < n; ++i) polish_root(c3, c2, c1, c0, roots[i]);
  std::sort(roots, roots + n);
  return n;
}

int p3p(const std::array<Eigen::Vector3d, 3>& bearings, const std::array<Eigen::Vector3d, 3>& p_world,
        PoseSolutions* out) {
  out->clear();
  const Eigen::Vector3d& x1 = p_world[0];
  const Eigen::Vector3d& x2 = p_world[1];
  const Eigen::Vector3d& x3 = p_world[2];
  if (!x1.allFinite() || !x2.allFinite() || !x3.allFinite()) return 0;
  Eigen::Vector3d y[3];
  for (int i = 0; i < 3; ++i) {
    double n = bearings[i].norm();
    if (!(n > 0) || !std::isfinite(n)) return 0;
    y[i] = bearings[i] / n;
  }

  const double a12 = (x1 - x2).squaredNorm(), a13 = (x1 - x3).squaredNorm(), a23 = (x2 - x3).squaredNorm();
  const double amax = std::max({a12, a13, a23});
  if (!(amax > 0) || std::min({a12, a13, a23}) <= 1e-12 * amax) return 0;     // coincident points
  if ((x2 - x1).cross(x3 - x1).squaredNorm() <= 1e-10 * a12 * a13) return 0;  // collinear points
  const double b12 = y[0].dot(y[1]), b13 = y[0].dot(y[2]), b23 = y[1].dot(y[2]);
  if (std::max({b12, b13, b23}) >= 1.0 - 1e-12) return 0;  // parallel bearings

  const Frame3 world_frame = triangle_frame(x1, x2, x3);
  if (!world_frame.ok) return 0;

  Eigen::Matrix3d m12, m13, m23;
  m12 << 1, -b12, 0, -b12, 1, 0, 0, 0, 0;
  m13 << 1, 0, -b13, 0, 0, 0, -b13, 0, 1;
  m23 << 0, 0, 0, 0, 1, -b23, 0, -b23, 1;
  const double n12 = a12 / amax, n13 = a13 / amax, n23 = a23 / amax;
  const Eigen::Matrix3d d1 = n23 * m12 - n12 * m23;
  const Eigen::Matrix3d d2 = n23 * m13 - n13 * m23;

  // det(D1 + gamma D2) = c3 gamma^3 + c2 gamma^2 + c1 gamma + c0.
  const double c0 = d1.determinant(), c3 = d2.determinant();
  const double fp = (d1 + d2).determinant(), fm = (d1 - d2).determinant();
  const double c2 = 0.5 * (fp + fm) - c0, c1 = 0.5 * (fp - fm) - c3;
  double gammas[3];
  int n_gamma = solve_cubic_real(c3, c2, c1, c0, gammas);
  if (c3 == 0 && n_gamma == 0) return 0;

  // The degenerate member that factors best into two real lines: rank 2 and indefinite. For a singular
  // symmetric matrix the two other eigenvalues have the sum tr(D0) and the product m = sum of the principal
  // 2x2 minors, so m < 0 is indefinite; the most negative m / |D0|^2 is the best conditioned.
  auto minors = [](const Eigen::Matrix3d& d) {
    return d(0, 0) * d(1, 1) - d(0, 1) * d(0, 1) + d(0, 0) * d(2, 2) - d(0, 2) * d(0, 2) + d(1, 1) * d(2, 2) -
           d(1, 2) * d(1, 2);
  };
  double best_quality = 0;
  Eigen::Matrix3d d0 = Eigen::Matrix3d::Zero();
  auto consider = [&](const Eigen::Matrix3d& candidate) {
    double f2 = candidate.squaredNorm();
    if (!(f2 > 0) || !std::isfinite(f2)) return;
    double quality = -minors(candidate) / f2;
    if (quality > best_quality) best_quality = quality, d0 = candidate;
  };
  for (int g = 0; g < n_gamma; ++g) consider(d1 + gammas[g] * d2);
  // A vanishing c3 is a root at infinity: D2 itself is degenerate.
  if (std::abs(c3) <= 1e-12 * std::max({std::abs(c0), std::abs(c1), std::abs(c2)})) consider(d2);
  if (!(best_quality > 1e-12)) return 0;

  // Eigen-decomposition of the rank-2 D0 from cross products of rows (its null vector, then the positive
  // eigenvalue's vector; the negative one's is orthogonal to both).
  auto null_vector = [](const Eigen::Matrix3d& m, Eigen::Vector3d* out) {
    Eigen::Vector3d c[3] = {m.row(0).cross(m.row(1)), m.row(0).cross(m.row(2)), m.row(1).cross(m.row(2))};
    int k = 0;
    double best = c[0].squaredNorm();
    for (int j = 1; j < 3; ++j)
      if (double n = c[j].squaredNorm(); n > best) best = n, k = j;
    if (!(best > 0) || !std::isfinite(best)) return false;
    *out = c[k] / std::sqrt(best);
    return true;
  };
  const double tr = d0.trace(), m = minors(d0);
  const double sq = std::sqrt(tr * tr - 4 * m);
  const double e_pos = 0.5 * (tr + sq), e_neg = 0.5 * (tr - sq);
  Eigen::Vector3d v_null, v_pos;
  if (!null_vector(d0, &v_null)) return 0;
  if (!null_vector(d0 - e_pos * Eigen::Matrix3d::Identity(), &v_pos)) return 0;
  Eigen::Vector3d v_neg = v_null.cross(v_pos);
  if (!(e_pos > 0) || !(e_neg < 0)) return 0;

  Eigen::Matrix3d m_sum = m12 + m13 + m23;
  const double a_sum = a12 + a13 + a23;
  const double s = std::sqrt(-e_neg / e_pos);
  for (int sign = -1; sign <= 1; sign += 2) {
    Eigen::Vector3d normal = v_pos + sign * s * v_neg;
    Eigen::Vector3d w = normal.cross(v_null);
    double wn = w.norm();
    if (!(wn > 0)) continue;
    w /= wn;
    // Intersect the line {alpha v_null + beta w} with D2 (or D1 if D2 vanishes on it).
    double q00 = v_null.dot(d2 * v_null), q01 = v_null.dot(d2 * w), q11 = w.dot(d2 * w);
    if (std::max({std::abs(q00), std::abs(q01), std::abs(q11)}) < 1e-10) {
      q00 = v_null.dot(d1 * v_null);
      q01 = v_null.dot(d1 * w);
      q11 = w.dot(d1 * w);
    }
    double disc = q01 * q01 - q00 * q11;
    double qscale = std::max({std::abs(q00), std::abs(q01), std::abs(q11)});
    if (disc < 0) {
      if (disc < -1e-12 * qscale * qscale) continue;
      disc = 0;
    }
    double sq = std::sqrt(disc);
    Eigen::Vector2d dirs[2];
    if (std::max(std::abs(q00), std::abs(q11)) <= 1e-14 * qscale) {
      dirs[0] = {1, 0};
      dirs[1] = {0, 1};
    } else if (std::abs(q00) >= std::abs(q11)) {
      dirs[0] = {(-q01 + sq) / q00, 1};
      dirs[1] = {(-q01 - sq) / q00, 1};
    } else {
      dirs[0] = {1, (-q01 + sq) / q11};
      dirs[1] = {1, (-q01 - sq) / q11};
    }
    for (const Eigen::Vector2d& ab : dirs) {
      Eigen::Vector3d d = ab[0] * v_null + ab[1] * w;
      double denom = d.dot(m_sum * d);
      if (!(denom > 0)) continue;
      Eigen::Vector3d lambda = std::sqrt(a_sum / denom) * d;
      if (lambda.sum() < 0) lambda = -lambda;
      if (!(lambda.minCoeff() > 0)) continue;
      // Gauss-Newton on the three distance equations.
      auto residual = [&](const Eigen::Vector3d& l) {
        return Eigen::Vector3d(l[0] * l[0] + l[1] * l[1] - 2 * b12 * l[0] * l[1] - a12,
                               l[0] * l[0] + l[2] * l[2] - 2 * b13 * l[0] * l[2] - a13,
                               l[1] * l[1] + l[2] * l[2] - 2 * b23 * l[1] * l[2] - a23);
      };
      Eigen::Vector3d r = residual(lambda);
      for (int it = 0; it < 3 && r.squaredNorm() > 1e-30 * a_sum * a_sum; ++it) {
        Eigen::Matrix3d j;
        j << 2 * (lambda[0] - b12 * lambda[1]), 2 * (lambda[1] - b12 * lambda[0]), 0, 2 * (lambda[0] - b13 * lambda[2]),
            0, 2 * (lambda[2] - b13 * lambda[0]), 0, 2 * (lambda[1] - b23 * lambda[2]),
            2 * (lambda[2] - b23 * lambda[1]);
        double det = j.determinant();
        if (!(std::abs(det) > 1e-300)) break;
        Eigen::Vector3d next = lambda - j.inverse() * r;
        Eigen::Vector3d rn = residual(next);
        if (!(rn.squaredNorm() < r.squaredNorm())) break;
        lambda = next;
        r = rn;
      }
      if (!(lambda.minCoeff() > 0)) continue;
      const Eigen::Vector3d p1 = lambda[0] * y[0], p2 = lambda[1] * y[1], p3 = lambda[2] * y[2];
      Frame3 cam_frame = triangle_frame(p1, p2, p3);
      if (!cam_frame.ok) continue;
      Rigid3 pose;
      pose.rotation = cam_frame.axes * world_frame.axes.transpose();
      pose.translation = (p1 + p2 + p3) / 3.0 - pose.rotation * ((x1 + x2 + x3) / 3.0);
      if (!pose.rotation.allFinite() || !pose.translation.allFinite()) continue;
      out->push(pose);
    }
  }
  return out->count;
}

}  // namespace scr
