// The simulator behind output-error identification and validation: the finger driven by
// *sampled* (measured) pressures, one L-stable ROS2 step (model/ros2.hpp, Ros2T) per sample.
//
// Explicit RK4 needs ~20 sub-steps per millisecond because of the tiny smallest eigenvalue of
// M(q) (stability.hpp); ROS2 is stable at 1 ms and second order. Between two samples the
// chamber pressure is interpolated linearly (the sensors sample a continuous pressure); each
// step holds the interpolated pressure at its midpoint, which keeps second order (holding the
// sample itself would delay the input by half a period and bias the identified damping).
#pragma once

#include <stdexcept>

#include "softgrip/model/ros2.hpp"

namespace softgrip {

/// Angles (k, n) [rad] at the k samples of `pressure` (k, n) [bar] spaced dt [s], from state
/// (q0 [rad], dq0 [rad/s]) at sample 0; `substeps` ROS2 steps per sample.
/// @throw std::invalid_argument on a wrong shape, dt <= 0 or substeps < 1.
template <int N>
Eigen::MatrixXd simulateRosenbrock(const FingerModelT<N>& model, const Vec<N>& q0,
                                   const Vec<N>& dq0, const Eigen::MatrixXd& pressure,
                                   double dt, int substeps = 1) {
  const int n = model.n();
  const Eigen::Index K = pressure.rows();
  if (pressure.cols() != n) throw std::invalid_argument("simulateRosenbrock: pressure must be (k, n)");
  if (!(dt > 0.0) || substeps < 1)
    throw std::invalid_argument("simulateRosenbrock: needs dt > 0 and substeps >= 1");
  const double h = dt / substeps;
  FingerDataT<N> data(model);
  Ros2T<N> ros2(n);
  FingerStateT<N> x{q0, dq0};
  Vec<N> p(n);
  const Vec2 no_force = Vec2::Zero();
  Eigen::MatrixXd out(K, n);
  if (K == 0) return out;
  out.row(0) = x.q.transpose();
  for (Eigen::Index k = 0; k + 1 < K; ++k) {
    for (int s = 0; s < substeps; ++s) {
      const double u = (s + 0.5) / substeps;
      p = (1.0 - u) * pressure.row(k).transpose() + u * pressure.row(k + 1).transpose();
      ros2.step(model, data, x, p, no_force, h);
    }
    out.row(k + 1) = x.q.transpose();
  }
  return out;
}

}  // namespace softgrip
