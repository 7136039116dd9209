// The minimal solver of the RANSAC loop: P3P (three bearing vectors and their scene points give up to four
// camera poses), after the conic-pencil formulation of Lambda Twist (Persson & Nordberg, ECCV 2018). A free
// function that fills a fixed-capacity list: no allocation, safe to call from many threads at once.
#pragma once

#include <Eigen/Core>
#include <array>

#include "geometry/rigid.h"

namespace scr {

// Up to four cam_from_world poses; `count` are valid.
struct PoseSolutions {
  static constexpr int kCapacity = 4;
  std::array<Rigid3, kCapacity> cam_from_world;
  int count = 0;

  void clear() { count = 0; }
  void push(const Rigid3& pose) {
    if (count < kCapacity) cam_from_world[count++] = pose;
  }
};

// P3P: `bearings` are unit vectors in the camera frame (x right, y down, z forward) towards the scene points
// `p_world` (metres). Fills `out` with every pose cam_from_world such that cam_from_world * p_world[i] lies
// along +bearings[i] (positive depth) and returns their number (0-4). Degenerate input (coincident or
// collinear points, parallel bearings, NaN/Inf) gives 0. Each solution's depths are polished by Gauss-Newton
// on the three distance equations; the rotation is exactly orthonormal (built from two orthonormal frames).
int p3p(const std::array<Eigen::Vector3d, 3>& bearings, const std::array<Eigen::Vector3d, 3>& p_world,
        PoseSolutions* out);

// The real roots of c3 x^3 + c2 x^2 + c1 x + c0 (a lower degree when c3 vanishes), ascending, each polished
// by Newton steps; returns how many (0-3). Exposed for tests.
int solve_cubic_real(double c3, double c2, double c1, double c0, double roots[3]);

}  // namespace scr
