// The simulator behind output-error identification and validation: the finger driven by
// *sampled* (measured) pressures, one L-stable ROS2 step (model/ros2.hpp, Ros2T) per sample.
// One name everywhere: simulateSampled here, _core.simulate_sampled in Python. It lives in
// the model layer because it needs nothing but the model (its only users are the bindings
// for identification/validation and the benchmarks).
//
// Explicit RK4 needs ~20 sub-steps per millisecond because of the tiny smallest eigenvalue of
// M(q) (stability.hpp); ROS2 is stable at 1 ms and second order. Between two samples the
// chamber pressure is interpolated linearly (the sensors sample a continuous pressure); each
// step holds the interpolated pressure at its midpoint, which keeps second order (holding the
// sample itself would delay the input by half a period and bias the identified damping).
#pragma once

#include <stdexcept>

#include "softgrip/model/simulate.hpp"

namespace softgrip {

/// Angles (k, n) [rad] at the k samples of `pressure` (k, n) [bar] spaced dt [s], from state
/// (q0 [rad], dq0 [rad/s]) at sample 0; `substeps` ROS2 steps per sample.
/// @throw std::invalid_argument on a wrong shape, dt <= 0 or substeps < 1.
template <int N>
Eigen::MatrixXd simulateSampled(const FingerModelT<N>& model, const Vec<N>& q0,
                                   const Vec<N>& dq0, const Eigen::MatrixXd& pressure,
                                   double dt, int substeps = 1) {
  const int n = model.n();
  const Eigen::Index K = pressure.rows();
  if (pressure.cols() != n) throw std::invalid_argument("simulateSampled: pressure must be (k, n)");
  if (!(dt > 0.0) || substeps < 1)
    throw std::invalid_argument("simulateSampled: needs dt > 0 and substeps >= 1");
  if (K == 0) return Eigen::MatrixXd(0, n);
  // The model layer's open-loop simulator, one ROS2 step per sub-interval, each holding the
  // pressure interpolated at the sub-interval's midpoint.
  Eigen::MatrixXd held((K - 1) * substeps, n);
  for (Eigen::Index k = 0; k + 1 < K; ++k)
    for (int s = 0; s < substeps; ++s) {
      const double u = (s + 0.5) / substeps;
      held.row(k * substeps + s) = (1.0 - u) * pressure.row(k) + u * pressure.row(k + 1);
    }
  const Trajectory tr = simulateOpenLoop<N>(model, q0, dq0, held, Eigen::MatrixXd(), dt / substeps,
                                            1, Method::Ros2);
  Eigen::MatrixXd out(K, n);
  for (Eigen::Index k = 0; k < K; ++k) out.row(k) = tr.q.row(k * substeps);
  return out;
}

}  // namespace softgrip
