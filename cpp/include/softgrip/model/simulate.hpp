// Open-loop simulation of a bare finger over a whole trajectory in one call (the engine
// behind softgrip.simulate). Pressures and tip forces are given per step (held over it).
#pragma once

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "softgrip/model/rk4.hpp"
#include "softgrip/model/ros2.hpp"
#include "softgrip/model/stability.hpp"

namespace softgrip {

/// Integration scheme. Rk4: explicit, 4th order, needs rk4Substeps() sub-steps (stiffness).
/// Ros2: linearly implicit W-method, 2nd order, L-stable; 1 ms steps are stable for any n.
enum class Method { Rk4, Ros2 };

/// Default sub-steps: Rk4 from the model's stiffness; Ros2 the step rule of ros2.hpp for a
/// finger in free motion (h <= kRos2MaxStepFree).
template <int N>
int defaultSubsteps(const FingerModelT<N>& model, const Vec<N>& q0, double dt, Method method) {
  if (method == Method::Rk4) return rk4Substeps(model, q0, dt);
  return ros2Substeps(dt, kRos2MaxStepFree);
}

/// Trajectory of n_steps + 1 states. Row k of q/dq is the state at t = k dt.
struct Trajectory {
  Eigen::VectorXd t;
  Eigen::MatrixXd q, dq;  ///< (n_steps + 1) x n
};

/// pressure: n_steps x n [bar] (row k held over step k); f_ext: n_steps x 2 [N] or empty.
/// Each step of dt [s] is split into `substeps` steps of `method` (0: defaultSubsteps).
/// @throw std::invalid_argument on wrong shapes or a non-positive dt.
template <int N>
Trajectory simulateOpenLoop(const FingerModelT<N>& model, const Vec<N>& q0, const Vec<N>& dq0,
                            const Eigen::MatrixXd& pressure, const Eigen::MatrixXd& f_ext,
                            double dt, int substeps = 0, Method method = Method::Ros2) {
  const int n = model.n();
  const Eigen::Index steps = pressure.rows();
  if (!(dt > 0.0)) throw std::invalid_argument("simulate: dt must be > 0");
  if (pressure.cols() != n) throw std::invalid_argument("simulate: pressure needs n columns");
  if (f_ext.size() != 0 && (f_ext.rows() != steps || f_ext.cols() != 2))
    throw std::invalid_argument("simulate: f_ext must be n_steps x 2");
  if (substeps < 0) throw std::invalid_argument("simulate: substeps must be >= 0");
  if (substeps == 0) substeps = defaultSubsteps(model, q0, dt, method);
  const double h = dt / substeps;
  FingerDataT<N> data(model);
  Rk4T<N> rk4(n);
  Ros2T<N> ros2(n);
  FingerStateT<N> x{q0, dq0};
  Trajectory out;
  out.t = Eigen::VectorXd::LinSpaced(steps + 1, 0.0, dt * static_cast<double>(steps));
  out.q.resize(steps + 1, n);
  out.dq.resize(steps + 1, n);
  out.q.row(0) = x.q.transpose();
  out.dq.row(0) = x.dq.transpose();
  Vec<N> p(n);
  for (Eigen::Index k = 0; k < steps; ++k) {
    p = pressure.row(k).transpose();
    const Vec2 f = f_ext.size() ? Vec2(f_ext(k, 0), f_ext(k, 1)) : Vec2::Zero();
    for (int s = 0; s < substeps; ++s) {
      if (method == Method::Rk4)
        rk4.step(model, data, x, p, f, h);
      else
        ros2.step(model, data, x, p, f, h);
    }
    out.q.row(k + 1) = x.q.transpose();
    out.dq.row(k + 1) = x.dq.transpose();
  }
  return out;
}

}  // namespace softgrip
